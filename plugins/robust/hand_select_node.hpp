#pragma once
// HandSelect — finds the hand among the skin regions (robust pipeline): faces (FACES) and necks blanked; every region
// of at least `min_area_ratio` of the image is cut at the wrist (hand_geometry.hpp: palm circle, arm direction from
// the border it enters by, wrist line `cut` palm radii below the palm centre), so a forearm entering from the border
// is handled instead of dropped; then each is scored as a hand and the best kept (or the best two, left then right).
// Hand score = sqrt(hand area / image area) x 1.5 when an arm enters from the bottom or a side x (1 + 0.2 min(fingers,
// 4)) x 0.6 when the palm circle covers under 15% or over 80% of the hand x 1.5 near the previous frame's hand
// (track). Rejects with no_skin, too_small or not_hand (best score under min_score).
//
// Inputs:  MASK (Mask, skin), FACES (Faces, optional)
// Outputs: MASK (Mask: the cut hand, holes kept), REGIONS (HandRegions: contour, box, centroid, area),
//          POSES (HandPoses: palm, radius, arm direction, score, fingers, side)
#include "binary_ops.hpp"
#include "faces.hpp"
#include "gf/image_pool.hpp"
#include "gf/param_schema.hpp"
#include "hand_select.hpp"

namespace gf::robust {

class HandSelectNode : public Node {
 public:
  static constexpr In<Mask> kMask{"MASK", "skin mask"};
  static constexpr In<Faces> kFaces = optional_in<Faces>("FACES", "faces (FaceDetect): left out with the neck below");
  static constexpr Out<Mask> kHand{"MASK", "the chosen hand(s), cut at the wrist"};
  static constexpr Out<HandRegions> kRegions{"REGIONS", "the hand region(s) with contour"};
  static constexpr Out<HandPoses> kPoses{"POSES", "palm, radius, arm direction, score per region"};
  static NodeSpec spec();
  Status open(const Params& p) override;
  Status process(ProcessContext& ctx) override;

 private:
  HandSelectParams p_;
  GeometryParams g_;
  bool have_prev_ = false;
  HandPose prev_;
  SelectScratch scratch_;  // kept between frames: a warm node allocates no image but OpenCV's own scratch
  ImagePool hands_;
  OuterContours contours_;  // the regions' contours are found in it
};

}  // namespace gf::robust
