#pragma once
// Reading and writing drive folders (docs/drive-format.md). Readers stream record by record and
// check that time strictly increases; a reader's errors name the file and line.
#include <array>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "ldvrig/nav/drive_files/csv_reader.hpp"
#include "ldvrig/nav/drive_files/record_format.hpp"

namespace ldvrig::nav {

template <class Record>
class DriveReader {
 public:
  using Format = RecordFormat<Record>;

  explicit DriveReader(const std::filesystem::path& drive_dir)
      : csv_(drive_dir / Format::kFile, std::span<const std::string_view>(Format::kColumns)) {}
  // From an open stream (taken over), named `name` in errors.
  DriveReader(std::FILE* stream, const std::filesystem::path& name)
      : csv_(stream, name, std::span<const std::string_view>(Format::kColumns)) {}

  bool next(Record& out) {
    if (!csv_.next(values_)) return false;
    try {
      out = Format::from(values_);
    } catch (const std::invalid_argument& e) {
      csv_.fail(e.what());
    }
    if (has_last_ && !(out.t > last_t_))
      csv_.fail("time goes backwards or repeats: t = " + std::to_string(out.t) + " after " + std::to_string(last_t_));
    if constexpr (requires { Format::step_error(0.0, out); }) {
      if (const std::string e = Format::step_error(has_last_ ? out.t - last_t_ : 1.0, out); !e.empty()) csv_.fail(e);
    }
    has_last_ = true;
    last_t_ = out.t;
    return true;
  }

  const CsvReader& csv() const { return csv_; }

 private:
  CsvReader csv_;
  std::array<double, Format::kColumns.size()> values_{};
  bool has_last_ = false;
  double last_t_ = 0.0;
};

// Reads a whole (small) file: DGPS fixes and truth are read into memory, IMU and LDV streamed.
template <class Record>
std::vector<Record> read_all(const std::filesystem::path& drive_dir) {
  DriveReader<Record> reader(drive_dir);
  std::vector<Record> out;
  Record r;
  while (reader.next(r)) out.push_back(r);
  return out;
}

// Writes one drive file, numbers in their shortest exact decimal form.
template <class Record>
class CsvRecordWriter {
 public:
  using Format = RecordFormat<Record>;
  explicit CsvRecordWriter(const std::filesystem::path& drive_dir);
  void write(const Record& r);
  void close();  // flushes, and throws if anything failed to reach the disk

 private:
  std::filesystem::path path_;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file_;
  std::string line_;
};

// Receives the records of a drive as the simulator makes them.
class DriveSink {
 public:
  virtual ~DriveSink() = default;
  virtual void imu(const ImuSample& s) = 0;
  virtual void ldv(const LdvSample& s) = 0;
  virtual void gnss(const GnssFix& f) = 0;
  virtual void truth(const TruthSample& s) = 0;
  virtual void odometer(const OdometerSample& s) = 0;
};

// Writes a drive's files into a folder (created if missing): imu.csv and gnss.csv always, ldv.csv,
// truth.csv and odo.csv where the drive has their records (an imported drive has no LDV, say).
class DriveWriter final : public DriveSink {
 public:
  explicit DriveWriter(const std::filesystem::path& drive_dir);
  void imu(const ImuSample& s) override { imu_.write(s); }
  void ldv(const LdvSample& s) override { written(ldv_).write(s); }
  void gnss(const GnssFix& f) override { gnss_.write(f); }
  void truth(const TruthSample& s) override { written(truth_).write(s); }
  void odometer(const OdometerSample& s) override { written(odometer_).write(s); }
  void close();

 private:
  template <class Record>
  CsvRecordWriter<Record>& written(std::optional<CsvRecordWriter<Record>>& w) {
    if (!w) w.emplace(dir_);
    return *w;
  }
  std::filesystem::path dir_;
  CsvRecordWriter<ImuSample> imu_;
  CsvRecordWriter<GnssFix> gnss_;
  std::optional<CsvRecordWriter<LdvSample>> ldv_;  // each of these made with its first record
  std::optional<CsvRecordWriter<TruthSample>> truth_;
  std::optional<CsvRecordWriter<OdometerSample>> odometer_;
};

}  // namespace ldvrig::nav
