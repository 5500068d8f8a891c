#pragma once
// Ros2TwistPublisher — robot backend for ROS 2 robots (TurtleBot 3/4, ...) with no ROS install: publishes
// geometry_msgs/msg/Twist on the ROS 2 topic `topic` (DDS topic "rt/" + topic, type
// geometry_msgs::msg::dds_::Twist_, reliable, keep last 10, as ROS 2's defaults) through Eclipse Cyclone DDS in
// `domain` (default: ROS_DOMAIN_ID, else 0). The same safety as RosTwistPublisher (robots/common/twist_pump.hpp):
// `rate` Hz while a motion command is active, a zero on stop, on command timeout and on shutdown (Ctrl-C too).
//
// Inputs:  COMMAND (Command)
//
//   - id: ros2
//     type: Ros2TwistPublisher
//     params: {topic: cmd_vel, rate: 10}
//     inputs: {COMMAND: command}
#include <memory>
#include <string>

#include "gf/node.hpp"
#include "gf/command.hpp"
#include "twist_pump.hpp"

namespace gf {

class Ros2TwistPublisherNode : public Node {
 public:
  static NodeSpec spec();
  Status open(const Params& p) override;
  Status process(ProcessContext& ctx) override;
  Status close() override;
  ~Ros2TwistPublisherNode() override;

 private:
  int participant_ = 0, writer_ = 0;  // dds_entity_t
  std::unique_ptr<robots::TwistPump> pump_;
  std::string topic_;
  double rate_ = 10, v_ = 0.2, w_ = 1.0, timeout_ = 0.3;
  TwistLimits limits_;
};

}  // namespace gf
