#include "ldvrig/nav/velocity_aided/integrated_navigation.hpp"

#include <algorithm>
#include <cmath>

namespace ldvrig::nav {

namespace {

bool inside(double t, const GnssOutage& o) { return t >= o.start_s && t < o.start_s + o.duration_s; }

// Path length of a sequence of positions between two times.
template <typename Sample>
double path_between(const std::vector<Sample>& samples, double from_t, double to_t) {
  double d = 0.0;
  for (std::size_t i = 1; i < samples.size(); ++i)
    if (samples[i - 1].t >= from_t && samples[i].t <= to_t) {
      const Vec3 step = enu_offset(samples[i - 1].pos, samples[i].pos);
      d += step.head<2>().norm();
    }
  return d;
}

}  // namespace

std::vector<GnssOutage> gaps_in(const std::vector<GnssFix>& fixes, double min_gap_s) {
  std::vector<GnssOutage> gaps;
  for (std::size_t i = 1; i < fixes.size(); ++i) {
    const double gap = fixes[i].t - fixes[i - 1].t;
    // The outage starts where a fix was due after the last one.
    if (gap > min_gap_s) gaps.push_back({fixes[i - 1].t, gap});
  }
  return gaps;
}

NavigatorFactory integrated_navigator(const std::filesystem::path& dir, const CalibrationOptions& navigation,
                                      const std::vector<GnssOutage>& outages, std::shared_ptr<CalibrationResult> result) {
  CalibrationOptions options = navigation;
  options.report_track = options.bridge_outages = true;
  const NavigatorFactory filter = ldv_calibration_navigator(dir, options, std::move(result));
  return [filter, outages](const AlignmentResult& a, const DriveReferences& refs) {
    // The filter keeps its reference to the fixes: they must outlive it, as refs do.
    auto masked = std::make_shared<DriveReferences>(refs);
    std::erase_if(masked->gnss, [&](const GnssFix& f) {
      return std::any_of(outages.begin(), outages.end(), [&](const GnssOutage& o) { return inside(f.t, o); });
    });
    struct Holder final : Navigator {
      std::shared_ptr<DriveReferences> refs;
      std::unique_ptr<Navigator> inner;
      void update(const ImuSample& s) override { inner->update(s); }
      void imu_gap(const ImuGap& g) override { inner->imu_gap(g); }
      const NavState& state() const override { return inner->state(); }
      void finish() override { inner->finish(); }
    };
    auto holder = std::make_unique<Holder>();
    holder->refs = masked;
    holder->inner = filter(a, *masked);
    return holder;
  };
}

std::vector<OutageScore> score_outages(const NavRunResult& run, const DriveReferences& refs, const std::vector<GnssOutage>& outages) {
  std::vector<OutageScore> scores;
  const bool truth = !refs.truth.empty();
  for (const GnssOutage& o : outages) {
    OutageScore s;
    s.outage = o;
    s.against_truth = truth;
    const double end = o.start_s + o.duration_s;
    s.distance_m = truth ? path_between(refs.truth, o.start_s, end) : path_between(refs.gnss, o.start_s, end);
    for (const ErrorSeriesRow& row : run.series) {
      if (row.t < o.start_s || row.t > end + 1.0) continue;
      const std::optional<PositionError>& e = truth ? row.truth : row.dgps;
      if (!e) continue;
      s.max_horizontal_error_m = std::max(s.max_horizontal_error_m, e->horizontal());
      if (s.epochs == 0) s.start_horizontal_error_m = e->horizontal();  // what the outage began with
      if (row.t <= end) s.end_horizontal_error_m = e->horizontal();  // the last epoch inside it
      s.max_altitude_error_m = std::max(s.max_altitude_error_m, std::abs(e->enu.z()));
      ++s.epochs;
    }
    s.error_pct_distance = s.distance_m > 0.0 ? 100.0 * s.max_horizontal_error_m / s.distance_m : 0.0;
    s.end_error_pct_distance = s.distance_m > 0.0 ? 100.0 * s.end_horizontal_error_m / s.distance_m : 0.0;
    scores.push_back(s);
  }
  return scores;
}

}  // namespace ldvrig::nav
