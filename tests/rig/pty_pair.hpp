#pragma once
// A pseudo-terminal pair joined by socat, for Modbus RTU over a real serial line discipline.
// Started and stopped by the test, by its own pid; waits for socat's links with a bound.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <thread>

namespace ldvrig::test {

class PtyPair {
 public:
  explicit PtyPair(const std::filesystem::path& dir) : a_(dir / "pty-a"), b_(dir / "pty-b") {
    pid_ = fork();
    if (pid_ == 0) {
      const std::string x = "pty,raw,echo=0,link=" + a_.string(), y = "pty,raw,echo=0,link=" + b_.string();
      execlp("socat", "socat", x.c_str(), y.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    while (!(std::filesystem::exists(a_) && std::filesystem::exists(b_))) {
      if (std::chrono::steady_clock::now() > deadline) throw std::runtime_error("socat made no pty pair in 5 s");
      std::this_thread::sleep_for(std::chrono::milliseconds(5));  // polling a file, with a bound
    }
  }
  ~PtyPair() {
    kill(pid_, SIGTERM);
    waitpid(pid_, nullptr, 0);
  }
  const std::filesystem::path& a() const { return a_; }
  const std::filesystem::path& b() const { return b_; }

 private:
  std::filesystem::path a_, b_;
  pid_t pid_ = -1;
};

}  // namespace ldvrig::test
