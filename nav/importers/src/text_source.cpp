#include "ldvrig/nav/importers/text_source.hpp"

#include <charconv>
#include <algorithm>
#include <cmath>
#include <utility>

#include "ldvrig/nav/drive_files/csv_reader.hpp"

namespace ldvrig::nav {

namespace {
constexpr std::size_t kLinesPerProgressReport = 8192;
}

ImportProgress::ImportProgress(const std::vector<std::filesystem::path>& sources, std::function<void(double)> report)
    : report_(std::move(report)) {
  for (const std::filesystem::path& p : sources) {
    std::error_code ec;
    if (const std::uintmax_t size = std::filesystem::file_size(p, ec); !ec) total_ += size;
  }
}

void ImportProgress::at(std::uintmax_t bytes_into_this_file) {
  if (report_ && total_ > 0) report_(std::min(1.0, static_cast<double>(done_ + bytes_into_this_file) / static_cast<double>(total_)));
}

TextSource::TextSource(const std::filesystem::path& path, ImportProgress* progress)
    : path_(path), progress_(progress), in_(path, std::ios::binary) {
  if (!in_) throw DriveFormatError(path.string() + ": cannot open for reading");
}

TextSource::~TextSource() {
  std::error_code ec;
  if (const std::uintmax_t size = std::filesystem::file_size(path_, ec); progress_ && !ec) progress_->file_done(size);
}

bool TextSource::next_line() {
  while (std::getline(in_, line_)) {
    ++line_number_;
    if (progress_ && line_number_ % kLinesPerProgressReport == 0) progress_->at(static_cast<std::uintmax_t>(in_.tellg()));
    if (in_.eof()) fail("the last line has no newline: the file was cut short");
    if (!line_.empty() && line_.back() == '\r') line_.pop_back();
    if (line_.find_first_not_of(" \t") != std::string::npos) return true;
  }
  if (in_.bad()) fail("read error");
  return false;
}

const std::vector<std::string_view>& TextSource::split(std::string_view text, std::string_view separators, bool merge_runs) {
  fields_.clear();
  std::size_t start = 0;
  while (start <= text.size()) {
    if (merge_runs) {
      start = text.find_first_not_of(separators, start);
      if (start == std::string_view::npos) break;
    }
    const std::size_t end = std::min(text.find_first_of(separators, start), text.size());
    fields_.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  return fields_;
}

double TextSource::number(std::string_view field, std::string_view what) const {
  while (!field.empty() && (field.front() == ' ' || field.front() == '\t')) field.remove_prefix(1);
  while (!field.empty() && (field.back() == ' ' || field.back() == '\t')) field.remove_suffix(1);
  if (!field.empty() && field.front() == '+') field.remove_prefix(1);
  double v = 0.0;
  const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), v);
  if (field.empty() || ec != std::errc() || end != field.data() + field.size())
    fail(std::string(what) + " is \"" + std::string(field) + "\": not a number");
  if (!std::isfinite(v)) fail(std::string(what) + " is " + std::string(field) + ": not finite");
  return v;
}

void TextSource::fail(const std::string& message) const {
  throw DriveFormatError(path_.string() + ":" + std::to_string(line_number_) + ": " + message);
}

}  // namespace ldvrig::nav
