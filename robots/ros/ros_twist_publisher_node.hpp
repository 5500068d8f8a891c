#pragma once
// RosTwistPublisher — robot backend for a real TurtleBot over ROS 1: publishes geometry_msgs/Twist on `topic`
// (default /cmd_vel) through roscpp, at `rate` Hz (10) while a motion command is active, and a zero Twist on stop
// (including the policy's watchdog stop), when no fresh command arrives for `command_timeout` s, and on shutdown
// (Ctrl-C too: the runtime stops the graph and close() sends the zero). Mapping as TurtlebotBullet: forward
// +linear_speed, backward -linear_speed, turn_left +angular_speed, turn_right -angular_speed (a command's own
// non-zero linear/angular override them), anything else is a stop.
// Connects to ROS_MASTER_URI at open(): no master there is a clear error. A publishing thread does all ROS work, so
// process() never blocks the vision pipeline; if the master goes away the thread keeps publishing to connected
// subscribers, polls for the master every second, and registers the topic with it again when it is back. Every
// subscriber that connects gets a zero Twist first.
// Built only where the ROS 1 Debian packages are (C++17: ROS 1 headers do not compile as C++20).
//
// Inputs:  COMMAND (Command)
//
//   - id: ros
//     type: RosTwistPublisher
//     params: {topic: /cmd_vel, rate: 10}
//     inputs: {COMMAND: command}
#include <memory>
#include <string>

#include "gf/node.hpp"
#include "gf/command.hpp"
#include "twist_pump.hpp"

namespace gf {

class RosTwistPublisherNode : public Node {
 public:
  static NodeSpec spec();
  Status open(const Params& p) override;
  Status process(ProcessContext& ctx) override;
  Status close() override;
  RosTwistPublisherNode();
  ~RosTwistPublisherNode() override;

 private:
  void check_master();  // on the publishing thread, once a second: lost, back (register again)
  struct Ros;
  std::unique_ptr<Ros> ros_;
  std::unique_ptr<robots::TwistPump> pump_;
  std::string topic_;
  double rate_ = 10, v_ = 0.2, w_ = 1.0, timeout_ = 0.3;
  TwistLimits limits_;
  double last_check_ = 0;
  bool master_ok_ = true;
};

}  // namespace gf
