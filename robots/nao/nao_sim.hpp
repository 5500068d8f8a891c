#pragma once
// A free-standing NAO in Bullet's Featherstone multibody: the model (nao_model.hpp) as a btMultiBody with a
// collider on every link, one position-target joint motor per actuator (max impulse = torque limit x step),
// joint limits, on a static ground box. Headless, fixed step (default 1/500 s, 50 solver iterations: the settings
// that stand still, docs/nao.md). The motion engine (nao_motion.hpp) sets joint targets; this class only steps the
// physics and reports what happened: base pose, centre of mass, which links touch the ground.
#include <memory>
#include <string>
#include <vector>

#include "nao_model.hpp"

namespace gf::robots::nao {

struct SimParams {
  int rate = 500;              ///< physics steps per second
  int iterations = 50;         ///< solver iterations
  double friction = 1.0;       ///< ground friction
  std::vector<double> mass_scale;  ///< per link, 1 = as modelled (empty: all 1)
  double kp = 0.2, kd = 1.0;   ///< Bullet motor blend factors (per step position error, velocity)
  double residual = 0;         ///< solver stops early below this squared residual (0 = all iterations)
  bool limits = true;          ///< joint-limit constraints (targets are clamped to the limits anyway)
};

/// A link's collider, for drawing: its world pose (at the collider's centre) and shape.
struct DrawShape {
  Pose3 pose;
  Shape shape;
  int link = 0;
};

class NaoSim {
 public:
  /// Builds the robot standing in `posture`, feet flat on the ground at the origin, facing +x.
  NaoSim(const Model& model, const SimParams& p = {}, const std::string& posture = "stand");
  ~NaoSim();
  NaoSim(const NaoSim&) = delete;
  NaoSim& operator=(const NaoSim&) = delete;

  const Model& model() const { return model_; }
  /// Joint targets (one per link, [0] unused) and their velocities; applied at every physics step. Targets outside
  /// a joint's limits are clamped; motors named alike (HipYawPitch) get one value: the first link's.
  void set_targets(const std::vector<double>& q, const std::vector<double>& qd);
  void step();                 ///< one physics step (once diverged: only the clock moves)
  /// A non-finite torso pose or velocity, or joint position or velocity, after a step: the simulation blew up (a NaN
  /// target or shove, an unstable model) and stopped stepping.
  bool diverged() const { return diverged_; }
  double time() const { return t_; }
  double dt() const { return 1.0 / p_.rate; }

  std::vector<double> joint_positions() const;
  Pose3 base_pose() const;      ///< torso joint frame in the world
  Vec3 centre_of_mass() const;  ///< of the whole robot, world
  Vec3 base_velocity() const;
  /// Links touching the ground this step (after step()).
  const std::vector<bool>& ground_contacts() const { return contact_; }
  bool link_on_ground(int link) const { return contact_[static_cast<std::size_t>(link)]; }
  /// Torso tilt from vertical (rad).
  double tilt() const;
  /// A shove: adds `dv` (m/s, world) to the torso's velocity (tests, the sweep's disturbances).
  void push(const Vec3& dv);
  /// A link's collider pose in the world (at the collider's centre).
  Pose3 link_pose(int link) const;
  /// Colliders for drawing.
  std::vector<DrawShape> shapes() const;
  /// Resets the robot to standing in `posture` at (x, y, yaw) on the ground.
  void reset(double x = 0, double y = 0, double yaw = 0, const std::string& posture = "stand");

 private:
  struct World;
  void build(const std::string& posture, double x, double y, double yaw);
  void read_contacts();
  Model model_;
  SimParams p_;
  std::unique_ptr<World> w_;
  std::vector<double> target_, target_vel_;
  std::vector<std::size_t> motor_source_;  ///< per link: the link whose target its motor takes
  std::vector<bool> contact_;
  double t_ = 0;
  bool diverged_ = false;
};

}  // namespace gf::robots::nao
