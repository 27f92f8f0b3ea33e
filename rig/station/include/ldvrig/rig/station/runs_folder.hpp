#pragma once
// The files of a run that the station serves (/runs/RUN/FILE): only regular files inside the run's
// own folder of the runs folder. A run id is one path component of the characters new_run_id()
// uses; FILE is components without "." or "..", and the file it names, symlinks resolved, must
// still lie inside the run's folder (a link out of it is refused).
#include <filesystem>
#include <optional>
#include <string>

namespace ldvrig::rig {

// Whether `id` can be a run id (letters, digits, '-', '_', '.', not "." or "..", 1..200 characters).
bool is_run_id(const std::string& id);

// The file, or nullopt (not such a file, or not inside the run's folder). `relative` is the path as
// the request gave it after percent-decoding ("report.html", "captures/ldv-frames.csv").
std::optional<std::filesystem::path> run_file(const std::filesystem::path& runs_dir, const std::string& run_id,
                                              const std::string& relative);

// The Content-Type of a run's file, by its extension.
std::string content_type_of(const std::filesystem::path& file);

}  // namespace ldvrig::rig
