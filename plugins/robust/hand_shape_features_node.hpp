#pragma once
// HandShapeFeatures — shape features of the normalised hand (robust pipeline), for a classifier trained by
// `gestureflow train` (SvmClassifier). The hand mask (holes kept: an "O" has one) is rotated about the palm so the
// arm points down and its bounding square scaled to size x size (`frame: arm_box`; `box`: upright; `palm`: scaled by
// the palm radius, hand_geometry.hpp's normalised_crop), so the features do not change with the hand's size,
// position or in-plane rotation, and a thumb held sideways stays where a thumb is. Features:
//   hog1..hogN   HOG of the normalised silhouette (size x size, 8 px cells, 16 px blocks, 8 px stride, 9 bins)
//   ring1..ring4 runs of hand pixels on circles of 1.5, 1.9, 2.3 and 2.7 palm radii (the fingers crossing them),
//                leaving out the arm's sector
//   ext1..ext24  the hand's extent from the palm centre in 24 directions (15 degrees each, 0 = up), in palm radii
//   area, solidity, holes, border  hand area / r^2, area / convex hull area, hole area / area, arm from the border
//   app1..appN   with FRAME connected: HOG of the normalised grey crop inside the hand (what the silhouette hides:
//                fingers folded in front of the palm)
// points = the palm centre (for overlays).
//
// Inputs:  REGIONS (HandRegions), POSES (HandPoses, optional: else computed here), MASK (Mask, optional: the hand mask
//          with holes; else the filled contour), FRAME (Frame, optional: adds app*)
// Outputs: FEATURES (Features)
#include "gf/param_schema.hpp"
#include "binary_ops.hpp"
#include "hand_geometry.hpp"

namespace gf::robust {

struct HandShapeParams {
  int size = 32;
  std::string frame = "arm_box";
  int hand = 0;
  static const ParamSchema<HandShapeParams>& schema();
};

/// The feature vector of one hand (what the node emits for it).
/// `gray` (CV_8UC1, may be empty) adds app1..appN: HOG of the normalised grey crop inside the (dilated) hand.
/// `contours` (kept by the caller; may be null) is where the hand's outer contours are found.
Features hand_shape_features(const cv::Mat& hand_mask, const HandPose& pose, const HandShapeParams& p, const cv::Mat& gray = {},
                             OuterContours* contours = nullptr);

class HandShapeFeaturesNode : public Node {
 public:
  static constexpr In<HandRegions> kRegions{"REGIONS", "hand regions (HandSelect, or any gate)"};
  static constexpr In<HandPoses> kPoses = optional_in<HandPoses>("POSES", "palm and arm per region (HandSelect)");
  static constexpr In<Mask> kMask = optional_in<Mask>("MASK", "the hand mask with its holes (HandSelect's MASK)");
  static constexpr In<Frame> kFrame = optional_in<Frame>("FRAME", "the frame: adds app* (HOG of the hand's grey levels: folded fingers, the palm's creases)");
  static constexpr Out<Features> kFeatures{"FEATURES", "hog*, ring*, ext*, area, solidity, holes, border"};
  static NodeSpec spec();
  Status open(const Params& p) override;
  Status process(ProcessContext& ctx) override;

 private:
  HandShapeParams p_;
  // Kept between frames: the hand's mask, its box's filled contour, a crop to analyse, the grey frame.
  cv::Mat mask_, inside_, crop_, gray_;
  GeometryScratch geometry_;
  OuterContours contours_;
};

}  // namespace gf::robust
