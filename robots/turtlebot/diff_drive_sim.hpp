#pragma once
// A Kobuki-sized differential-drive robot (TurtleBot 2) in Bullet: a cylindrical chassis, two motorised wheels on
// hinges, two frictionless casters, on a ground plane with friction; headless, at a fixed step. Commands are
// Twist-style (v, w) through a velocity smoother (speed limits, acceleration limits when speeding up, braking
// limits when slowing down, and a command timeout: no fresh command for `command_timeout` s -> brake to a stop). Odometry integrates the wheels' spin (encoders) and is
// reported beside the ground-truth pose. Figures from the Kobuki datasheet (docs/robots.md).
#include <memory>
#include <string>
#include <vector>

#include "scene_render.hpp"

namespace gf::robots {

struct DiffDriveParams {
  double wheel_separation = 0.230, wheel_radius = 0.035, wheel_mass = 0.1;
  double body_radius = 0.176, body_height = 0.109, body_mass = 2.4, clearance = 0.02;
  double caster_front = 0.115, caster_back = -0.135, caster_radius = 0.0175;
  double friction = 1.0;
  double max_linear = 0.7, max_angular = 3.14159265358979;  // m/s, rad/s
  double accel_linear = 0.3, accel_angular = 3.5;             // m/s^2, rad/s^2 (speeding up)
  double brake_linear = 4.0, brake_angular = 20.0;            // m/s^2, rad/s^2 (slowing down, stopping)
  double command_timeout = 0.3;                               // s
  double wheel_torque = 5.0;                                  // N m, the motors' limit
  int rate = 240;                                             // simulation steps per second
};

/// Speed-, acceleration- and braking-limited tracking of the commanded (v, w), zero after the command timeout.
/// From (v, w) a stop takes command_timeout + max(|v| / brake_linear, |w| / brake_angular) at most.
class VelocitySmoother {
 public:
  explicit VelocitySmoother(const DiffDriveParams& p) : p_(p) {}
  void command(double v, double w, double t);
  /// Advances by dt at time `now` (the end of the step); returns the smoothed (v, w) through the outputs.
  void step(double dt, double now, double& v, double& w);
  bool timed_out(double now) const { return now - last_ > p_.command_timeout + 1e-9; }

 private:
  DiffDriveParams p_;
  double tv_ = 0, tw_ = 0, v_ = 0, w_ = 0, last_ = -1e300;
};

struct Pose2 {
  double t = 0, x = 0, y = 0, theta = 0;
};

class DiffDriveSim {
 public:
  explicit DiffDriveSim(const DiffDriveParams& p = {});
  ~DiffDriveSim();
  DiffDriveSim(const DiffDriveSim&) = delete;
  DiffDriveSim& operator=(const DiffDriveSim&) = delete;

  /// A fresh (v, w) command at time t (s); speeds are clamped to the limits.
  void command(double v, double w, double t);
  /// Steps the simulation until its clock reaches t (whole steps).
  void advance_to(double t);
  double time() const { return t_; }

  Pose2 truth() const;       ///< ground truth: chassis pose
  Pose2 odometry() const;    ///< from the wheel encoders
  double speed() const;      ///< forward speed of the chassis (m/s)
  double turn_rate() const;  ///< yaw rate (rad/s)
  double commanded_v() const { return sv_; }  ///< the smoother's output
  double commanded_w() const { return sw_; }
  double distance() const { return dist_; }  ///< path length travelled (ground truth)
  /// Since when the robot stands still (smoother output zero, chassis below 5 mm/s and 0.02 rad/s); < 0 while it
  /// moves.
  double still_since() const { return still_since_; }
  /// The physics produced a non-finite pose or velocity (the robot is then failed: its state means nothing).
  bool diverged() const { return diverged_; }
  /// The robot's bodies for the offscreen renderer: chassis, wheels, casters and a heading marker.
  std::vector<Primitive> primitives() const;
  /// Poses every 50 ms, for plots (on a run past 20,000 of them: every 100 ms, 200 ms, ... so memory stays bounded).
  const std::vector<Pose2>& truth_track() const { return track_truth_; }
  const std::vector<Pose2>& odom_track() const { return track_odom_; }

 private:
  struct World;
  void step();
  DiffDriveParams p_;
  VelocitySmoother smoother_;
  std::unique_ptr<World> w_;
  double t_ = 0, sv_ = 0, sw_ = 0, dist_ = 0, still_since_ = 0;
  bool diverged_ = false;
  long long steps_ = 0;
  int track_every_ = 1;
  static constexpr std::size_t kTrackCap = 20000;
  Pose2 odom_;
  std::vector<Pose2> track_truth_, track_odom_;
};

/// A command as the robot received it: from time t (s), the twist (v m/s, w rad/s) it asked for.
struct CommandMark {
  double t = 0;
  std::string action;
  double v = 0, w = 0;
  double max_turn = 0;  ///< > 0: the command ends after turning this far (turn_back: pi)
};

/// The path a perfect robot would drive from the origin: the commanded twists integrated until `t_end`.
std::vector<Pose2> commanded_path(const std::vector<CommandMark>& commands, double t_end, double dt = 0.01);

/// A top-down plot of a run in metres: ground truth, odometry drawn over it, the commanded path, a numbered marker
/// where each command began (listed beside the plot), start and end, axes with units and a legend. Writes PNG (or
/// any format cv::imwrite knows from the extension). Returns false when the file cannot be written; throws
/// media::MediaUnavailable when the image module cannot be loaded (gf/media.hpp).
bool write_trajectory_plot(const std::string& path, const std::vector<Pose2>& truth, const std::vector<Pose2>& odom,
                           const std::string& title, const std::vector<CommandMark>& commands = {});

}  // namespace gf::robots
