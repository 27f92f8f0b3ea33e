#include "ldvrig/nav/velocity_aided/dead_reckoning.hpp"

#include <algorithm>

#include "ldvrig/nav/drive_files/read_ahead.hpp"
#include "ldvrig/nav/inertial/insmech.hpp"

namespace ldvrig::nav {

template <class Sensor>
DeadReckoner<Sensor>::DeadReckoner(const NavState& start, const ConingSculling& history, const typename Sensor::Installed& sensor)
    : sensor_(sensor), cur_(start), prev_(start), history_(history) {}

template <class Sensor>
void DeadReckoner<Sensor>::update(const ImuSample& s, std::span<const typename Sensor::Sample> samples) {
  const double dt = s.t - cur_.t;
  NavState next;
  next.t = s.t;
  const LatitudeTerms& lat = lat_track_.at(cur_.pos.lat);
  const FrameRates mid = extrapolated_mid_rates(cur_, prev_, lat);
  next.q_b_n = attitude_update(cur_.q_b_n, history_.rotation(s), mid, dt);
  const double inv_dt = 1.0 / dt;
  const Vec3 rate_b = rate_over_ground_b(s, dt, cur_.q_b_n, mid);
  // The displacement over the epoch: trapezoidal through the velocity at its start, at each valid
  // sample inside it (with the attitude at the sample's time), and at its end.
  Vec3 moved = Vec3::Zero();
  double last_t = cur_.t;
  Vec3 last_v = cur_.v_n;
  for (const typename Sensor::Sample& x : samples) {
    if (!x.valid || x.t <= cur_.t) continue;  // an epoch's own samples only
    const double w = std::clamp((x.t - cur_.t) * inv_dt, 0.0, 1.0);
    const Mat3 C = cur_.q_b_n.slerp(w, next.q_b_n).toRotationMatrix();
    const Vec3 accel_b = s.dv * inv_dt + mid.gravity_n.z() * C.row(2).transpose();  // C_n_b g_n; for the delay term only
    v_b_ = Sensor::velocity_b(sensor_, x, rate_b, accel_b);
    const Vec3 v = C * v_b_;
    moved += 0.5 * (last_v + v) * (x.t - last_t);
    last_t = x.t;
    last_v = v;
  }
  next.v_n = next.q_b_n.toRotationMatrix() * v_b_;
  moved += 0.5 * (last_v + next.v_n) * (next.t - last_t);
  const Vec3 mean_v = moved * inv_dt;
  next.pos = position_update(cur_.pos, lat, mean_v, mean_v, dt);
  prev_ = cur_;
  cur_ = next;
  history_.push(s);
}

template class DeadReckoner<LdvDeadReckoningSensor>;
template class DeadReckoner<OdometerDeadReckoningSensor>;

namespace {

template <class Sensor>
class SensorDeadReckoning final : public Navigator {
 public:
  SensorDeadReckoning(const std::filesystem::path& dir, const AlignmentResult& a, const typename Sensor::Installed& sensor,
                      DrCounters* counters)
      : dr_(a.state, a.history, sensor), reader_(dir), counters_(counters) {
    // The samples of the alignment are not dead reckoning's: it starts at rest.
    while ((has_next_ = reader_.next(next_)) && next_.t <= a.state.t + 1e-6) count(next_);
  }

  void update(const ImuSample& s) override {
    // The samples of this epoch: those not after it (within a microsecond).
    epoch_.clear();
    while (has_next_ && next_.t <= s.t + 1e-6) {
      epoch_.push_back(next_);
      count(next_);
      has_next_ = reader_.next(next_);
    }
    dr_.update(s, epoch_);
  }
  const NavState& state() const override { return dr_.state(); }

 private:
  void count(const typename Sensor::Sample& x) {
    if (counters_ == nullptr) return;
    ++counters_->samples;
    if (!x.valid) ++counters_->invalid;
  }

  DeadReckoner<Sensor> dr_;
  ReadAhead<typename Sensor::Sample> reader_;
  DrCounters* counters_;
  typename Sensor::Sample next_;
  std::vector<typename Sensor::Sample> epoch_;
  bool has_next_ = false;
};

}  // namespace

NavigatorFactory dead_reckoning_navigator(const std::filesystem::path& dir, const LdvInstallation& ldv, DrCounters* counters) {
  return [dir, ldv, counters](const AlignmentResult& a, const DriveReferences&) {
    return std::make_unique<SensorDeadReckoning<LdvDeadReckoningSensor>>(dir, a, InstalledLdv(ldv), counters);
  };
}

NavigatorFactory odometer_dead_reckoning_navigator(const std::filesystem::path& dir, const OdometerInstallation& odometer,
                                                   DrCounters* counters) {
  return [dir, odometer, counters](const AlignmentResult& a, const DriveReferences&) {
    return std::make_unique<SensorDeadReckoning<OdometerDeadReckoningSensor>>(dir, a, InstalledOdometer(odometer), counters);
  };
}

}  // namespace ldvrig::nav
