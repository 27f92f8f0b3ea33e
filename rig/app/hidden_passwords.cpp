#include "hidden_passwords.hpp"

#include <cstdlib>
#include <cstring>

#include <nlohmann/json.hpp>

#include "ldvrig/rig/records/database_name.hpp"

namespace ldvrig::app {

namespace {

constexpr const char* kHiddenArgs = "LDVRIG_HIDDEN_ARGS";  // {"INDEX": "argument with its password", ...}

// The database name of an argument: the whole of it, or what follows "--option=".
std::string without_password_in(const std::string& arg) {
  const std::size_t eq = arg.find('=');
  if (arg.starts_with("--") && eq != std::string::npos && !rig::is_postgres_name(arg))
    return arg.substr(0, eq + 1) + rig::without_password(arg.substr(eq + 1));
  return rig::without_password(arg);
}

}  // namespace

std::vector<std::string> hide_passwords(int argc, char** argv) {
  std::vector<std::string> args(argv, argv + argc);
  if (const char* hidden = std::getenv(kHiddenArgs)) {  // the second run: the first hid them
    const nlohmann::json given = nlohmann::json::parse(hidden, nullptr, false);
    for (const auto& [index, arg] : given.items()) {
      const std::size_t i = std::stoul(index);
      if (i < args.size() && arg.is_string()) args[i] = arg.get<std::string>();
    }
    unsetenv(kHiddenArgs);
  }
  nlohmann::json moved = nlohmann::json::object();
  for (int i = 1; i < argc; ++i) {
    const std::string shown = without_password_in(args[i]);
    if (shown == args[i]) continue;
    moved[std::to_string(i)] = args[i];
    const std::size_t room = std::strlen(argv[i]);  // shown is shorter than what argv[i] holds
    std::memset(argv[i], 0, room);
    std::memcpy(argv[i], shown.data(), std::min(shown.size(), room));
  }
  if (!moved.empty()) setenv(kHiddenArgs, moved.dump().c_str(), 1);
  return args;
}

}  // namespace ldvrig::app
