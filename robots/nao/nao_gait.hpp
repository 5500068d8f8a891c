#pragma once
// The NAO's walking engine, in plain doubles:
//   footstep plan -> ZMP reference -> ZMP preview control on the linear inverted pendulum (Kajita et al., ICRA 2003,
//   with the integral-action form of Katayama et al.) -> centre-of-mass trajectory -> analytical leg inverse
//   kinematics (the NAO's 45-degree HipYawPitch handled as in Graf et al. 2009 / Kofinas et al. 2013).
#include <deque>
#include <vector>

#include "nao_model.hpp"

namespace gf::robots::nao {

/// A foot's place on the ground: the ankle's projection (x, y) and yaw.
struct Foot2 {
  double x = 0, y = 0, yaw = 0;
};

/// Discrete-time ZMP preview controller for one axis (the same gains serve x and y).
class PreviewController {
 public:
  /// T: control period (s); zc: centre-of-mass height (m); preview: seconds looked ahead.
  PreviewController(double T, double zc, double preview = 1.6, double q_error = 1.0, double r_jerk = 1e-6);
  int horizon() const { return static_cast<int>(gd_.size()); }
  double period() const { return T_; }
  /// One axis' state: position, velocity, acceleration of the centre of mass, and the summed ZMP error.
  struct State {
    double c = 0, v = 0, a = 0, err = 0;
    double zmp(double zc) const { return c - zc / 9.81 * a; }
  };
  /// Advances `s` by one period; `ref(j)` is the ZMP reference j periods ahead (j = 0 is now).
  template <class Ref>
  void step(State& s, const Ref& ref) const {
    s.err += s.zmp(zc_) - ref(0);
    double u = -gi_ * s.err - (gx_[0] * s.c + gx_[1] * s.v + gx_[2] * s.a);
    for (int j = 1; j <= horizon(); ++j) u -= gd_[static_cast<std::size_t>(j - 1)] * ref(j);
    const double T = T_;
    s.c += T * s.v + T * T / 2 * s.a + T * T * T / 6 * u;
    s.v += T * s.a + T * T / 2 * u;
    s.a += T * u;
  }

 private:
  double T_, zc_, gi_ = 0;
  double gx_[3] = {0, 0, 0};
  std::vector<double> gd_;
};

/// Leg inverse kinematics of the model: the ankle frame's pose in the torso frame -> 6 joint angles
/// (HipYawPitch, HipRoll, HipPitch, KneePitch, AnklePitch, AnkleRoll). Returns false when the pose is out of reach
/// (the angles are then the nearest reachable ones).
struct LegChain {
  int links[6] = {0, 0, 0, 0, 0, 0};  ///< model link index of each joint
  Vec3 hip{0, 0, 0};                  ///< hip point in the torso frame
  double thigh = 0.1, tibia = 0.1029;
  bool left = true;
  double sole = 0.04511;               ///< ankle height above the sole
  double sole_x = 0.0225;              ///< sole centre ahead of the ankle
  static LegChain of(const Model& m, bool left);
  bool solve(const Pose3& ankle_in_torso, double q[6]) const;
};

/// The timed plan of a walk: double and single support phases, the swing foot's path, the ZMP reference.
struct GaitParams {
  double step_time = 0.5;      ///< s per step (single + double support)
  double double_support = 0.2; ///< share of step_time with both feet down
  double swing_height = 0.02;  ///< m
  double step_length = 0.05;   ///< m
  double step_width = 0.10;    ///< m between the ankles
  double turn_per_step = 0.35; ///< rad, most a foot opens per step
  double zmp_x = 0.015;        ///< ZMP ahead of the ankle in single support (m)
  double start_time = 0.5;     ///< s to shift the weight before the first step
  double end_time = 0.6;       ///< s to settle after the last step
};

struct Footstep {
  bool left = true;  ///< which foot moves
  Foot2 to;
};

/// Footstep plans from a stance (both feet side by side or not): the first step moves the foot that opens the way.
std::vector<Footstep> plan_walk(const Foot2& left, const Foot2& right, int steps, double length, const GaitParams& g);
std::vector<Footstep> plan_turn(const Foot2& left, const Foot2& right, double angle, const GaitParams& g);

/// What the gait wants at one instant.
struct GaitSample {
  Foot2 left, right;
  double left_lift = 0, right_lift = 0;  ///< sole height above the ground
  double com_x = 0, com_y = 0, zmp_x = 0, zmp_y = 0, ref_x = 0, ref_y = 0;
  double torso_yaw = 0;
  int support = 0;  ///< 0 both, 1 left, -1 right
  int step = -1;    ///< the step being taken (index in the plan), -1 before the first
};

class Gait {
 public:
  Gait(const GaitParams& g, double control_period, double com_height);
  /// Starts a plan from the current feet; the centre of mass is at (cx, cy), at rest.
  void start(const Foot2& left, const Foot2& right, std::vector<Footstep> steps, double cx, double cy);
  /// Cuts the plan short: finishes the step under way and `extra_steps` more as planned, then one closing step
  /// that puts the feet side by side. Returns the steps now planned.
  int stop_soon(int extra_steps = 1);
  bool done() const;
  /// Advances by one control period and returns the sample at the new time.
  GaitSample tick();
  double time() const { return t_; }
  int planned_steps() const { return static_cast<int>(steps_.size()); }
  const std::vector<Footstep>& steps() const { return steps_; }

 private:
  struct Phase {
    double t0, t1;
    int step;  ///< -1: double support; else single support of this step
    double zx0, zy0, zx1, zy1;
  };
  void build_phases();
  void set_steps(std::vector<Footstep> steps);
  double zmp_ref(double t, int axis) const;
  Foot2 zmp_of(const Foot2& f) const;
  GaitParams g_;
  PreviewController pc_;
  double zc_;
  double t_ = 0;
  std::vector<Footstep> steps_;
  std::vector<Foot2> left_at_, right_at_;  ///< feet before each step (index k), and after the last (size + 1)
  std::vector<Phase> phases_;
  PreviewController::State sx_, sy_;
};

double wrap_angle(double a);
/// Halfway between two feet: the mean position and the mean heading.
Foot2 midpoint(const Foot2& a, const Foot2& b);

}  // namespace gf::robots::nao
