#pragma once
// A database name on the command line may carry a password (postgresql://station:SECRET@host/db).
// /proc/PID/cmdline is readable by every user, so ldvrig overwrites such arguments in its argv with
// the name without the password as soon as it starts, and parses the copy it kept. When ldvrig
// runs itself again (under umockdev-wrapper for --sim), the arguments with passwords go to the
// second run in its environment (LDVRIG_HIDDEN_ARGS, readable by its user only), not its argv.
#include <string>
#include <vector>

namespace ldvrig::app {

// The arguments as given (passwords included), argv[0] first; argv itself left without passwords.
std::vector<std::string> hide_passwords(int argc, char** argv);

}  // namespace ldvrig::app
