#include "ldvrig/nav/drive_files/drive_io.hpp"

#include <array>
#include <cerrno>
#include <charconv>
#include <cstring>

namespace ldvrig::nav {

namespace {
std::filesystem::path created(const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  return dir;
}
}  // namespace

template <class Record>
CsvRecordWriter<Record>::CsvRecordWriter(const std::filesystem::path& drive_dir)
    : path_(created(drive_dir) / Format::kFile), file_(std::fopen(path_.c_str(), "wb"), &std::fclose) {
  if (!file_) throw std::runtime_error(path_.string() + ": cannot create: " + std::strerror(errno));
  std::string header;
  for (std::string_view c : Format::kColumns) header += (header.empty() ? "" : ",") + std::string(c);
  header += '\n';
  std::fwrite(header.data(), 1, header.size(), file_.get());
}

template <class Record>
void CsvRecordWriter<Record>::write(const Record& r) {
  std::array<double, Format::kColumns.size()> values{};
  Format::to(r, values);
  std::array<char, 32 * Format::kColumns.size()> buf{};
  char* p = buf.data();
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i > 0) *p++ = ',';
    p = std::to_chars(p, buf.data() + buf.size(), values[i]).ptr;
  }
  *p++ = '\n';
  std::fwrite(buf.data(), 1, static_cast<std::size_t>(p - buf.data()), file_.get());
}

template <class Record>
void CsvRecordWriter<Record>::close() {
  if (!file_) return;
  const bool failed = std::ferror(file_.get()) != 0;
  const int rc = std::fclose(file_.release());
  if (failed || rc != 0) throw std::runtime_error(path_.string() + ": write failed: " + std::strerror(errno));
}

template class CsvRecordWriter<ImuSample>;
template class CsvRecordWriter<LdvSample>;
template class CsvRecordWriter<GnssFix>;
template class CsvRecordWriter<TruthSample>;
template class CsvRecordWriter<OdometerSample>;

DriveWriter::DriveWriter(const std::filesystem::path& dir) : dir_(dir), imu_(dir), gnss_(dir) {}

void DriveWriter::close() {
  imu_.close();
  gnss_.close();
  if (ldv_) ldv_->close();
  if (truth_) truth_->close();
  if (odometer_) odometer_->close();
}

}  // namespace ldvrig::nav
