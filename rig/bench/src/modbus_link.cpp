#include "ldvrig/rig/bench/modbus_link.hpp"

#include <modbus/modbus.h>

#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <thread>

namespace ldvrig::rig {

namespace {

void set_timeout(modbus_t* ctx, double seconds, int (*setter)(modbus_t*, uint32_t, uint32_t)) {
  const double whole = std::floor(seconds);
  setter(ctx, static_cast<uint32_t>(whole), static_cast<uint32_t>(std::lround((seconds - whole) * 1e6)));
}

using namespace std::chrono_literals;
constexpr std::array kBusyBackOff{20ms, 50ms, 100ms, 200ms, 400ms};  // 0.77 s in all

bool is_exception_reply(int err) { return err > MODBUS_ENOBASE && err < MODBUS_ENOBASE + 12; }

std::string registers(int address, int count) {
  return count == 1 ? "register " + std::to_string(address)
                    : "registers " + std::to_string(address) + ".." + std::to_string(address + count - 1);
}

}  // namespace

ModbusLink::ModbusLink(LinkConfig config) : config_(std::move(config)) {}

ModbusLink::~ModbusLink() { disconnect(); }

std::string ModbusLink::describe() const {
  const std::string where = config_.transport == LinkConfig::Transport::kTcp
                                ? "tcp " + config_.host + ":" + std::to_string(config_.port)
                                : "rtu " + config_.serial_port + " " + std::to_string(config_.baud) + " " + config_.parity;
  return config_.device_name + " (" + where + ", unit " + std::to_string(config_.unit_id) + ")";
}

void ModbusLink::connect() {
  if (ctx_ != nullptr) return;
  ctx_ = config_.transport == LinkConfig::Transport::kTcp
             ? modbus_new_tcp(config_.host.c_str(), config_.port)
             : modbus_new_rtu(config_.serial_port.c_str(), config_.baud, config_.parity, config_.data_bits, config_.stop_bits);
  if (ctx_ == nullptr) throw ModbusError(describe() + ": cannot create a Modbus context: " + modbus_strerror(errno), 0);
  modbus_set_error_recovery(ctx_, MODBUS_ERROR_RECOVERY_NONE);
  modbus_set_slave(ctx_, config_.unit_id);
  set_timeout(ctx_, config_.response_timeout_s, &modbus_set_response_timeout);
  set_timeout(ctx_, config_.byte_timeout_s, &modbus_set_byte_timeout);
  if (modbus_connect(ctx_) == -1) {
    const int err = errno;
    disconnect();
    errno = err;
    throw ModbusError(describe() + ": cannot connect: " + modbus_strerror(err), 0);
  }
}

void ModbusLink::disconnect() {
  if (ctx_ == nullptr) return;
  modbus_close(ctx_);
  modbus_free(ctx_);
  ctx_ = nullptr;
}

bool ModbusLink::drain_until_quiet() {
  const double quiet_s = config_.line_quiet_s > 0.0 ? config_.line_quiet_s : config_.response_timeout_s;
  const int quiet_ms = std::max(1, static_cast<int>(std::lround(quiet_s * 1e3)));
  // Bounded: a line that never goes quiet (a babbling device, a loop) is an error, not a hang.
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::duration<double>(std::max(2.0, 10.0 * quiet_s));
  const int fd = modbus_get_socket(ctx_);
  bool any = false;
  for (;;) {
    pollfd p{fd, POLLIN, 0};
    if (poll(&p, 1, quiet_ms) <= 0) break;
    std::uint8_t junk[256];
    if (::read(fd, junk, sizeof junk) <= 0) break;
    any = true;
    if (std::chrono::steady_clock::now() > give_up)
      throw ModbusError(describe() + ": the serial line never went quiet (something keeps sending)", 0);
  }
  modbus_flush(ctx_);
  return any;
}

template <class Op>
void ModbusLink::attempt(const std::string& what, Op&& op) {
  const std::lock_guard lock(mutex_);
  const bool rtu = config_.transport == LinkConfig::Transport::kRtu;
  std::string last;
  int busy_replies = 0;
  for (int i = 0; i <= config_.retries; ++i) {
    try {
      connect();
    } catch (const ModbusError& e) {
      last = e.what();
      continue;
    }
    if (rtu && in_doubt_) drain_until_quiet();
    if (op(ctx_) != -1) {
      if (rtu && in_doubt_ && drain_until_quiet()) {
        last = "another reply followed the answer, which may have been a late one";
        continue;
      }
      in_doubt_ = false;
      return;
    }
    const int err = errno;
    // A busy device (exception 6) asks to be asked again: a few times, further apart each time
    // (kBusyBackOff), before the work is given up; every other exception ends it at once.
    if (err == MODBUS_ENOBASE + MODBUS_EXCEPTION_SLAVE_OR_SERVER_BUSY && busy_replies < static_cast<int>(kBusyBackOff.size())) {
      std::this_thread::sleep_for(kBusyBackOff[static_cast<std::size_t>(busy_replies++)]);
      --i;  // not a failed attempt: the device answered
      continue;
    }
    if (is_exception_reply(err))
      throw ModbusError(describe() + ": " + what + ": Modbus exception " + std::to_string(err - MODBUS_ENOBASE) + " (" +
                            modbus_strerror(err) + ")",
                        err - MODBUS_ENOBASE);
    last = modbus_strerror(err);
    if (rtu) {
      in_doubt_ = true;  // the line is drained before the next request
    } else {
      disconnect();  // a new connection: whatever was late stays with the old one
    }
  }
  throw ModbusError(describe() + ": " + what + ": no reply after " + std::to_string(config_.retries + 1) +
                        " attempts (" + last + ")",
                    0);
}

std::vector<std::uint16_t> ModbusLink::read(int address, int count) {
  std::vector<std::uint16_t> out(static_cast<std::size_t>(count));
  attempt("read holding " + registers(address, count),
          [&](modbus_t* ctx) { return modbus_read_registers(ctx, address, count, out.data()) == count ? 0 : -1; });
  return out;
}

void ModbusLink::refuse_if_read_only(int address, int count) const {
  if (writes_refused_)
    throw ReadOnlyLink(describe() + ": a read-only command may not write (" + registers(address, count) + "); nothing was sent");
}

void ModbusLink::write(int address, std::span<const std::uint16_t> words) {
  const int n = static_cast<int>(words.size());
  refuse_if_read_only(address, n);
  attempt("write holding " + registers(address, n),
          [&](modbus_t* ctx) { return modbus_write_registers(ctx, address, n, words.data()) == n ? 0 : -1; });
}

void ModbusLink::write_single(int address, std::uint16_t word) {
  refuse_if_read_only(address, 1);
  attempt("write single " + registers(address, 1), [&](modbus_t* ctx) { return modbus_write_register(ctx, address, word) == 1 ? 0 : -1; });
}

}  // namespace ldvrig::rig
