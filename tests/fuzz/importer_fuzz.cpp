// libFuzzer target for the importers' text readers: any bytes as a NovAtel ASCII log or as
// KF-GINS's IMU and GNSS files must end in records or a DriveFormatError, never a crash, a hang or
// undefined behaviour; whatever reaches the drive's writer has passed the drive readers' checks.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

#include "ldvrig/nav/importers/checked_import.hpp"
#include "ldvrig/nav/importers/kf_gins_text.hpp"
#include "ldvrig/nav/importers/novatel_ascii.hpp"

namespace {

using namespace ldvrig::nav;

class NullSink final : public DriveSink {
 public:
  void imu(const ImuSample&) override {}
  void ldv(const LdvSample&) override {}
  void gnss(const GnssFix&) override {}
  void truth(const TruthSample&) override {}
  void odometer(const OdometerSample&) override {}
};

const std::filesystem::path& input_file() {
  static const std::filesystem::path p = std::filesystem::temp_directory_path() / ("ldvrig-import-fuzz-" + std::to_string(getpid()));
  return p;
}

template <class F>
void import_as(F&& f) {
  NullSink null;
  CheckedImport checked(null);
  GpsTimeLine line;
  try {
    f(line, checked);
  } catch (const DriveFormatError&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::FILE* f = std::fopen(input_file().c_str(), "wb");
  if (f == nullptr) return 0;
  std::fwrite(data, 1, size, f);
  std::fclose(f);
  import_as([](GpsTimeLine& line, DriveSink& out) { import_novatel_ascii({input_file()}, {}, line, out); });
  import_as([](GpsTimeLine& line, DriveSink& out) { import_novatel_ascii({input_file()}, {"HG1700_AG58", true}, line, out); });
  import_as([](GpsTimeLine& line, DriveSink& out) { import_kf_gins({input_file(), input_file(), input_file()}, line, out); });
  return 0;
}
