#pragma once
// Running the ldvrig program from tests: in the foreground (exit code, what it printed), in the
// background (by its own pid, for signals), and waiting on a condition with a bound.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "eventually.hpp"

namespace ldvrig::test {

struct Result {
  int exit_code = -1;
  std::string out, err;
};

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// env: VAR=VALUE pairs (each followed by a space) set for this run only.
inline Result run_ldvrig(const std::string& args, const std::filesystem::path& scratch, const std::string& env = "") {
  const auto out = scratch / "stdout.txt", err = scratch / "stderr.txt";
  const std::string cmd = env + std::string(LDVRIG_BINARY) + " " + args + " >" + out.string() + " 2>" + err.string() + " </dev/null";
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
}

inline nlohmann::json json_at(const std::filesystem::path& p) { return nlohmann::json::parse(slurp(p)); }

// ldvrig started in the background (by its own pid), for signals.
struct Spawned {
  pid_t pid = -1;
  Spawned(const std::string& args, const std::filesystem::path& scratch) {
    const std::string cmd = "exec " + std::string(LDVRIG_BINARY) + " " + args + " >" + (scratch / "bg-out.txt").string() +
                            " 2>" + (scratch / "bg-err.txt").string() + " </dev/null";
    pid = fork();
    if (pid == 0) {
      execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
  }
  int wait_exit() {
    int status = 0;
    waitpid(pid, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
};

}  // namespace ldvrig::test
