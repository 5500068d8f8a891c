#pragma once
// TurtlebotBullet — robot backend: P2's TurtleBot 2 (Kobuki base) simulated in Bullet (diff_drive_sim.hpp).
// Each COMMAND advances the simulation to the command's timestamp, then sets the smoother's target:
// forward +linear_speed, backward -linear_speed, turn_left +angular_speed, turn_right -angular_speed,
// turn_back = turn_left until the heading has turned by pi, stop/sit_down/stand_up = 0 (a command's own non-zero
// linear/angular override the speeds, never past max_linear/max_angular). Safety: without a fresh command for
// command_timeout s the robot brakes; params whose worst-case stop (command_timeout + max speed / brake) would end
// later than 0.5 s after the last command are validation errors. The simulation follows the stream's clock: faster than real time when
// replaying recorded data, paced to the wall clock by a live camera's timestamps. At the end it lets the robot brake
// to a stop, logs distance and odometry error, and writes a top-down trajectory plot (`trajectory`) and, with
// `robot_video` (or `gestureflow run --robot-video`), a rendered video of the simulated robot.
//
// Inputs:  COMMAND (Command)
// Outputs: STATE (RobotState): ground-truth pose, velocities, odometry; mode = the action being executed
//          VIEW (Frame): with `view: true`, the rendered robot at every frame (for OverlayWriter's SIDE input)
//
//   - id: robot
//     type: TurtlebotBullet
//     params: {linear_speed: 0.2, angular_speed: 1.0, trajectory: out/p2_turtlebot/trajectory.png}
//     inputs: {COMMAND: command}
//     outputs: {STATE: robot_state}
#include <memory>
#include <optional>
#include <string>


#include "diff_drive_sim.hpp"
#include "gf/param_schema.hpp"
#include "robot_video.hpp"
#include "twist_limits.hpp"

namespace gf {

struct TurtlebotBulletParams : robots::RobotVideoParams, robots::TwistLimitParams {
  double accel_linear = 0.3, accel_angular = 3.5, brake_linear = 4.0, brake_angular = 20.0;
  double friction = 1.0;
  int rate = 240;
  std::string trajectory;
  static const ParamSchema<TurtlebotBulletParams>& schema();
};

class TurtlebotBulletNode : public Node {
 public:
  static constexpr In<Command> kCommand{"COMMAND", "the active command (CommandPolicy)"};
  static constexpr Out<RobotState> kState{"STATE", "pose, velocities, odometry"};
  static constexpr Out<Frame> kView{"VIEW", "the rendered robot at this frame (param view: true; else an empty image)"};
  static NodeSpec spec();
  Status open(const Params& p) override;
  Status process(ProcessContext& ctx) override;
  Status close() override;

 private:
  robots::DiffDriveParams dp_;
  TwistLimits limits_;
  std::unique_ptr<robots::DiffDriveSim> sim_;
  double v_ = 0.2, w_ = 1.0, t0_ = 0, last_command_ = 0;
  bool started_ = false, was_moving_ = false;
  std::string trajectory_, action_;
  std::vector<robots::CommandMark> marks_;  // every command change, for the trajectory plot
  std::optional<double> turn_back_from_;  ///< heading when turn_back began
  double turned_ = 0, last_heading_ = 0;
  void capture_until(double t);
  cv::Mat render() const;
  bool view_ = false;
  cv::Size video_size_{480, 360};
  robots::RobotVideo video_;
};

}  // namespace gf
