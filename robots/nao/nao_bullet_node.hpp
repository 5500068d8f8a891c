#pragma once
// NaoBullet — robot backend: P1's NAO humanoid simulated in Bullet (nao_motion.hpp): a free-standing biped that
// balances, walks by ZMP preview control, turns by stepping, sits and stands. Each new COMMAND (its reason is not
// "hold...") becomes a motion request: forward -> walk_forward(steps, or max_steps), backward -> walk_backward,
// turn_left / turn_right / turn_back, sit_down, stand_up, stop -> stand (a running walk ends at its next safe
// phase). A `stop` that only says the policy's step cap ran out ("step_cap: ...") is not a request: the NAO's walk
// ends by itself after its steps. The simulation follows the stream's clock (faster than real time on recorded
// input, paced by a live camera's timestamps). Safety: when the commands stop coming (a stalled or crashed vision
// side: no COMMAND packet for `command_timeout` s, at most 0.5) or the input ends (end of stream, Ctrl-C/SIGTERM),
// a walk or turn under way is told to stand at once and ends at its next safe phase; a sit or stand-up keyframe
// motion finishes. At the end it logs every motion with its steps and displacement, and writes the footprint plot
// and the robot video if asked for.
//
// Inputs:  COMMAND (Command)
// Outputs: STATE (RobotState): torso pose and heading, motion and phase, steps taken, fallen
//          VIEW (Frame): with `view: true`, the rendered robot at every frame, for OverlayWriter's SIDE input
//          (one video with what the camera saw and what the robot did); otherwise an empty image
//
//   - id: robot
//     type: NaoBullet
//     params: {footprints: out/p1_nao/footprints.png, robot_video: out/p1_nao/robot.avi}
//     inputs: {COMMAND: command}
//     outputs: {STATE: robot_state}
#include <memory>
#include <string>

#include "gf/param_schema.hpp"
#include "nao_motion.hpp"
#include "robot_video.hpp"

namespace gf {

struct NaoBulletParams : robots::RobotVideoParams {
  std::string model;  ///< robot description; empty = the built-in NAO V5
  int max_steps = 16, rate = 500, iterations = 50;
  double friction = 1.0, step_length = 0.05, step_time = 0.5;
  std::string footprints;
  double finish = 30;  ///< at most this long (simulated s) to finish the motion under way at the end
  double command_timeout = 0.5;  ///< no command for this long during a walk or turn: stand (s)
  static const ParamSchema<NaoBulletParams>& schema();
};

class NaoBulletNode : public Node {
 public:
  static constexpr In<Command> kCommand{"COMMAND", "the active command (CommandPolicy)"};
  static constexpr Out<RobotState> kState{"STATE", "torso pose, motion, phase, steps, fallen"};
  static constexpr Out<Frame> kView{"VIEW", "the rendered robot at this frame (param view: true; else an empty image)"};
  static NodeSpec spec();
  Status open(const Params& p) override;
  Status process(ProcessContext& ctx) override;
  Status close() override;

 private:
  NaoBulletParams cfg_;
  std::unique_ptr<robots::nao::NaoRobot> robot_;
  robots::RobotVideo video_;
  double t0_ = 0;
  bool started_ = false;
  std::string last_action_;
  double last_command_ = 0;  ///< simulated time of the last COMMAND packet
  bool locomotion() const;
  void stop_locomotion(double at, const char* why);
};

}  // namespace gf
