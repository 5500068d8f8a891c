#include "nao_gait.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace gf::robots::nao {

double wrap_angle(double a) { return std::atan2(std::sin(a), std::cos(a)); }

Foot2 midpoint(const Foot2& a, const Foot2& b) {
  return {(a.x + b.x) / 2, (a.y + b.y) / 2, std::atan2(std::sin(a.yaw) + std::sin(b.yaw), std::cos(a.yaw) + std::cos(b.yaw))};
}

// ---------------------------------------------------------------------------------------------------------------
// Preview control. Plant: x(k+1) = A x(k) + B u(k), zmp = C x, with x = (c, c', c''), u = jerk. The augmented
// system (summed ZMP error first) gives the LQ gains Gi, Gx and the preview gains Gd(j) from the Riccati solution.
PreviewController::PreviewController(double T, double zc, double preview, double q_error, double r_jerk) : T_(T), zc_(zc) {
  using M3 = cv::Matx33d;
  using M4 = cv::Matx44d;
  using V3 = cv::Vec3d;
  using V4 = cv::Vec4d;
  const M3 A(1, T, T * T / 2, 0, 1, T, 0, 0, 1);
  const V3 B(T * T * T / 6, T * T / 2, T);
  const cv::Matx13d C(1, 0, -zc / 9.81);
  const cv::Matx13d CA = C * A;
  const double CB = (C * B)(0);
  M4 At = M4::zeros();
  At(0, 0) = 1;
  for (int j = 0; j < 3; ++j) At(0, j + 1) = CA(0, j);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) At(i + 1, j + 1) = A(i, j);
  const V4 Bt(CB, B[0], B[1], B[2]);
  M4 Q = M4::zeros();
  Q(0, 0) = q_error;
  M4 P = Q;
  for (int it = 0; it < 10000; ++it) {
    const V4 PB = P * Bt;
    const double s = r_jerk + Bt.dot(PB);
    const cv::Matx14d BtPA = (PB.t() * At);
    const M4 next = Q + At.t() * P * At - (BtPA.t() * BtPA) * (1.0 / s);
    double diff = 0;
    for (int i = 0; i < 16; ++i) diff = std::max(diff, std::abs(next.val[i] - P.val[i]));
    P = next;
    if (diff < 1e-13) break;
  }
  const V4 PB = P * Bt;
  const double s = r_jerk + Bt.dot(PB);
  const cv::Matx14d K = (PB.t() * At) * (1.0 / s);
  gi_ = K(0, 0);
  for (int j = 0; j < 3; ++j) gx_[j] = K(0, j + 1);
  const M4 Ac = At - cv::Matx41d(Bt[0], Bt[1], Bt[2], Bt[3]) * K;
  const V4 I(1, 0, 0, 0);
  V4 X = -(Ac.t() * P * I);
  const int N = std::max(1, static_cast<int>(std::lround(preview / T)));
  gd_.resize(static_cast<std::size_t>(N));
  gd_[0] = -gi_;
  for (int j = 1; j < N; ++j) {
    gd_[static_cast<std::size_t>(j)] = Bt.dot(X) / s;
    X = Ac.t() * X;
  }
}

// ---------------------------------------------------------------------------------------------------------------
LegChain LegChain::of(const Model& m, bool left) {
  LegChain c;
  c.left = left;
  const char* names[6] = {"HipYawPitch", "HipRoll", "HipPitch", "KneePitch", "AnklePitch", "AnkleRoll"};
  for (int i = 0; i < 6; ++i) {
    c.links[i] = m.joint_index(std::string(left ? "L" : "R") + names[i]);
    if (c.links[i] < 0) throw ModelError(m.source + ": the leg needs a joint " + (left ? "L" : "R") + names[i]);
  }
  c.hip = m.links[static_cast<std::size_t>(c.links[0])].origin;
  c.thigh = -m.links[static_cast<std::size_t>(c.links[3])].origin[2];
  c.tibia = -m.links[static_cast<std::size_t>(c.links[4])].origin[2];
  const Shape& foot = m.links[static_cast<std::size_t>(c.links[5])].shape;
  if (foot.kind == Shape::Box) {
    c.sole = -(foot.at[2] - foot.box[2] / 2);
    c.sole_x = foot.at[0];
  }
  return c;
}

