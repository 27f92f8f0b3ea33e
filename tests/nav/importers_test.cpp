// The importers' parts: NovAtel's checksum and IMU scale factors against its documents, the GPS
// time line over a rollover, the recorders' frames, and the standstill found from an IMU.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>

#include "../nav/test_util.hpp"
#include "ldvrig/nav/drive_files/csv_reader.hpp"
#include "ldvrig/nav/importers/gps_time_line.hpp"
#include "ldvrig/nav/importers/novatel_ascii.hpp"
#include "ldvrig/nav/importers/recorder_frames.hpp"
#include "ldvrig/nav/importers/static_period_finder.hpp"

using namespace ldvrig::nav;

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
}

// The example BESTPOSA log of NovAtel's OEM7 reference, with the checksum it prints.
TEST(NovatelAscii, TheChecksumIsTheOneOfNovatelsExampleLog) {
  const std::string body =
      "BESTPOSA,COM1,0,83.5,FINESTEERING,2163,329760.000,02400000,b1f6,65535;SOL_COMPUTED,SINGLE,51.15043874397,"
      "-114.03066788586,1097.6822,-17.0000,WGS84,1.3648,1.1806,3.1112,\"\",0.000,0.000,18,18,18,0,00,02,11,01";
  EXPECT_EQ(novatel_crc32(body), 0xc3194e35u);
  EXPECT_NE(novatel_crc32(body.substr(0, body.size() - 1) + "2"), 0xc3194e35u);
}

// docs/drive-format.md's table of IMU types is the code's: every row, and no other.
TEST(NovatelAscii, TheImuTypesAreTheDocumentsTable) {
  std::ifstream in(std::string(LDVRIG_DOCS_DIR) + "/drive-format.md");
  std::string line;
  std::size_t rows = 0;
  const auto value = [](std::string text) {  // "2^-27 ft", "0.1 x 2^-8 arcsec", "1e-9"
    double factor = 1.0;
    if (const auto ft = text.find(" ft"); ft != std::string::npos) factor = 0.3048, text.erase(ft);
    if (const auto as = text.find(" arcsec"); as != std::string::npos) factor = kDeg / 3600.0, text.erase(as);
    if (const auto x = text.find(" x "); x != std::string::npos) factor *= std::stod(text.substr(0, x)), text = text.substr(x + 3);
    if (text.starts_with("2^")) return factor * std::pow(2.0, std::stod(text.substr(2)));
    return factor * std::stod(text);
  };
  bool in_table = false;
  while (std::getline(in, line)) {
    if (line.starts_with("| code | name | gyro | accelerometer |")) {
      in_table = true;
      std::getline(in, line);  // the rule under the header
      continue;
    }
    if (!in_table) continue;
    if (!line.starts_with("|")) break;
    std::vector<std::string> cells;
    std::stringstream s(line.substr(1));
    for (std::string cell; std::getline(s, cell, '|');) cells.push_back(cell.substr(1, cell.size() - 2));
    ASSERT_EQ(cells.size(), 4u) << line;
    const NovatelImuType& t = novatel_imu_type(cells[0]);
    EXPECT_EQ(t.name, cells[1]);
    EXPECT_EQ(&novatel_imu_type(cells[1]), &t);
    EXPECT_DOUBLE_EQ(t.gyro_rad_per_count, value(cells[2])) << line;
    EXPECT_DOUBLE_EQ(t.accel_mps_per_count, value(cells[3])) << line;
    ++rows;
  }
  EXPECT_EQ(rows, novatel_imu_types().size());
  EXPECT_THROW(novatel_imu_type("31"), std::invalid_argument);  // ADIS16488: its counts are rates
}

// A header's week that is no week number (1e300: no int holds it) is an error naming the line.
TEST(NovatelAscii, AHeadersWeekThatIsNoWeekNumberIsRefusedNamingTheLine) {
  ldvrig::test::TempDir d;
  const std::string text = "BESTPOSA,COM1,0,72.5,FINESTEERING,1e300,100.000,02000020,b1f6,16248;SOL_COMPUTED,NARROW_INT,28.2,112.9,"
                           "67.0,-17.0,WGS84,0.1,0.1,0.02,\"131\",1.0,0.0,12,11,11,11,00,01,03,33";
  char crc[16];
  std::snprintf(crc, sizeof crc, "*%08x\n", novatel_crc32(text));
  std::ofstream(d.path() / "log.ASC") << "#" << text << crc;
  struct Null final : DriveSink {
    void imu(const ImuSample&) override {}
    void ldv(const LdvSample&) override {}
    void gnss(const GnssFix&) override {}
    void truth(const TruthSample&) override {}
    void odometer(const OdometerSample&) override {}
  } null;
  GpsTimeLine line;
  try {
    import_novatel_ascii({d.path() / "log.ASC"}, {}, line, null);
    ADD_FAILURE() << "imported";
  } catch (const DriveFormatError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("log.ASC:1: BESTPOSA: GPS week"));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("is not a week number"));
  }
}

