#include "ldvrig/nav/drive_files/csv_reader.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include "ldvrig/nav/drive_files/drive_io.hpp"
#include "test_util.hpp"

using namespace ldvrig::nav;
using ::testing::HasSubstr;

namespace {
void write(const std::filesystem::path& p, const std::string& text) { std::ofstream(p) << text; }

// The message of the error that reading every record of a file raises.
template <class Record>
std::string read_error(const std::filesystem::path& dir) {
  try {
    read_all<Record>(dir);
  } catch (const DriveFormatError& e) {
    return e.what();
  }
  return "no error";
}
}  // namespace

TEST(CsvReader, ReadsColumnsByNameInAnyOrder) {
  ldvrig::test::TempDir d;
  write(d.path() / "ldv.csv", "valid,t,v2,v1\n1,0.01,2.5,3.5\n0,0.02,0,0\n\n");
  const std::vector<LdvSample> s = read_all<LdvSample>(d.path());
  ASSERT_EQ(s.size(), 2u);
  EXPECT_DOUBLE_EQ(s[0].v1, 3.5);
  EXPECT_DOUBLE_EQ(s[0].v2, 2.5);
  EXPECT_TRUE(s[0].valid);
  EXPECT_FALSE(s[1].valid);
}

TEST(CsvReader, AcceptsCrLfAndRefusesAFinalLineWithoutNewline) {
  ldvrig::test::TempDir d;
  write(d.path() / "ldv.csv", "t,v1,v2,valid\r\n0.01,1,2,1\r\n0.02,1,2,1\r\n");
  EXPECT_EQ(read_all<LdvSample>(d.path()).size(), 2u);
  // Cut inside the last field: "1.2503" became "1.25", still a number; the missing newline tells.
  for (const auto& [text, error] : {std::pair<std::string, std::string>{"t,v1,v2,valid\n0.01,1,2.5,1\n0.02,1,1.25", "ldv.csv:3: expected 4 fields, found 3"},
                                     {"t,v1,v2,valid\n0.01,1,2.5,1\n0.02,1,1.25,1", "ldv.csv:3: the last line has no newline"}}) {
    write(d.path() / "ldv.csv", text);
    try {
      read_all<LdvSample>(d.path());
      ADD_FAILURE() << "a file cut at its end was read";
    } catch (const DriveFormatError& e) {
      EXPECT_THAT(e.what(), ::testing::HasSubstr(error));
    }
  }
}

TEST(CsvReader, MalformedFilesNameFileLineAndProblem) {
  ldvrig::test::TempDir d;
  const std::string f = (d.path() / "ldv.csv").string();
  struct Case {
    std::string text, expected;
  };
  for (const Case& c : std::vector<Case>{
           {"", f + ":0: empty file"},
           {"t,v1,valid\n", f + ":1: missing column 'v2'"},
           {"t,v1,v2,valid\n0.01,1,2,1\n0.02,1,abc,1\n", f + ":3: column 'v2': not a number: 'abc'"},
           {"t,v1,v2,valid\n0.01,1,nan,1\n", f + ":2: column 'v2': not a finite number: 'nan'"},
           {"t,v1,v2,valid\n0.01,1,inf,1\n", f + ":2: column 'v2': not a finite number"},
           {"t,v1,v2,valid\n0.01,1,2,1\n0.02,1,2\n", f + ":3: expected 4 fields, found 3 (truncated line?)"},
           {"t,v1,v2,valid\n0.01,1,2,1,5\n", f + ":2: expected 4 fields, found 5"},
           {"t,v1,v2,valid\n0.02,1,2,1\n0.01,1,2,1\n", f + ":3: time goes backwards or repeats"},
           {"t,v1,v2,valid\n0.02,1,2,1\n0.02,1,2,1\n", f + ":3: time goes backwards or repeats"},
           {"t,v1,v2,valid\n0.01,1,2,7\n", f + ":2: valid must be 0 or 1"},
           {"t,v1,v2,valid\n0.01,1,,1\n", f + ":2: column 'v2': not a number: ''"},
           {"t,v1,v2,valid\n0.01,1,2.5x,1\n", f + ":2: column 'v2': not a number: '2.5x'"},
       }) {
    write(d.path() / "ldv.csv", c.text);
    EXPECT_THAT(read_error<LdvSample>(d.path()), HasSubstr(c.expected)) << c.text;
  }
}

TEST(CsvReader, GnssRangesAreChecked) {
  ldvrig::test::TempDir d;
  const std::string header = "t,lat_deg,lon_deg,h_m,sigma_e_m,sigma_n_m,sigma_u_m\n";
  write(d.path() / "gnss.csv", header + "0,95,112,50,0.1,0.1,0.02\n");
  EXPECT_THAT(read_error<GnssFix>(d.path()), HasSubstr("gnss.csv:2: lat_deg must lie in [-90, 90]"));
  write(d.path() / "gnss.csv", header + "0,28,112,50,-0.1,0.1,0.02\n");
  EXPECT_THAT(read_error<GnssFix>(d.path()), HasSubstr("gnss.csv:2: sigma_e_m"));
}

TEST(CsvReader, OdometerSpeedsAndTheirValidityAreChecked) {
  ldvrig::test::TempDir d;
  write(d.path() / "odo.csv", "t,speed_mps,valid\n0,12.5,1\n1,0,0\n");
  const std::vector<OdometerSample> odo = read_all<OdometerSample>(d.path());
  ASSERT_EQ(odo.size(), 2u);
  EXPECT_TRUE(odo[0].speed_mps == 12.5 && odo[0].valid && !odo[1].valid);
  write(d.path() / "odo.csv", "t,speed_mps,valid\n0,12.5,2\n");
  EXPECT_THAT(read_error<OdometerSample>(d.path()), HasSubstr("odo.csv:2: valid must be 0 or 1"));
  write(d.path() / "odo.csv", "t,speed_mps,valid\n0,150,1\n");
  EXPECT_THAT(read_error<OdometerSample>(d.path()), HasSubstr("odo.csv:2: speed_mps must lie in [-100, 100]"));
}

TEST(CsvReader, MissingFileIsAClearError) {
  ldvrig::test::TempDir d;
  EXPECT_THAT(read_error<ImuSample>(d.path()), HasSubstr("imu.csv: cannot open"));
}

TEST(CsvReader, WriterOutputReadsBackBitExact) {
  ldvrig::test::TempDir d;
  CsvRecordWriter<ImuSample> w(d.path());
  const ImuSample a{0.01, Vec3(3.2132831258210634e-07, -1e-300, 0.1), Vec3(1.0 / 3.0, 2e-15, 9.791711729808604e-2)};
  w.write(a);
  w.close();
  const std::vector<ImuSample> back = read_all<ImuSample>(d.path());
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].dtheta, a.dtheta);
  EXPECT_EQ(back[0].dv, a.dv);
}

TEST(CsvReader, LongLinesAcrossBufferBoundariesAreRead) {
  ldvrig::test::TempDir d;
  std::string text = "t,v1,v2,valid," + std::string(3 << 20, 'x') + "\n";
  text += "0.01,1,2,1,y\n";
  write(d.path() / "ldv.csv", text);
  EXPECT_EQ(read_all<LdvSample>(d.path()).size(), 1u);
}
