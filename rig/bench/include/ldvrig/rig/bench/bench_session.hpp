#pragma once
// The bench as a session: one link per device from the station configuration (the stage, or a drive
// per axis, and the belt; devices on one wire, such as drives at several unit ids of one RS-485
// line, share its ModbusLine), the maps, the stage and belt drivers, a heartbeat for each device
// whose map has a watchdog, and the one
// emergency path that stops the belt and brings the stage to rest, whatever ended the work. When
// the link itself is lost, the devices' watchdogs stop them.
//
// A session either controls the bench or only reads it. A controlling session holds the bench's
// lock (BenchLock: one controller at a time), arms the watchdogs and owns the emergency path. A
// read-only session (status commands) writes nothing: no watchdog, no heartbeat, no stop; its links
// refuse every write, so that it cannot disturb the session that controls. Over TCP it takes no
// lock; a serial line it must have to itself, so there it takes the line's lock (and is refused
// while a controller holds it).
#include <memory>
#include <optional>
#include <stdexcept>

#include "ldvrig/rig/bench/belt.hpp"
#include "ldvrig/rig/bench/bench_lock.hpp"
#include "ldvrig/rig/bench/heartbeat.hpp"
#include "ldvrig/rig/bench/interlocks.hpp"
#include "ldvrig/rig/bench/mapped_device.hpp"
#include "ldvrig/rig/bench/stack_light.hpp"
#include "ldvrig/rig/bench/stage.hpp"
#include "ldvrig/rig/bench/station_config.hpp"

namespace ldvrig::rig {

// kStop controls the bench only to stop it (belt stop): as kControl, but an open interlock never
// refuses it and nothing watches them, for stopping is always allowed.
enum class SessionMode { kControl, kStop, kReadOnly };

class HeartbeatLost : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class BenchSession {
 public:
  // Throws BenchBusy, before any link is opened, while another session holds a lock it needs
  // (kControl: every link's; kReadOnly: its serial lines') or, for a controller, others queue for
  // it first, unless the bench comes free for it within wait.seconds (a controller's wait: a stop
  // and a reader neither wait nor queue); a controlling one throws InterlockOpen, before it writes
  // anything, while an interlock is open.
  explicit BenchSession(const StationConfig& config, SessionMode mode = SessionMode::kControl, const BenchWait& wait = {});
  // Leaving a controlling session by an exception, or after its interlocks tripped, runs safe_stop()
  // first and shows red; the stack light is left safe.
  ~BenchSession();

  Stage& stage() { return *stage_; }
  // A device by its station section ("stage", or "tilt" and "rotation", and "belt"), for commands
  // that work quantity by quantity (its link refuses writes in a read-only session). Throws
  // std::invalid_argument naming the station's devices for another name.
  MappedDevice device(const std::string& section);
  Belt& belt() { return *belt_; }
  const StationConfig& config() const { return config_; }

  // Belt stop, then both axes stop, then waits (up to 10 s each, through SIGINT) until the belt
  // and both axes read still; each step tried even if another failed. Returns the errors it met
  // (empty when all went through). A read-only session stops nothing: the bench is not its own.
  std::vector<std::string> safe_stop();

  // Throws HeartbeatLost, naming the device, when a device's heartbeat has failed
  // Heartbeat::kLostAfter times in a row: the work ends (and the emergency path runs) before the
  // device's watchdog would stop it mid-move.
  void check_heartbeats() const;

  bool has_interlocks() const { return !config_.interlocks.empty(); }
  // The interlocks as they read now (none where the station has none); either mode.
  InterlockReading interlocks();
  // What tripped the session's interlock monitor, if anything did.
  std::optional<InterlockTrip> interlock_trip() const;
  // The stack light shows `state` (how the work ended: kPass, kFail, kFault), where the station has
  // one; a failure to set it is said on stderr, never the work's outcome.
  void set_light(LightState state) noexcept;

 private:
  // A device of the station, its map and its link (devices on one wire share its ModbusLine).
  struct Device {
    const DeviceConfig& config;
    RegisterMap map;
    ModbusLink link;
  };
  Device& find(const std::string& section);

  SessionMode mode_;
  std::unique_ptr<BenchLock> lock_;  // first: taken before any link opens
  StationConfig config_;
  std::vector<std::unique_ptr<Device>> devices_;  // the stage's, then the belt's
  std::unique_ptr<Stage> stage_;
  std::unique_ptr<Belt> belt_;
  Device* io_ = nullptr;  // the I/O module's, where the station has one
  std::unique_ptr<StackLight> light_;  // a controlling session's, where the station has one
  std::vector<std::unique_ptr<Heartbeat>> heartbeats_;  // they stop before the links go
  std::unique_ptr<InterlockMonitor> monitor_;  // last: stops first
  int uncaught_at_start_;
};

}  // namespace ldvrig::rig