TEST(GpsTimeLine, OneTimeLineOverAWeekRolloverForSourcesWithAndWithoutTheWeek) {
  GpsTimeLine line;
  EXPECT_DOUBLE_EQ(line.from_week(2200, 604799.5), 604799.5);
  EXPECT_DOUBLE_EQ(line.from_week(2201, 0.5), 604800.5);
  GpsTimeLine weekless;
  GpsTimeLine::WeeklessSource imu(weekless), gnss(weekless);
  EXPECT_DOUBLE_EQ(imu.from_seconds(604700.0), 604700.0);
  EXPECT_DOUBLE_EQ(imu.from_seconds(604799.99), 604799.99);
  EXPECT_DOUBLE_EQ(imu.from_seconds(0.01), 604800.01);       // rolled over
  EXPECT_DOUBLE_EQ(imu.from_seconds(0.005), 604800.005);     // a step back is left to the checks
  EXPECT_DOUBLE_EQ(gnss.from_seconds(100.0), 604900.0);      // a source that starts in the next week
}

// ldvrig's attitude of b from the forward-right-down frame's in North-East-Down, by cases that can
// be said in words: heading East is yaw -90 deg (counter-clockwise from North); nose up is pitch
// up; right side down is positive roll in both conventions.
TEST(RecorderFrames, ForwardRightDownAttitudesReadAsLdvrigs) {
  const Euler east = euler_from_frd_ned(0.0, 0.0, 90.0 * kDeg);
  EXPECT_NEAR(east.yaw, -90.0 * kDeg, 1e-12);
  const Euler up = euler_from_frd_ned(0.0, 10.0 * kDeg, 30.0 * kDeg);
  EXPECT_NEAR(up.pitch, 10.0 * kDeg, 1e-12);
  EXPECT_NEAR(up.yaw, -30.0 * kDeg, 1e-12);
  const Euler banked = euler_from_frd_ned(5.0 * kDeg, 0.0, 0.0);
  EXPECT_NEAR(banked.roll, 5.0 * kDeg, 1e-12);
  EXPECT_NEAR(banked.pitch, 0.0, 1e-12);
  // A vector forward in the IMU frame is b's y; down is -z.
  EXPECT_EQ(b_from_forward_right_down(Vec3(1.0, 2.0, 3.0)), Vec3(2.0, 1.0, -3.0));
  EXPECT_EQ(enu_from_ned(Vec3(1.0, 2.0, 3.0)), Vec3(2.0, 1.0, -3.0));
}

namespace {
// An IMU at 100 Hz at rest (engine vibration as white noise) for rest_s, then what after(t) says:
// the specific force's change from rest, m/s^2.
std::optional<double> standstill(double rest_s, const std::function<Vec3(double)>& after, double total_s = 120.0) {
  std::mt19937 rng(7);
  std::normal_distribution<double> vibration(0.0, 0.05);  // m/s^2 per sample
  StaticPeriodFinder finder;
  for (int k = 0; k <= static_cast<int>(total_s * 100.0); ++k) {
    const double t = 1000.0 + k * 0.01;
    Vec3 f(0.0, 0.0, 9.8);
    if (t - 1000.0 > rest_s) f += after(t - 1000.0 - rest_s);
    f += Vec3(vibration(rng), vibration(rng), vibration(rng));
    finder.add({t, Vec3(1e-7, 0.0, 7e-7), f * 0.01});
  }
  return finder.static_s();
}
}  // namespace

TEST(StaticPeriodFinder, TheStandstillEndsWhereTheVehiclePullsAwayAndNotWhereSomeoneGetsIn) {
  const auto pull_away = [](double) { return Vec3(0.0, 1.0, 0.0); };
  const std::optional<double> found = standstill(60.0, pull_away);
  ASSERT_TRUE(found);
  EXPECT_GE(*found, 57.0);
  EXPECT_LE(*found, 60.0);
  // Someone getting in tilts the car by 0.3 deg: 0.05 m/s^2 of gravity moves to the side.
  const auto gets_in = [](double) { return Vec3(9.8 * std::sin(0.3 * kDeg), 0.0, 0.0); };
  EXPECT_FALSE(standstill(60.0, gets_in));
  EXPECT_FALSE(standstill(200.0, pull_away));  // never moves within the file
}
