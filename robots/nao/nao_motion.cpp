#include "nao_motion.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sim_diverged.hpp"

namespace gf::robots::nao {

void tilt_of(const Mat3& R, double& pitch, double& roll) {
  // The torso's up axis in the heading frame: x component = forward lean, y = lean to the left.
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  const Vec3 up = rot_z(-yaw) * Vec3(R(0, 2), R(1, 2), R(2, 2));
  pitch = std::atan2(up[0], up[2]);
  roll = std::atan2(up[1], up[2]);
}

namespace {
double heading_of(const Mat3& R) { return std::atan2(R(1, 0), R(0, 0)); }
double ease(double t) { return (1 - std::cos(M_PI * std::clamp(t, 0.0, 1.0))) / 2; }
const char* const kMotions[] = {"stand", "walk_forward", "walk_backward", "turn_left", "turn_right", "turn_back",
                                "sit_down", "stand_up"};
}  // namespace

NaoRobot::NaoRobot(const Model& model, const SimParams& sp, const MotionParams& mp)
    : model_(model), mp_(mp), sim_(std::make_unique<NaoSim>(model_, sp)), legl_(LegChain::of(model_, true)),
      legr_(LegChain::of(model_, false)) {
  substeps_ = std::max(1, sp.rate / mp_.control_rate);
  stand_q_ = model_.posture("stand");
  // The stance's geometry: torso height above the soles, and the centre of mass in the torso frame.
  const auto fk = forward_kinematics(model_, stand_q_);
  const Vec3 ankle = fk[static_cast<std::size_t>(legl_.links[5])].p;
  torso_height_ = -ankle[2] + legl_.sole;
  com_in_torso_ = centre_of_mass(model_, stand_q_);
  reset();
}

NaoRobot::~NaoRobot() = default;

void NaoRobot::reset() {
  sim_->reset(0, 0, 0, "stand");
  plan_left_ = foot_at(stand_q_, true);  // the posture as planned (the simulation holds it in float)
  plan_right_ = foot_at(stand_q_, false);
  const Vec3 c = sim_->centre_of_mass();
  plan_com_x_ = c[0];
  plan_com_y_ = c[1];
  mode_ = Mode::Stand;
  motion_ = "stand";
  gait_.reset();
  pending_.reset();
  stopping_ = false;
  sitting_ = false;
  fallen_ = false;
  fall_reason_.clear();
  q_prev_ = stand_q_;
  q_cmd_ = stand_q_;
  foot_air_[0] = foot_air_[1] = false;
}

bool NaoRobot::request(const std::string& motion, int steps, std::string* why) {
  if (std::find(std::begin(kMotions), std::end(kMotions), motion) == std::end(kMotions))
    throw std::invalid_argument("unknown NAO motion '" + motion +
                                "' (stand, walk_forward, walk_backward, turn_left, turn_right, turn_back, sit_down, stand_up)");
  auto refuse = [&](const std::string& w) {
    if (why) *why = w;
    return false;
  };
  if (fallen_) return refuse("fallen (" + fall_reason_ + "): motions are ignored until reset");
  // Sitting, or on the way down: only stand_up (it may replace nothing else; a request after it waits for it).
  const bool down = sitting_ || motion_ == "sit_down";
  if (down && !(pending_ && pending_->motion == "stand_up")) {
    if (motion == "sit_down") return refuse("already sitting");
    if (motion != "stand_up") return refuse("sitting: only stand_up is accepted");
  } else if (down) {
    return refuse("sitting: stand_up is already requested; ask again once it runs");
  } else if (motion == "stand_up") {
    return refuse("already standing");
  }
  if (motion == "sit_down" && pending_ && pending_->motion == "sit_down") return refuse("already sitting");
  pending_ = Request{motion, steps, sim_->time()};
  if (mode_ == Mode::Gait && !stopping_) {
    gait_->stop_soon();
    stopping_ = true;
  }
  return true;
}

bool NaoRobot::idle() const { return !pending_ && (mode_ == Mode::Stand || mode_ == Mode::Sitting || fallen_); }

bool NaoRobot::settle(double limit) {
  const double end = sim_->time() + limit;
  while (!idle() && sim_->time() < end) advance_to(sim_->time() + 0.1);
  return idle();
}

void NaoRobot::advance_to(double t) {
  const double dt = sim_->dt();
  while (sim_->time() + dt <= t + 1e-9) {
    if (physics_steps_ % substeps_ == 0) {
      q_prev_ = q_cmd_;
      control_tick();
    }
    // Targets move linearly from the last tick's to this tick's over the control period.
    const double a = static_cast<double>(physics_steps_ % substeps_ + 1) / substeps_;
    const double Tc = 1.0 / mp_.control_rate;
    q_step_.resize(q_cmd_.size());
    qd_step_.resize(q_cmd_.size());
    for (std::size_t i = 0; i < q_cmd_.size(); ++i) {
      q_step_[i] = q_prev_[i] + (q_cmd_[i] - q_prev_[i]) * a;
      qd_step_[i] = (q_cmd_[i] - q_prev_[i]) / Tc;
    }
    sim_->set_targets(q_step_, qd_step_);
    sim_->step();
    ++physics_steps_;
    if (physics_steps_ % substeps_ == 0) {
      count_touchdowns();
      check_fall();
      if (physics_steps_ % (substeps_ * 5 * path_every_) == 0 && !sim_->diverged()) {
        const Pose3 b = sim_->base_pose();
        path_.push_back({sim_->time(), b.p[0], b.p[1], heading_of(b.R)});
        if (path_.size() >= 20000) {  // bounded on a run of any length: halve the resolution
          std::size_t k = 0;
          for (std::size_t i = 0; i < path_.size(); i += 2) path_[k++] = path_[i];
          path_.resize(k);
          path_every_ *= 2;
        }
      }
      if (on_tick) on_tick(*this);
    }
  }
}

void NaoRobot::begin(const std::string& motion, int steps, double t_request) {
  MotionRecord r;
  r.motion = motion;
  r.t_request = t_request;
  r.t_start = sim_->time();
  const Pose3 b = sim_->base_pose();
  r.x0 = b.p[0];
  r.y0 = b.p[1];
  r.heading0 = heading_of(b.R);
  motion_ = motion;
  stopping_ = false;
  if (motion == "stand") {
    r.t_end = r.t_start;
    r.x1 = r.x0, r.y1 = r.y0, r.heading1 = r.heading0;
    records_.push_back(r);
    mode_ = Mode::Stand;
    return;
  }
  if (motion == "walk_forward" || motion == "walk_backward" || motion.rfind("turn_", 0) == 0) {
    std::vector<Footstep> plan;
    const GaitParams& g = mp_.gait;
    if (motion == "walk_forward" || motion == "walk_backward") {
      const int n = std::clamp(steps <= 0 ? mp_.max_steps : steps, 1, std::max(1, mp_.max_steps));
      r.steps_requested = n;
      plan = plan_walk(plan_left_, plan_right_, n, motion == "walk_forward" ? g.step_length : -g.step_length * 0.6, g);
    } else {
      const double angle = motion == "turn_left" ? M_PI / 2 : motion == "turn_right" ? -M_PI / 2 : M_PI;
      plan = plan_turn(plan_left_, plan_right_, angle, g);
      r.steps_requested = static_cast<int>(plan.size());
    }
    gait_ = std::make_unique<Gait>(g, 1.0 / mp_.control_rate, com_in_torso_[2] + torso_height_);
    gait_->start(plan_left_, plan_right_, std::move(plan), plan_com_x_, plan_com_y_);
    mode_ = Mode::Gait;
    records_.push_back(r);
    return;
  }
  // Keyframe motions: joint-space postures with eased interpolation.
  keys_.clear();
  // The model's keyframes (robots/nao/nao_v5.yaml, `keyframes:`), or a plain default.
  if (motion == "stand_up") sitting_ = false;  // from here on the robot counts as getting up
  auto kf = model_.keyframes.find(motion);
  if (kf != model_.keyframes.end()) {
    for (const auto& [posture, seconds] : kf->second) keys_.push_back({model_.posture(posture), seconds});
  } else if (motion == "sit_down") {
    keys_.push_back({model_.posture(model_.postures.count("sit") ? "sit" : "stand"), 2.0});
  } else {
    keys_.push_back({stand_q_, 2.0});
  }
  key_ = 0;
  key_t_ = 0;
  key_from_ = q_cmd_;
  mode_ = Mode::Keyframes;
  records_.push_back(r);
}

void NaoRobot::finish_current() {
  if (records_.empty()) return;
  MotionRecord& r = records_.back();
  if (r.t_end >= 0) return;
  r.t_end = sim_->time();
  const Pose3 b = sim_->base_pose();
  r.x1 = b.p[0];
  r.y1 = b.p[1];
  r.heading1 = heading_of(b.R);
  r.fell = fallen_;
  r.preempted = stopping_ && pending_.has_value();
}

void NaoRobot::legs_for(Pose3& torso, const Foot2& left, double left_lift, const Foot2& right, double right_lift,
                        std::vector<double>& q) {
  // HipYawPitch is one motor for both legs. The torso's yaw is left free to make the two legs agree on it: the
  // left leg's HipYawPitch grows and the right's shrinks as the torso turns left, so the difference has one root;
  // a few secant steps find it, and both feet then get exactly their planned pose.
  double ql[6], qr[6];
  auto solve = [&](double yaw) {
    torso.R = rot_z(yaw);
    const Pose3 inv = torso.inverse();
    legl_.solve(inv * Pose3{rot_z(left.yaw), Vec3(left.x, left.y, legl_.sole + left_lift)}, ql);
    legr_.solve(inv * Pose3{rot_z(right.yaw), Vec3(right.x, right.y, legr_.sole + right_lift)}, qr);
    return ql[0] - qr[0];
  };
  double y0 = std::atan2(torso.R(1, 0), torso.R(0, 0));
  double f0 = solve(y0);
  double y1 = y0 - f0 / 2.83;
  for (int it = 0; it < 6 && std::abs(f0) > 1e-7; ++it) {
    const double f1 = solve(y1);
    if (std::abs(f1) < 1e-7 || std::abs(f1 - f0) < 1e-12) break;
    const double y2 = y1 - f1 * (y1 - y0) / (f1 - f0);
    y0 = y1;
    f0 = f1;
    y1 = y2;
  }
  solve(y1);
  for (int i = 0; i < 6; ++i) {
    q[static_cast<std::size_t>(legl_.links[i])] = ql[i];
    q[static_cast<std::size_t>(legr_.links[i])] = qr[i];
  }
  const double hyp = (ql[0] + qr[0]) / 2;
  q[static_cast<std::size_t>(legl_.links[0])] = hyp;
  q[static_cast<std::size_t>(legr_.links[0])] = hyp;
}

void NaoRobot::hold_stance(std::vector<double>& q) {
  const Mat3 R = rot_z(midpoint(plan_left_, plan_right_).yaw);
  const Vec3 p(plan_com_x_, plan_com_y_, 0);
  const Vec3 off = R * com_in_torso_;
  Pose3 torso{R, Vec3(p[0] - off[0], p[1] - off[1], torso_height_)};
  legs_for(torso, plan_left_, 0, plan_right_, 0, q);
}

void NaoRobot::feedback(std::vector<double>& q, int support) {
  double pitch = 0, roll = 0;
  tilt_of(sim_->base_pose().R, pitch, roll);
  const double Tc = 1.0 / mp_.control_rate;
  const double dp = (pitch - last_pitch_) / Tc, dr = (roll - last_roll_) / Tc;
  last_pitch_ = pitch;
  last_roll_ = roll;
  const double cp = mp_.pitch_gain * pitch + mp_.rate_gain * dp;
  const double cr = mp_.roll_gain * roll + mp_.rate_gain * dr;
  for (const LegChain* leg : {&legl_, &legr_}) {
    const bool on_ground = support == 0 || (support == 1) == leg->left;
    if (!on_ground) continue;
    q[static_cast<std::size_t>(leg->links[4])] += cp;
    q[static_cast<std::size_t>(leg->links[5])] += cr;
  }
}

void NaoRobot::control_tick() {
  std::vector<double> q = stand_q_;
  if (fallen_) {
    q = q_cmd_;  // hold whatever it had
  } else if (mode_ == Mode::Stand) {
    if (pending_) {
      Request r = *pending_;
      pending_.reset();
      begin(r.motion, r.steps, r.t);
      control_tick();
      return;
    }
    hold_stance(q);
    feedback(q, 0);
  } else if (mode_ == Mode::Gait) {
    const GaitSample s = gait_->tick();
    const Mat3 R = rot_z(s.torso_yaw);
    // Put the torso where the model's centre of mass lands on the planned one (a few fixed-point rounds).
    Pose3 torso{R, Vec3(s.com_x, s.com_y, torso_height_) - R * Vec3(com_in_torso_[0], com_in_torso_[1], 0)};
    for (int it = 0; it < 3; ++it) {
      legs_for(torso, s.left, s.left_lift, s.right, s.right_lift, q);
      const Vec3 c = centre_of_mass(model_, q, torso);
      torso.p[0] += s.com_x - c[0];
      torso.p[1] += s.com_y - c[1];
    }
    legs_for(torso, s.left, s.left_lift, s.right, s.right_lift, q);
    feedback(q, s.support);
    plan_left_ = s.left;
    plan_right_ = s.right;
    plan_com_x_ = s.com_x;
    plan_com_y_ = s.com_y;
    if (gait_->done()) {
      finish_current();
      mode_ = Mode::Stand;
      motion_ = "stand";
      stopping_ = false;
    }
  } else if (mode_ == Mode::Keyframes) {
    const Key& k = keys_[key_];
    key_t_ += 1.0 / mp_.control_rate;
    const double a = ease(key_t_ / k.duration);
    for (std::size_t i = 1; i < q.size(); ++i) q[i] = key_from_[i] + (k.q[i] - key_from_[i]) * a;
    if (key_t_ >= k.duration - 1e-9) {
      key_from_ = k.q;
      key_t_ = 0;
      if (++key_ == keys_.size()) {
        const bool sat = motion_ == "sit_down";
        finish_current();
        sitting_ = sat;
        mode_ = sat ? Mode::Sitting : Mode::Stand;
        motion_ = sat ? "sitting" : "stand";
        if (!sat) {
          // Back on its feet: the plan frame restarts where the feet are.
          plan_left_ = foot_now(true);
          plan_right_ = foot_now(false);
          const Vec3 c = sim_->centre_of_mass();
          plan_com_x_ = c[0];
          plan_com_y_ = c[1];
        }
      }
    }
  } else {  // Sitting
    q = key_from_;
    if (pending_) {
      Request r = *pending_;
      pending_.reset();
      begin(r.motion, r.steps, r.t);
    }
  }
  q_cmd_ = q;
}

Foot2 NaoRobot::foot_at(const std::vector<double>& q, bool left) const {
  const auto fk = forward_kinematics(model_, q, sim_->base_pose());
  const Pose3& a = fk[static_cast<std::size_t>((left ? legl_ : legr_).links[5])];
  return {a.p[0], a.p[1], heading_of(a.R)};
}

Foot2 NaoRobot::foot_now(bool left) const { return foot_at(sim_->joint_positions(), left); }

void NaoRobot::count_touchdowns() {
  // A step is a foot that left the ground, rose at least 5 mm, and came down again (a foot that only unloads
  // while the weight shifts is not a step).
  for (int side = 0; side < 2; ++side) {
    const LegChain& leg = side == 0 ? legl_ : legr_;
    const bool down = sim_->link_on_ground(leg.links[5]);
    const Shape& fs = model_.links[static_cast<std::size_t>(leg.links[5])].shape;
    const double rest = fs.kind == Shape::Box ? fs.box[2] / 2 : fs.radius;
    const double lift = sim_->link_pose(leg.links[5]).p[2] - rest;
    if (!down) {
      foot_air_[side] = foot_air_[side] || lift > 0.005;
      continue;
    }
    if (!foot_air_[side]) continue;
    foot_air_[side] = false;
    if (mode_ != Mode::Gait || records_.empty()) continue;
    ++records_.back().steps_taken;
    ++steps_total_;
    const Foot2 f = foot_now(side == 0);
    touchdowns_.push_back({sim_->time(), f.x, f.y, f.yaw, side == 0, static_cast<int>(records_.size()) - 1});
  }
}

void NaoRobot::check_fall() {
  if (fallen_) return;
  const std::string why = sim_->diverged() ? std::string(kDivergedReason) : fall_of_pose();
  if (why.empty()) return;
  fallen_ = true;
  fall_reason_ = why;
  if (!records_.empty() && records_.back().t_end < 0) finish_current();
  if (!records_.empty()) records_.back().fell = true;
  pending_.reset();
}

std::string NaoRobot::fall_of_pose() const {
  const Pose3 b = sim_->base_pose();
  // The crouched sit brings the torso down to about 0.23 m: the height limit is lower while sitting.
  const bool crouched = mode_ == Mode::Sitting || mode_ == Mode::Keyframes;
  const double low = crouched ? mp_.sit_fall_height : mp_.fall_height;
  std::string why;
  if (b.p[2] < low) why = cv::format("torso at %.3f m (below %.2f m)", b.p[2], low);
  const double tilt = sim_->tilt();
  if (why.empty() && tilt > mp_.fall_tilt) why = cv::format("tilted %.0f deg", tilt * 180 / M_PI);
  if (why.empty()) {
    for (std::size_t i = 0; i < model_.links.size(); ++i) {
      const int li = static_cast<int>(i);
      if (li == legl_.links[5] || li == legr_.links[5] || !sim_->link_on_ground(li)) continue;
      if (crouched && std::find(model_.seat.begin(), model_.seat.end(), model_.links[i].name) != model_.seat.end()) continue;
      why = model_.links[i].name + " touched the ground";
      break;
    }
  }
  return why;
}

NaoStatus NaoRobot::status() const {
  NaoStatus s;
  const Pose3 b = sim_->base_pose();
  s.x = b.p[0];
  s.y = b.p[1];
  s.z = b.p[2];
  s.heading = heading_of(b.R);
  const Vec3 c = sim_->centre_of_mass();
  s.com_x = c[0];
  s.com_y = c[1];
  s.com_z = c[2];
  s.tilt = sim_->tilt();
  s.motion = fallen_ ? "fallen" : motion_;
  s.steps = steps_total_;
  s.fallen = fallen_;
  s.fall_reason = fall_reason_;
  switch (mode_) {
    case Mode::Stand: s.phase = pending_ ? "starting" : "standing"; break;
    case Mode::Gait: s.phase = stopping_ ? "stopping" : "stepping"; break;
    case Mode::Keyframes: s.phase = "keyframe " + std::to_string(key_ + 1) + "/" + std::to_string(keys_.size()); break;
    case Mode::Sitting: s.phase = "sitting"; break;
  }
  if (fallen_) s.phase = "fallen";
  return s;
}

}  // namespace gf::robots::nao
