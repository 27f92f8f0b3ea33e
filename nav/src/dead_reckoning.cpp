#include "ldvrig/nav/dead_reckoning.hpp"

#include "ldvrig/nav/insmech.hpp"

namespace ldvrig::nav {

DeadReckoner::DeadReckoner(const NavState& start, const ImuSample& prev_sample, const LdvInstallation& ldv)
    : ldv_(ldv), cur_(start), prev_(start), prev_sample_(prev_sample) {}

void DeadReckoner::update(const ImuSample& s, const LdvSample* ldv) {
  const double dt = s.t - cur_.t;
  NavState next;
  next.t = s.t;
  next.q_b_n = attitude_update(cur_.q_b_n, coned_rotation(prev_sample_, s), extrapolated_mid_rates(cur_, prev_), dt);
  if (ldv != nullptr && ldv->valid) {
    const Mat3 C = next.q_b_n.toRotationMatrix();
    const Vec3 accel_n = C * s.dv / dt + Vec3(0.0, 0.0, -normal_gravity(cur_.pos.lat, cur_.pos.h));
    v_b_ = C.transpose() * ldv_velocity_n(ldv_, {ldv->v1, ldv->v2}, C, s.dtheta / dt, accel_n);
  }
  next.v_n = next.q_b_n * v_b_;
  next.pos = position_update(cur_.pos, cur_.v_n, next.v_n, dt);
  prev_ = cur_;
  cur_ = next;
  prev_sample_ = s;
}

namespace {

class LdvDeadReckoning final : public Navigator {
 public:
  LdvDeadReckoning(const std::filesystem::path& dir, const AlignmentResult& a, const LdvInstallation& ldv, DrCounters* counters)
      : dr_(a.state, a.last_sample, ldv), reader_(dir), counters_(counters) {
    has_next_ = reader_.next(next_);
  }

  void update(const ImuSample& s) override {
    // The LDV sample of this epoch: the latest one not after it (within a microsecond).
    const LdvSample* sample = nullptr;
    while (has_next_ && next_.t <= s.t + 1e-6) {
      current_ = next_;
      sample = &current_;
      count(current_);
      has_next_ = reader_.next(next_);
    }
    dr_.update(s, sample);
  }
  const NavState& state() const override { return dr_.state(); }

 private:
  void count(const LdvSample& x) {
    if (counters_ == nullptr) return;
    ++counters_->ldv_samples;
    if (!x.valid) ++counters_->ldv_invalid;
  }

  DeadReckoner dr_;
  DriveReader<LdvSample> reader_;
  DrCounters* counters_;
  LdvSample next_, current_;
  bool has_next_ = false;
};

}  // namespace

NavigatorFactory dead_reckoning_navigator(const std::filesystem::path& dir, const LdvInstallation& ldv, DrCounters* counters) {
  return [dir, ldv, counters](const AlignmentResult& a, const DriveReferences&) {
    return std::make_unique<LdvDeadReckoning>(dir, a, ldv, counters);
  };
}

}  // namespace ldvrig::nav