bool LegChain::solve(const Pose3& ankle, double q[6]) const {
  bool ok = true;
  // The hip point seen from the ankle, in the foot's frame.
  const Vec3 v = ankle.R.t() * (hip - ankle.p);
  double d = cv::norm(v);
  const double reach = thigh + tibia;
  if (d > reach - 1e-6) {
    d = reach - 1e-6;
    ok = false;
  }
  const double cos_knee = std::clamp((thigh * thigh + tibia * tibia - d * d) / (2 * thigh * tibia), -1.0, 1.0);
  q[3] = M_PI - std::acos(cos_knee);
  q[5] = std::atan2(v[1], v[2]);
  const double ux = v[0], uz = std::hypot(v[1], v[2]);
  const double phi_w = std::atan2(-thigh * std::sin(q[3]), tibia + thigh * std::cos(q[3]));
  q[4] = phi_w - std::atan2(ux, uz);
  // What is left for the hip: R_thigh = R_ankle (R_y(knee + ankle) R_x(roll))^T = R_a(yawpitch) R_x(roll) R_y(pitch).
  const Mat3 Rt = ankle.R * (rot_y(q[3] + q[4]) * rot_x(q[5])).t();
  // The yaw-pitch axis is -z turned by +-45 degrees about x: in that turned frame it is a plain yaw.
  const double s = left ? 1 : -1;
  const Mat3 M = rot_x(-s * M_PI / 4) * Rt;  // = R_z(-s q0) R_x(q1 - s pi/4) R_y(q2)
  const double beta = std::asin(std::clamp(M(2, 1), -1.0, 1.0));
  const double gamma = std::atan2(-M(2, 0), M(2, 2));
  const double alpha = std::atan2(-M(0, 1), M(1, 1));
  q[0] = -s * alpha;
  q[1] = beta + s * M_PI / 4;
  q[2] = gamma;
  return ok;
}

// ---------------------------------------------------------------------------------------------------------------
namespace {
Foot2 offset(const Foot2& f, double fwd, double left) {
  const double c = std::cos(f.yaw), s = std::sin(f.yaw);
  return {f.x + c * fwd - s * left, f.y + s * fwd + c * left, f.yaw};
}
double smooth(double t) { return t * t * t * (10 + t * (-15 + 6 * t)); }
}  // namespace

std::vector<Footstep> plan_walk(const Foot2& left, const Foot2& right, int steps, double length, const GaitParams& g) {
  std::vector<Footstep> out;
  if (steps <= 0) return out;
  // Walk along the mean heading from the midpoint of the feet.
  const Foot2 mid = midpoint(left, right);
  bool left_moves = true;
  for (int k = 1; k <= steps; ++k) {
    // Steps 1..n-1 advance by `length` each; the last one closes the stance beside the other foot.
    const double at = (k < steps ? k : steps - 1) * length;
    out.push_back({left_moves, offset(mid, at, left_moves ? g.step_width / 2 : -g.step_width / 2)});
    left_moves = !left_moves;
  }
  return out;
}

std::vector<Footstep> plan_turn(const Foot2& left, const Foot2& right, double angle, const GaitParams& g) {
  std::vector<Footstep> out;
  const Foot2 mid = midpoint(left, right);
  const int pairs = std::max(1, static_cast<int>(std::ceil(std::abs(angle) / g.turn_per_step - 1e-9)));
  const bool left_first = angle > 0;  // the foot on the side of the turn opens first
  for (int k = 1; k <= pairs; ++k) {
    const Foot2 c{mid.x, mid.y, wrap_angle(mid.yaw + angle * k / pairs)};
    for (int side = 0; side < 2; ++side) {
      const bool l = (side == 0) == left_first;
      out.push_back({l, offset(c, 0, l ? g.step_width / 2 : -g.step_width / 2)});
    }
  }
  return out;
}

Gait::Gait(const GaitParams& g, double control_period, double com_height)
    : g_(g), pc_(control_period, com_height), zc_(com_height) {}

Foot2 Gait::zmp_of(const Foot2& f) const { return offset(f, g_.zmp_x, 0); }

void Gait::start(const Foot2& left, const Foot2& right, std::vector<Footstep> steps, double cx, double cy) {
  t_ = 0;
  sx_ = {cx, 0, 0, 0};
  sy_ = {cy, 0, 0, 0};
  left_at_.assign(1, left);
  right_at_.assign(1, right);
  set_steps(std::move(steps));
}

void Gait::build_phases() {
  // Phase k's timing and ZMP depend only on steps 0..k, so rebuilding after a cut keeps the past unchanged.
  const double ss = g_.step_time * (1 - g_.double_support), ds = g_.step_time * g_.double_support;
  auto mid = [&](const Foot2& l, const Foot2& r) { return zmp_of(midpoint(l, r)); };
  phases_.clear();
  double t = 0;
  Foot2 z = mid(left_at_[0], right_at_[0]);
  for (std::size_t k = 0; k < steps_.size(); ++k) {
    const Foot2 zs = zmp_of(steps_[k].left ? right_at_[k] : left_at_[k]);  // the other foot carries the weight
    const double shift = k == 0 ? g_.start_time : ds;
    phases_.push_back({t, t + shift, -1, z.x, z.y, zs.x, zs.y});
    t += shift;
    phases_.push_back({t, t + ss, static_cast<int>(k), zs.x, zs.y, zs.x, zs.y});
    t += ss;
    z = zs;
  }
  const Foot2 ce = mid(left_at_.back(), right_at_.back());
  const double back = std::max(ds, g_.end_time / 2);
  phases_.push_back({t, t + back, -1, z.x, z.y, ce.x, ce.y});
  t += back;
  phases_.push_back({t, t + g_.end_time, -1, ce.x, ce.y, ce.x, ce.y});
}

