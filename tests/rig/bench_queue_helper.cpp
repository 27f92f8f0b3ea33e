// A process that queues for a bench as ldvrig's controllers do (BenchLock with a wait), for the
// tests of the queue across processes: bench_queue_helper LOCK_DIR PORT NAME LOG HOLD_MS WAIT_S.
// Appends "got NAME" to LOG when it has the bench and "done NAME" before it lets it go (HOLD_MS
// later; a negative HOLD_MS holds until killed). Exit 0, 2 when the wait ran out (the message on
// stderr), 3 when a signal ended the wait.
#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

#include "ldvrig/rig/bench/bench_lock.hpp"
#include "ldvrig/rig/bench/interrupt.hpp"

namespace {

void append(const char* log, const std::string& line) {
  const int fd = open(log, O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0 || write(fd, line.data(), line.size()) != static_cast<ssize_t>(line.size())) std::exit(4);
  close(fd);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 7) return 5;
  ldvrig::rig::install_interrupt_handlers();
  ldvrig::rig::LinkConfig link;
  link.port = std::atoi(argv[2]);
  const std::string name = argv[3];
  const int hold_ms = std::atoi(argv[5]);
  ldvrig::rig::BenchWait wait;
  wait.seconds = std::atof(argv[6]);
  try {
    const ldvrig::rig::BenchLock held({link}, argv[1], "helper " + name, wait);
    append(argv[4], "got " + name + "\n");
    if (hold_ms < 0) pause();
    std::this_thread::sleep_for(std::chrono::milliseconds(hold_ms));
    append(argv[4], "done " + name + "\n");
  } catch (const ldvrig::rig::BenchBusy& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  } catch (const ldvrig::rig::Aborted& e) {
    std::fprintf(stderr, "aborted: %s\n", e.what());
    return 3;
  }
  return 0;
}
