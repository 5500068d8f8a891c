#pragma once
// RosbagSource — frames from a ROS 1 bag: `sensor_msgs/Image` (bgr8, rgb8, bgra8, rgba8, mono8, mono16/16UC1)
// and `sensor_msgs/CompressedImage` (JPEG/PNG) on one topic (by default the first image topic in the bag).
// Timestamps from the message header (else the bag time), relative to the first message. A message that cannot be
// decoded is reported and skipped; a bag that cannot be opened is an error at open. An optional label track (CSV
// `frame,label`, default `<bag>.labels.csv` when it exists) labels frames by their index on the topic.
//
// Outputs: FRAME (Frame)
// Params:  path string (required), topic string = "" (first image topic), labels string = "" (auto; "none"),
//          limit int = 0 (0 = all)
//
//   - id: bag
//     type: RosbagSource
//     params: {path: session.bag, topic: /camera/image_raw}
//     outputs: {FRAME: frames}
#include <memory>

#include "gf/node.hpp"

namespace gf {

class RosbagSourceNode : public Node {
 public:
  static NodeSpec spec();
  RosbagSourceNode();
  ~RosbagSourceNode() override;
  Status open(const Params& p) override;
  Status process(ProcessContext& ctx) override;
  Status close() override;

 private:
  struct State;
  std::unique_ptr<State> st_;
};

}  // namespace gf
