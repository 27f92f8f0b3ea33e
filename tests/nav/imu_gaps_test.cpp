// Gaps in the IMU data: the bridge on its own, then injected into a simulated drive (a lost row in
// a turn, a gap of 1 s) against the same drive whole.
#include "ldvrig/nav/inertial/imu_gaps.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <numbers>
#include <sstream>

#include "ldvrig/nav/simulator/drive_simulator.hpp"
#include "ldvrig/nav/velocity_aided/dead_reckoning.hpp"
#include "ldvrig/nav/velocity_aided/ldv_calibration.hpp"
#include "simulated_drive.hpp"
#include "test_util.hpp"

using namespace ldvrig::nav;

namespace {
constexpr double kDt = 0.01;

// A stream whose rates change linearly with time: what the bridge's interpolation restores exactly.
ImuSample linear_sample(int k) {
  const double t = k * kDt, mid = t - 0.5 * kDt;
  return {t, Vec3(0.1 + 0.02 * mid, -0.05, 0.3 * mid) * kDt, Vec3(0.2 * mid, 0.0, 9.8) * kDt};
}

std::vector<ImuSample> feed_all(ImuGapBridge& bridge, const std::vector<ImuSample>& rows, std::vector<ImuGap>* gaps = nullptr) {
  std::vector<ImuSample> out, batch;
  for (const ImuSample& s : rows) {
    const std::optional<ImuGap> gap = bridge.feed(s, batch);
    if (gap && gaps) gaps->push_back(*gap);
    out.insert(out.end(), batch.begin(), batch.end());
  }
  return out;
}

void expect_same(const ImuSample& a, const ImuSample& b) {
  EXPECT_NEAR(a.t, b.t, 1e-12);
  EXPECT_LT((a.dtheta - b.dtheta).norm(), 1e-12);
  EXPECT_LT((a.dv - b.dv).norm(), 1e-12);
}
}  // namespace

TEST(ImuGaps, AStreamWithoutGapsPassesUnchanged) {
  ImuGapBridge bridge(kDt);
  std::vector<ImuSample> rows;
  for (int k = 1; k <= 100; ++k) rows.push_back(linear_sample(k));
  const std::vector<ImuSample> out = feed_all(bridge, rows);
  ASSERT_EQ(out.size(), rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) expect_same(out[i], rows[i]);
  EXPECT_EQ(bridge.summary().gaps, 0u);
}

TEST(ImuGaps, LostRowsAreInterpolatedFromTheirNeighbours) {
  ImuGapBridge bridge(kDt);
  std::vector<ImuSample> rows;
  for (int k = 1; k <= 100; ++k)
    if (k < 40 || k > 42) rows.push_back(linear_sample(k));  // rows 40, 41, 42 lost
  std::vector<ImuGap> gaps;
  const std::vector<ImuSample> out = feed_all(bridge, rows, &gaps);
  ASSERT_EQ(out.size(), 100u);
  for (int k = 1; k <= 100; ++k) expect_same(out[k - 1], linear_sample(k));
  ASSERT_EQ(gaps.size(), 1u);
  EXPECT_NEAR(gaps[0].start_t, 0.39, 1e-12);
  EXPECT_NEAR(gaps[0].length_s, 0.03, 1e-12);
  EXPECT_FALSE(gaps[0].accumulated);
  EXPECT_FALSE(gaps[0].long_gap);
  EXPECT_EQ(bridge.summary().gaps, 1u);
  EXPECT_NEAR(bridge.summary().longest_s, 0.03, 1e-12);
}

TEST(ImuGaps, AnAccumulatedRowIsSharedOutEvenly) {
  ImuGapBridge bridge(kDt);
  std::vector<ImuSample> rows;
  for (int k = 1; k <= 10; ++k) rows.push_back(linear_sample(k));
  ImuSample merged = linear_sample(13);  // rows 11, 12 and 13 in one
  for (int k = 11; k <= 12; ++k) {
    merged.dtheta += linear_sample(k).dtheta;
    merged.dv += linear_sample(k).dv;
  }
  rows.push_back(merged);
  std::vector<ImuGap> gaps;
  const std::vector<ImuSample> out = feed_all(bridge, rows, &gaps);
  ASSERT_EQ(out.size(), 13u);
  ASSERT_EQ(gaps.size(), 1u);
  EXPECT_TRUE(gaps[0].accumulated);
  Vec3 sum = Vec3::Zero();
  for (std::size_t i = 10; i < 13; ++i) sum += out[i].dv;
  EXPECT_LT((sum - merged.dv).norm(), 1e-12);
  EXPECT_NEAR(out[11].t, 0.12, 1e-12);
  EXPECT_EQ(bridge.summary().accumulated, 1u);
}

TEST(ImuGaps, AGapJustPastOneAndAHalfIntervalsCountsAndALongOneEndsASegment) {
  ImuGapBridge bridge(kDt, 0.1);
  std::vector<ImuSample> rows = {linear_sample(1), linear_sample(2)};
  ImuSample jittered = linear_sample(3);
  jittered.t = 0.02 + 1.49 * kDt;  // jitter, no gap
  rows.push_back(jittered);
  ImuSample late = linear_sample(5);
  late.t = jittered.t + 1.51 * kDt;  // a gap: two samples at 0.755 intervals
  rows.push_back(late);
  rows.push_back(linear_sample(20));  // 14 rows lost: 0.14 s, beyond 0.1 s
  std::vector<ImuGap> gaps;
  const std::vector<ImuSample> out = feed_all(bridge, rows, &gaps);
  ASSERT_EQ(gaps.size(), 2u);
  EXPECT_FALSE(gaps[0].long_gap);
  EXPECT_TRUE(gaps[1].long_gap);
  EXPECT_EQ(bridge.summary().long_gaps, 1u);
  for (std::size_t i = 1; i < out.size(); ++i) EXPECT_LT(out[i].t - out[i - 1].t, 1.5 * kDt) << i;
}

