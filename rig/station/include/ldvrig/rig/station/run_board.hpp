#pragma once
// The station's run as its page and its API see it, and the numbered events that changed it. The
// procedure's thread publishes; each client of the event stream takes a snapshot when it connects,
// then waits for the events after it. A client that falls behind the events kept is given a new
// snapshot, so a slow client costs the run nothing.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

namespace ldvrig::rig {

class RunBoard {
 public:
  explicit RunBoard(std::size_t events_kept = 4096) : events_kept_(events_kept) {}

  // Applies an event ({"type": "run_started"|"phase_started"|"measurement"|"phase_ended"|"progress"|
  // "run_ended", ...}) to the state, gives it the next number ("seq") and wakes the waiting clients.
  void publish(nlohmann::json event);

  struct Snapshot {
    std::uint64_t seq = 0;  // the number of the last event the state includes
    nlohmann::json state;   // {"run": null or the run as it stands, "running": bool}
  };
  Snapshot snapshot() const;
  // The current (or last) run as it stands, or null.
  nlohmann::json run() const;
  bool running() const;

  // The events after `seq`, waiting up to `timeout` for the first; empty when none came or the
  // board is closed; nullopt when some after `seq` are no longer kept (take a new snapshot).
  std::optional<std::vector<nlohmann::json>> events_after(std::uint64_t seq, std::chrono::milliseconds timeout) const;

  // Wakes every waiting client for good (the server stops).
  void close();
  bool closed() const;

 private:
  void apply(const nlohmann::json& event);

  const std::size_t events_kept_;
  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  std::uint64_t seq_ = 0;
  std::deque<nlohmann::json> events_;  // the last events_kept_, numbered seq_ - size + 1 .. seq_
  nlohmann::json run_;                 // null until the first run
  bool closed_ = false;
};

}  // namespace ldvrig::rig
