#include "ldvrig/rig/files/versioned_file.hpp"

namespace ldvrig::rig {

void VersionedFile::read_identity(const TomlReader& r, const std::string& table) {
  file = r.file();
  name = r.text(table + ".name");
  version = r.text(table + ".version");
}

}  // namespace ldvrig::rig
