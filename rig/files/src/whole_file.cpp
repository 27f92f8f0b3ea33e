#include "ldvrig/rig/files/whole_file.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>

namespace ldvrig::rig {

void write_file_whole(const std::filesystem::path& path, const std::function<void(std::FILE*)>& write) {
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  const std::filesystem::path tmp = path.string() + ".tmp-" + std::to_string(getpid());
  std::FILE* f = std::fopen(tmp.c_str(), "w");
  if (f == nullptr) throw std::runtime_error(tmp.string() + ": cannot write: " + std::strerror(errno));
  try {
    write(f);
  } catch (...) {
    std::fclose(f);
    std::filesystem::remove(tmp);
    throw;
  }
  const bool failed = std::ferror(f) != 0 || std::fflush(f) != 0 || fsync(fileno(f)) != 0;
  if (std::fclose(f) != 0 || failed) {
    std::filesystem::remove(tmp);
    throw std::runtime_error(path.string() + ": write failed (disk full?)");
  }
  std::filesystem::rename(tmp, path);
}

}  // namespace ldvrig::rig
