#pragma once
// CommandPolicy — gestures to robot commands, robot-agnostic (both papers' command stage):
//   - `commands`: gesture label -> action (forward, backward, turn_left, turn_right, stop, turn_back, sit_down,
//     stand_up), or -> {action, linear, angular, steps} to set the command's parameters;
//   - a gesture counts when its score is >= min_score and it is the label of at least `vote_n` of the last
//     `vote_window` frames (the current one included);
//   - `refractory` seconds after an accepted gesture, frames are not acted on (P1: 3 s);
//   - `only_after`: action -> the actions accepted after it (P1: {sit_down: [stand_up]});
//   - `max_steps`: walking commands (forward, backward) carry at most this many steps (P1: 16); the walk expires
//     after steps x `step_period` seconds and the policy switches to stop (the gesture that started it must be
//     lowered before it starts another walk: holding it up does not walk on past the cap);
//   - `watchdog`: while a motion command is active, `stop` when no gesture has been recognised for this long.
// Time is the frames' timestamps, so a replay gives the same commands as the live run.
//
// Inputs:  GESTURE (Gesture)
// Outputs: COMMAND (Command) on every frame: the active command. Its `reason` says why it changed on this frame
//          ("gesture 1 (3 of 5 frames)", "step_cap: 16 steps done", "watchdog: no gesture for 2.0 s"), or
//          "hold", or "hold; suppressed <label>: <why>" when a counted gesture was not acted on.
// Every accepted, suppressed and expired command is also logged (info) with its reason.
//
//   - id: policy
//     type: CommandPolicy
//     params:
//       commands: {"1": forward, "2": backward, "3": turn_left, "4": turn_right, "5": stop}
//       vote_n: 3
//       vote_window: 5
//       watchdog: 2.0
//     inputs: {GESTURE: gesture}
//     outputs: {COMMAND: command}
#include <deque>
#include <map>
#include <set>
#include <string>

#include "gf/param_schema.hpp"

namespace gf {

struct CommandPolicyParams {
  YAML::Node commands, only_after;
  double min_score = 0;
  int vote_n = 1, vote_window = 1;
  double refractory = 0;
  int max_steps = 0;
  double step_period = 0.5, watchdog = 0;
  static const ParamSchema<CommandPolicyParams>& schema();
};

class CommandPolicyNode : public Node {
 public:
  static constexpr In<Gesture> kGesture{"GESTURE", "recognised (or rejected) gesture"};
  static constexpr Out<Command> kCommand{"COMMAND", "the active command, every frame"};
  static NodeSpec spec();
  Status open(const Params& p) override;
  Status process(ProcessContext& ctx) override;

 private:
  void suppressed(const std::string& label, const std::string& why, std::string& reason);
  static bool is_motion(const std::string& action);
  std::map<std::string, Command> commands_;
  std::map<std::string, std::set<std::string>> only_after_;
  double min_score_ = 0, refractory_ = 0, step_period_ = 0.5, watchdog_ = 0;
  int vote_n_ = 1, vote_window_ = 1, max_steps_ = 0;
  std::deque<std::string> window_;
  Command active_;
  double refractory_until_ = -1e300, walk_until_ = 0, last_seen_ = -1e300;
  bool walking_ = false;
  std::string last_suppressed_;
  std::string walk_label_, rearm_;  ///< the gesture whose walk hit the step cap: it must be lowered before it counts again
};

}  // namespace gf
