#pragma once
// Ctrl-C and SIGTERM: the handler only raises a flag; every bounded wait of the bench checks it
// and throws Aborted, so the session's emergency path stops the belt and the stage before the
// program exits with code 3.
#include <stdexcept>

namespace ldvrig::rig {

class Aborted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

void install_interrupt_handlers();
// The signal that asked to stop (SIGINT, SIGTERM), or 0.
int interrupt_signal();
// Throws Aborted if a signal asked to stop.
void throw_if_interrupted();

}  // namespace ldvrig::rig
