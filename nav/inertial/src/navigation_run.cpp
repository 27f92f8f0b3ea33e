#include "ldvrig/nav/inertial/navigation_run.hpp"

#include <cmath>
#include <deque>
#include <tuple>
#include <limits>

#include "ldvrig/nav/drive_files/drive_io.hpp"
#include "ldvrig/nav/drive_files/read_ahead.hpp"
#include "ldvrig/nav/inertial/insmech.hpp"
#include "ldvrig/nav/inertial/imu_gaps.hpp"

namespace ldvrig::nav {

namespace {

Geodetic mean_position(const std::vector<GnssFix>& fixes, double from_t, double until_t) {
  double lat = 0.0, dlon = 0.0, h = 0.0;  // longitude about the first fix's: the mean of +179.9 and -179.9 deg is 180
  std::size_t n = 0;
  const GnssFix* first = nullptr;
  for (const GnssFix& f : fixes) {
    if (f.t < from_t - 1e-6) continue;
    if (f.t > until_t) break;
    if (!first) first = &f;
    lat += f.pos.lat;
    dlon += longitude_difference(f.pos.lon, first->pos.lon);
    h += f.pos.h;
    ++n;
  }
  if (n == 0)
    throw DriveFormatError("gnss.csv: no DGPS fix during the static period (t = " + std::to_string(from_t) + " to " + std::to_string(until_t) +
                           " s): cannot place the start");
  const auto dn = static_cast<double>(n);
  return {lat / dn, wrap_longitude(first->pos.lon + dlon / dn), h / dn};
}

double path_length(const std::vector<TruthSample>& truth, double from_t, double to_t) {
  double d = 0.0;
  for (std::size_t i = 1; i < truth.size(); ++i)
    if (truth[i - 1].t >= from_t && truth[i].t <= to_t) d += enu_offset(truth[i - 1].pos, truth[i].pos).norm();
  return d;
}

}  // namespace

DriveReferences load_references(const std::filesystem::path& dir) {
  DriveReferences r;
  r.gnss = read_all<GnssFix>(dir);
  if (r.gnss.empty()) throw DriveFormatError((dir / "gnss.csv").string() + ": no DGPS fixes");
  if (std::filesystem::exists(dir / "truth.csv")) r.truth = read_all<TruthSample>(dir);
  return r;
}

namespace {

// The IMU stream as the alignment and the navigator see it: gaps bridged (imu_gaps.hpp), then the
// known biases taken out (the first sample has no interval: as read). The samples of the static
// period are read ahead, raw, to find the nominal interval where the drive does not give it.
class ImuStream {
 public:
  ImuStream(const std::filesystem::path& dir, const NavRunOptions& o) : reader_(dir), biases_(o.imu_biases) {
    ImuSample s;
    while (reader_.next(s)) {
      raw_.push_back(s);
      if (s.t > raw_.front().t + o.static_s) break;
    }
    if (!o.imu_rate_hz && raw_.size() < 2)
      throw DriveFormatError((dir / "imu.csv").string() + ": fewer than two IMU samples: nothing to align or navigate with");
    if (raw_.empty()) throw DriveFormatError((dir / "imu.csv").string() + ": no IMU samples: nothing to align or navigate with");
    first_t_ = raw_.front().t;
    nominal_s_ = o.imu_rate_hz ? 1.0 / *o.imu_rate_hz : median_interval_s(raw_);
    bridge_.emplace(nominal_s_, o.max_bridged_gap_s);
  }

  // The next sample; gap: the gap just before it, where the bridge begins.
  bool next(ImuSample& out, std::optional<ImuGap>& gap) {
    gap.reset();
    if (pending_next_ == pending_.size()) {
      ImuSample raw;
      if (raw_next_ < raw_.size()) {
        raw = raw_[raw_next_++];
        if (raw_next_ == raw_.size()) raw_ = {};  // read ahead no longer
      } else if (!reader_.next(raw)) {
        return false;
      }
      gap = bridge_->feed(raw, pending_);
      pending_next_ = 0;
    }
    out = pending_[pending_next_++];
    if (biases_ && !std::isnan(prev_t_)) out = without_biases(out, biases_->gyro, biases_->accel, out.t - prev_t_);
    prev_t_ = out.t;
    return true;
  }

  const ImuGapSummary& gaps() const { return bridge_->summary(); }
  // Where the data begin: the start of the first sample's interval (the drive's clock may start
  // anywhere, a GPS week's seconds).
  double start_t() const { return first_t_ - nominal_s_; }
  double first_t() const { return first_t_; }

