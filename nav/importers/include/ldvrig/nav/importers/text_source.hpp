#pragma once
// A recorder's text file, read a line at a time (never whole): its fields split, its numbers
// parsed and checked finite, and every error named "file:line: what is wrong". A last line
// without its newline is a file cut short and an error, as in the drive's own readers.
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace ldvrig::nav {

// The share of an import's sources read so far, by their bytes, for a progress bar (whose
// reporter may also throw to stop the work).
class ImportProgress {
 public:
  ImportProgress(const std::vector<std::filesystem::path>& sources, std::function<void(double)> report);
  void at(std::uintmax_t bytes_into_this_file);
  void file_done(std::uintmax_t file_bytes) { done_ += file_bytes; }

 private:
  std::function<void(double)> report_;
  std::uintmax_t total_ = 0, done_ = 0;
};

class TextSource {
 public:
  explicit TextSource(const std::filesystem::path& path, ImportProgress* progress = nullptr);
  ~TextSource();
  TextSource(const TextSource&) = delete;
  TextSource& operator=(const TextSource&) = delete;

  // The next line that is not blank; false at the end of the file.
  bool next_line();
  const std::string& line() const { return line_; }
  std::size_t line_number() const { return line_number_; }
  const std::filesystem::path& path() const { return path_; }

  // The current line split at any of the separators (runs of them count once where
  // merge_runs, as whitespace does; a comma between two empty fields does not merge).
  const std::vector<std::string_view>& split(std::string_view text, std::string_view separators, bool merge_runs);

  // A field as a finite number, or an error naming what it is.
  double number(std::string_view field, std::string_view what) const;
  [[noreturn]] void fail(const std::string& message) const;

 private:
  std::filesystem::path path_;
  ImportProgress* progress_;
  std::ifstream in_;
  std::string line_;
  std::size_t line_number_ = 0;
  std::vector<std::string_view> fields_;
};

}  // namespace ldvrig::nav
