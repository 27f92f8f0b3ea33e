#include "ldvrig/nav/inertial/pure_ins.hpp"

#include <algorithm>

namespace ldvrig::nav {

VerticalReference::VerticalReference(const DriveReferences& refs) {
  if (!refs.truth.empty()) {
    heights_ = positions_of(refs.truth);
    for (const TruthSample& s : refs.truth) vu_.push_back(s.v_n.z());
  } else {
    heights_ = positions_of(refs.gnss);
  }
}

std::pair<double, double> VerticalReference::at(double t) {
  constexpr double kMaxGapS = 1e9;  // the reference is held across outages
  const double tc = std::clamp(t, heights_.front().t, heights_.back().t);
  const double h = interpolate(heights_, tc, kMaxGapS, cursor_)->h;
  if (!vu_.empty()) {
    const std::size_t i = cursor_;
    if (i + 1 >= heights_.size()) return {h, vu_.back()};
    const double w = (tc - heights_[i].t) / (heights_[i + 1].t - heights_[i].t);
    return {h, vu_[i] + w * (vu_[i + 1] - vu_[i])};
  }
  const double ta = std::max(heights_.front().t, tc - 0.5), tb = std::min(heights_.back().t, tc + 0.5);
  if (tb <= ta) return {h, 0.0};
  const double ha = interpolate(heights_, ta, kMaxGapS, cursor_a_)->h;
  const double hb = interpolate(heights_, tb, kMaxGapS, cursor_b_)->h;
  return {h, (hb - ha) / (tb - ta)};
}

void follow_vertical_reference(Strapdown& ins, VerticalReference& reference, const Vec3& antenna_b) {
  NavState st = ins.state();
  const auto [h, vu] = reference.at(st.t);
  st.pos.h = antenna_b.isZero() ? h : h - (st.q_b_n * antenna_b).z();
  st.v_n.z() = vu;
  ins.set_state(st);
}

namespace {

class PureIns final : public Navigator {
 public:
  PureIns(const AlignmentResult& a, const DriveReferences& refs) : ins_(a.state, a.history), vertical_(refs) {}
  void update(const ImuSample& s) override {
    ins_.update(s);
    follow_vertical_reference(ins_, vertical_);
  }
  const NavState& state() const override { return ins_.state(); }

 private:
  Strapdown ins_;
  VerticalReference vertical_;
};

}  // namespace

NavigatorFactory pure_ins_navigator() {
  return [](const AlignmentResult& a, const DriveReferences& refs) { return std::make_unique<PureIns>(a, refs); };
}

}  // namespace ldvrig::nav
