#pragma once
// Runs a shell command and returns what it printed (stdout and stderr), for tests that drive an
// independent tool such as mbpoll.
#include <array>
#include <cstdio>
#include <memory>
#include <string>

namespace ldvrig::test {

inline std::string output_of(const std::string& cmd) {
  std::string out;
  std::unique_ptr<FILE, int (*)(FILE*)> p(popen((cmd + " 2>&1").c_str(), "r"), &pclose);
  std::array<char, 512> buf{};
  while (p && fgets(buf.data(), buf.size(), p.get()) != nullptr) out += buf.data();
  return out;
}

}  // namespace ldvrig::test