TEST(ImuGaps, TheNominalIntervalOfAStreamIsItsMedianInterval) {
  std::vector<ImuSample> rows;
  for (int k = 1; k <= 50; ++k) rows.push_back(linear_sample(k));
  rows.push_back(linear_sample(80));
  EXPECT_NEAR(median_interval_s(rows), kDt, 1e-12);
}

namespace {

// The short scenario of seed 4 once, and the same drive with IMU rows taken out.
class ImuGapsOnADrive : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { whole_ = new ldvrig::test::SimulatedDrive; }
  static void TearDownTestSuite() {
    delete whole_;
    whole_ = nullptr;
  }

  // A copy of the drive without the IMU rows in [from_t, to_t).
  static void copy_without_imu_rows(const std::filesystem::path& to, double from_t, double to_t) {
    ldvrig::test::copy_drive_rows(whole_->dir.path(), to, [&](const std::string& file, const std::string& line) -> std::optional<std::string> {
      const double t = std::stod(line.substr(0, line.find(',')));
      if (file == "imu.csv" && t >= from_t - 1e-6 && t < to_t - 1e-6) return std::nullopt;
      return line;
    });
  }

  static CalibrationResult calibrate(const std::filesystem::path& dir, NavRunResult* nav = nullptr) {
    auto result = std::make_shared<CalibrationResult>();
    const NavRunResult r = run_navigation(dir, whole_->run(), ldv_calibration_navigator(dir, {}, result));
    if (nav) *nav = r;
    return *result;
  }

  static NavRunResult dead_reckon(const std::filesystem::path& dir) {
    LdvInstallation ldv;
    ldv.errors = whole_->config.ldv.truth;
    return run_navigation(dir, whole_->run(), dead_reckoning_navigator(dir, ldv));
  }

  static ldvrig::test::SimulatedDrive* whole_;
};
ldvrig::test::SimulatedDrive* ImuGapsOnADrive::whole_ = nullptr;

constexpr double kInTheFirstTurn = 200.0;  // short scenario: the first turn runs from 195 s to 207 s

}  // namespace

TEST_F(ImuGapsOnADrive, OneLostRowInATurnChangesNeitherTheCalibrationNorTheDeadReckoning) {
  ldvrig::test::TempDir lost;
  copy_without_imu_rows(lost.path(), kInTheFirstTurn, kInTheFirstTurn + (1.0 / whole_->config.imu_hz));
  const CalibrationResult a = calibrate(whole_->dir.path());
  NavRunResult nav;
  const CalibrationResult b = calibrate(lost.path(), &nav);
  EXPECT_EQ(nav.imu_gaps.gaps, 1u);
  EXPECT_NEAR(nav.imu_gaps.longest_s, (1.0 / whole_->config.imu_hz), 1e-6);
  EXPECT_EQ(b.restarts, 0u);
  EXPECT_LE(b.rejected_fixes, a.rejected_fixes + 1);
  EXPECT_LT(std::abs(b.ldv.phi_mz - a.ldv.phi_mz), a.sigma_ldv.x());
  EXPECT_LT(std::abs(b.ldv.dtheta1 - a.ldv.dtheta1), a.sigma_ldv.y());
  EXPECT_LT(std::abs(b.ldv.dtheta2 - a.ldv.dtheta2), a.sigma_ldv.z());

  const NavRunResult dr_whole = dead_reckon(whole_->dir.path()), dr_lost = dead_reckon(lost.path());
  ASSERT_TRUE(dr_whole.vs_truth && dr_lost.vs_truth);
  EXPECT_LT(std::abs(dr_lost.vs_truth->max_horizontal_m - dr_whole.vs_truth->max_horizontal_m), 0.1);
  EXPECT_LT(std::abs(dr_lost.vs_truth->max_altitude_m - dr_whole.vs_truth->max_altitude_m), 0.1);
}

TEST_F(ImuGapsOnADrive, ASecondLostInATurnEndsASegmentAndTheCalibrationHolds) {
  ldvrig::test::TempDir lost;
  copy_without_imu_rows(lost.path(), kInTheFirstTurn, kInTheFirstTurn + 1.0);
  NavRunResult nav;
  const CalibrationResult r = calibrate(lost.path(), &nav);
  EXPECT_EQ(nav.imu_gaps.long_gaps, 1u);
  EXPECT_EQ(r.restarts, 0u);
  EXPECT_LT(r.rejected_fixes, 10u);
  const LdvErrors& t = whole_->config.ldv.truth;
  EXPECT_LT(std::abs(r.ldv.phi_mz - t.phi_mz), 3.0 * r.sigma_ldv.x());
  EXPECT_LT(std::abs(r.ldv.dtheta1 - t.dtheta1), 3.0 * r.sigma_ldv.y());
  EXPECT_LT(std::abs(r.ldv.dtheta2 - t.dtheta2), 3.0 * r.sigma_ldv.z());
}
