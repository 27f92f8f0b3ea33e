#pragma once
// One Modbus link (TCP or RTU) over libmodbus, as the bench's drivers use it: timeouts from the
// configuration, bounded retries and reconnects of its own (libmodbus's LINK error recovery can
// hang for seconds, so it is off), and errors that name the device, the function, the registers
// and the Modbus exception. Requests from several threads (the session's and its heartbeat's) are
// serialized: one at a time on the wire, as a serial line needs anyway.
//
// RTU replies carry no transaction id: a reply that comes after its request timed out would be read
// as the answer to the next request. So after a failed attempt a serial link is in doubt: before
// the next request it waits until the line has been quiet (line_quiet_s, bounded) and flushes it,
// and the next answer counts only if the line stays quiet after it too (else it may have been the
// late one, and the request is made again). TCP has transaction ids; there a failed attempt
// reconnects. A busy reply (exception 6) is asked again after 20, 50, 100, 200 and 400 ms before
// the work is given up; any other exception ends it at once.
#include <cstdint>
#include <mutex>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

typedef struct _modbus modbus_t;

namespace ldvrig::rig {

struct LinkConfig {
  enum class Transport { kTcp, kRtu };
  std::string device_name = "device";
  Transport transport = Transport::kTcp;
  std::string host = "127.0.0.1";
  int port = 502;
  std::string serial_port;  // RTU: e.g. /dev/ttyUSB0
  int baud = 115200;
  char parity = 'N';
  int data_bits = 8;
  int stop_bits = 1;
  int unit_id = 1;
  double response_timeout_s = 0.2;
  double byte_timeout_s = 0.05;
  int retries = 2;  // further attempts after a timeout or a lost connection
  // RTU: how long the line must stay silent before it is trusted again after a failed attempt
  // (a late reply may still be on its way); 0 means the response timeout.
  double line_quiet_s = 0.0;
};

class ModbusError : public std::runtime_error {
 public:
  ModbusError(const std::string& what, int exception_code) : std::runtime_error(what), exception_code_(exception_code) {}
  // The Modbus exception code of the reply (1 illegal function, 2 illegal data address, ...),
  // or 0 where the device did not answer.
  int exception_code() const { return exception_code_; }

 private:
  int exception_code_;
};

// A write on the link of a command that only reads; nothing was sent.
class ReadOnlyLink : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

class ModbusLink {
 public:
  explicit ModbusLink(LinkConfig config);
  ~ModbusLink();
  ModbusLink(const ModbusLink&) = delete;
  ModbusLink& operator=(const ModbusLink&) = delete;

  // Holding registers at PDU addresses (function 03 and 16, or 06 for one register).
  std::vector<std::uint16_t> read(int address, int count);
  void write(int address, std::span<const std::uint16_t> words);  // throws ReadOnlyLink where writes are refused
  void write_single(int address, std::uint16_t word);             // function 06, for drives that take no other

  // From now on every write throws ReadOnlyLink: the link of a command that only reads.
  void refuse_writes() { writes_refused_ = true; }

  const LinkConfig& config() const { return config_; }
  // "sim-stage (tcp 127.0.0.1:1502, unit 1)"
  std::string describe() const;

 private:
  void connect();
  void disconnect();
  bool drain_until_quiet();
  void refuse_if_read_only(int address, int count) const;  // throws ReadOnlyLink  // RTU: discards what arrives until the line is quiet; whether anything came
  template <class Op>
  void attempt(const std::string& what, Op&& op);

  LinkConfig config_;
  std::mutex mutex_;  // libmodbus contexts are not thread-safe
  modbus_t* ctx_ = nullptr;
  bool writes_refused_ = false;
  bool in_doubt_ = false;  // RTU: a failed attempt since the last clean exchange
};

}  // namespace ldvrig::rig
