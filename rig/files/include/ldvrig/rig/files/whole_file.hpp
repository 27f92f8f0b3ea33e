#pragma once
// Writes are whole or absent: a file is written under a temporary name beside it, every write
// checked, and renamed into place only when all of it is there. A failed write (or an exception
// in the middle, Ctrl-C among them) leaves the old file, or none, never half of a new one.
#include <cstdio>
#include <filesystem>
#include <functional>

namespace ldvrig::rig {

// Calls write with the temporary file open; throws naming the file if any write failed.
void write_file_whole(const std::filesystem::path& path, const std::function<void(std::FILE*)>& write);

}  // namespace ldvrig::rig
