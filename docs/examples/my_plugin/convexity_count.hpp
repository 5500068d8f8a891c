#pragma once
// ConvexityFingerCount — fingers from the convexity defects of the hand contour: a defect deeper than
// `min_depth` x the box height, with an angle below `max_angle` degrees, is the gap between two raised fingers,
// so n such gaps mean n + 1 fingers (none: 0 or 1, told apart by the box's height/width ratio).
//
// Inputs:  REGIONS (HandRegions)
// Outputs: FEATURES (Features): fingers, gaps
// Params:  min_depth double (0, 1) = 0.15, max_angle double (0, 180) = 80, one_ratio double > 0 = 1.3
#include "gf/param_schema.hpp"
#include "gf/port.hpp"

namespace my_plugin {

struct ConvexityParams {
  double min_depth = 0.15;
  double max_angle = 80;
  double one_ratio = 1.3;
  static const gf::ParamSchema<ConvexityParams>& schema();
};

class ConvexityFingerCount : public gf::Node {
 public:
  static constexpr gf::In<gf::HandRegions> kRegions{"REGIONS", "hand regions (the first one is counted)"};
  static constexpr gf::Out<gf::Features> kFeatures{"FEATURES", "fingers, gaps; fingertip points"};
  static gf::NodeSpec spec();
  gf::Status open(const gf::Params& p) override;
  gf::Status process(gf::ProcessContext& ctx) override;

 private:
  ConvexityParams p_;
};

}  // namespace my_plugin