void Gait::set_steps(std::vector<Footstep> steps) {
  steps_ = std::move(steps);
  left_at_.resize(1);
  right_at_.resize(1);
  for (const auto& s : steps_) {
    left_at_.push_back(s.left ? s.to : left_at_.back());
    right_at_.push_back(s.left ? right_at_.back() : s.to);
  }
  build_phases();
}

double Gait::zmp_ref(double t, int axis) const {
  for (const auto& p : phases_) {
    if (t < p.t1) {
      const double a = std::clamp((t - p.t0) / std::max(1e-9, p.t1 - p.t0), 0.0, 1.0);
      return axis == 0 ? p.zx0 + (p.zx1 - p.zx0) * a : p.zy0 + (p.zy1 - p.zy0) * a;
    }
  }
  const Phase& e = phases_.back();
  return axis == 0 ? e.zx1 : e.zy1;
}

bool Gait::done() const { return phases_.empty() || t_ >= phases_.back().t1 - 1e-9; }

int Gait::stop_soon(int extra_steps) {
  // Keep every step whose swing has begun and `extra_steps` more (a change of plan inside the preview horizon
  // jolts the centre of mass: cutting at the step under way tipped the robot 15 degrees), then one closing step
  // beside the last planted foot, if needed.
  int keep = extra_steps;
  for (const auto& p : phases_)
    if (p.step >= 0 && p.t0 <= t_ + 1e-9) keep = p.step + 1 + extra_steps;
  if (keep >= planned_steps()) return planned_steps();
  std::vector<Footstep> steps(steps_.begin(), steps_.begin() + keep);
  if (!steps.empty()) {
    const Footstep& last = steps.back();
    const bool close_left = !last.left;
    const Foot2 target = offset(last.to, 0, close_left ? g_.step_width : -g_.step_width);
    const Foot2& mover = close_left ? left_at_[static_cast<std::size_t>(keep)] : right_at_[static_cast<std::size_t>(keep)];
    if (std::hypot(mover.x - target.x, mover.y - target.y) > 0.005 || std::abs(wrap_angle(mover.yaw - target.yaw)) > 0.02)
      steps.push_back({close_left, target});
  }
  set_steps(std::move(steps));
  return planned_steps();
}

GaitSample Gait::tick() {
  const double T = pc_.period();
  auto refx = [&](int j) { return zmp_ref(t_ + j * T, 0); };
  auto refy = [&](int j) { return zmp_ref(t_ + j * T, 1); };
  pc_.step(sx_, refx);
  pc_.step(sy_, refy);
  t_ += T;
  GaitSample s;
  s.com_x = sx_.c;
  s.com_y = sy_.c;
  s.zmp_x = sx_.zmp(zc_);
  s.zmp_y = sy_.zmp(zc_);
  s.ref_x = zmp_ref(t_, 0);
  s.ref_y = zmp_ref(t_, 1);
  // Feet: where they are before the current step, the swing foot on its way.
  int step = -1;
  double tau = 0;
  std::size_t before = 0;  // index into left_at_/right_at_
  for (const auto& p : phases_) {
    if (p.t0 > t_ + 1e-9) break;
    if (p.step >= 0) {
      step = p.step;
      tau = std::clamp((t_ - p.t0) / (p.t1 - p.t0), 0.0, 1.0);
      before = static_cast<std::size_t>(p.step) + (tau >= 1 ? 1 : 0);
    }
  }
  if (step >= 0 && tau >= 1) before = static_cast<std::size_t>(step) + 1;
  s.left = left_at_[std::min(before, left_at_.size() - 1)];
  s.right = right_at_[std::min(before, right_at_.size() - 1)];
  s.step = step;
  s.support = 0;
  if (step >= 0 && tau < 1) {
    const Footstep& fs = steps_[static_cast<std::size_t>(step)];
    const Foot2& from = fs.left ? left_at_[static_cast<std::size_t>(step)] : right_at_[static_cast<std::size_t>(step)];
    const double a = smooth(tau);
    Foot2 f{from.x + (fs.to.x - from.x) * a, from.y + (fs.to.y - from.y) * a, wrap_angle(from.yaw + wrap_angle(fs.to.yaw - from.yaw) * a)};
    const double lift = g_.swing_height * (1 - std::cos(2 * M_PI * tau)) / 2;
    if (fs.left) {
      s.left = f;
      s.left_lift = lift;
      s.support = -1;
    } else {
      s.right = f;
      s.right_lift = lift;
      s.support = 1;
    }
  }
  s.torso_yaw = midpoint(s.left, s.right).yaw;
  return s;
}

}  // namespace gf::robots::nao