 private:
  ReadAhead<ImuSample> reader_;
  std::optional<ImuBiases> biases_;
  std::vector<ImuSample> raw_;
  std::size_t raw_next_ = 0;
  std::optional<ImuGapBridge> bridge_;
  std::vector<ImuSample> pending_;
  std::size_t pending_next_ = 0;
  double prev_t_ = std::numeric_limits<double>::quiet_NaN();
  double first_t_ = 0.0;
  double nominal_s_ = 0.0;
};

}  // namespace

StaticInterval static_period(const std::filesystem::path& dir, const NavRunOptions& o) {
  const ImuStream imu(dir, o);
  return {imu.start_t(), imu.start_t() + o.static_s};
}

NavRunResult run_navigation(const std::filesystem::path& dir, const NavRunOptions& o, const NavigatorFactory& make,
                            const std::function<void(double)>& progress) {
  // The IMU's reading starts first: it goes on while the references are read.
  ImuStream imu(dir, o);
  const DriveReferences refs = load_references(dir);

  // The static period, static_s from the start of the first IMU sample's interval: the start is the
  // mean of its DGPS fixes (better than the first alone).
  const StaticInterval period{imu.start_t(), imu.start_t() + o.static_s};
  const double static_from = period.from_t, static_end = period.end_t;
  std::vector<ImuSample> static_samples;
  ImuSample s;
  std::optional<ImuGap> gap;
  bool more = false;
  while ((more = imu.next(s, gap)) && s.t <= static_end) static_samples.push_back(s);
  if (static_samples.size() < 2 || static_samples.back().t - static_from < 0.9 * o.static_s)
    throw DriveFormatError((dir / "imu.csv").string() + ": the IMU data end before the static period of " +
                           std::to_string(o.static_s) + " s from their first sample (t = " + std::to_string(imu.first_t()) + " s) does");
  if (!more)
    throw DriveFormatError((dir / "imu.csv").string() + ": the IMU data end with the static period of " + std::to_string(o.static_s) +
                           " s: nothing to navigate after the alignment (static_s of drive.json, or --static-s)");

  NavRunResult result;
  try {
    result.alignment = align_static(static_samples, mean_position(refs.gnss, static_from, static_end), o.alignment);
  } catch (const AlignmentError& e) {
    throw DriveFormatError((dir / "imu.csv").string() + ": " + e.what());
  }
  // A static period that moved: the alignment ended where the motion began, and its start is
  // the fixes' mean up to there; the samples after it are the navigator's.
  std::deque<std::pair<ImuSample, std::optional<ImuGap>>> ahead;
  Geodetic& start = result.alignment.state.pos;
  if (result.alignment.motion_t) start = mean_position(refs.gnss, static_from, result.alignment.state.t);
  if (!o.gnss_antenna_b.isZero()) {
    const double h = start.h;  // the vertical channel's own: the navigators take heights from their references
    start = displace(start, -(result.alignment.state.q_b_n * o.gnss_antenna_b));
    start.h = h - (result.alignment.state.q_b_n * o.gnss_antenna_b).z();
  }
  if (result.alignment.motion_t) {
    for (const ImuSample& x : static_samples)
      if (x.t > result.alignment.state.t + 1e-9) ahead.emplace_back(x, std::nullopt);
  }
  ahead.emplace_back(s, gap);
  const auto next = [&](ImuSample& out, std::optional<ImuGap>& g) {
    if (ahead.empty()) return imu.next(out, g);
    std::tie(out, g) = ahead.front();
    ahead.pop_front();
    return true;
  };
  more = next(s, gap);
  static_samples = {};
  std::unique_ptr<Navigator> nav = make(result.alignment, refs);

  ErrorTracker vs_dgps(positions_of(refs.gnss), result.alignment.state.t);
  std::optional<ErrorTracker> vs_truth;
  if (!refs.truth.empty()) vs_truth.emplace(positions_of(refs.truth), result.alignment.state.t);

  const double t0 = result.alignment.state.t;
  const double t_end = refs.gnss.back().t;
  double next_row_t = t0;
  double next_progress = 0.0;
  // The solution where the fixes are: at its antenna.
  const auto at_antenna = [&](const NavState& x) {
    if (o.gnss_antenna_b.isZero()) return x;
    NavState a = x;
    a.pos = displace(x.pos, x.q_b_n * o.gnss_antenna_b);
    return a;
  };
  NavState prev = nav->state();
  NavState prev_antenna = at_antenna(prev);
  while (more) {
    if (gap) nav->imu_gap(*gap);
    nav->update(s);
    const NavState& cur = nav->state();
    const NavState cur_antenna = at_antenna(cur);
    vs_dgps.advance(prev_antenna, cur_antenna);
    prev_antenna = cur_antenna;
    if (vs_truth) vs_truth->advance(prev, cur);
    result.distance_m += enu_offset(prev.pos, cur.pos).norm();
    if (cur.t >= next_row_t) {
      const double max_age = 1.0;
      result.series.push_back({cur.t, vs_dgps.latest(cur.t, max_age),
                               vs_truth ? vs_truth->latest(cur.t, max_age) : std::nullopt});
      next_row_t += o.series_interval_s;
    }
    if (progress && t_end > t0 && (cur.t - t0) / (t_end - t0) >= next_progress) {
      progress(std::min(1.0, (cur.t - t0) / (t_end - t0)));
      next_progress += 0.01;
    }
    prev = cur;
    more = next(s, gap);
  }
  nav->finish();
  if (progress) progress(1.0);
  result.duration_s = prev.t - t0;
  result.imu_gaps = imu.gaps();
  result.vs_dgps = {vs_dgps.max_horizontal_m(), vs_dgps.max_up_m(), vs_dgps.count()};
  if (vs_truth) {
    result.vs_truth = ErrorSummary{vs_truth->max_horizontal_m(), vs_truth->max_up_m(), vs_truth->count()};
    result.truth_distance_m = path_length(refs.truth, t0, prev.t);
  }
  return result;
}

}  // namespace ldvrig::nav
