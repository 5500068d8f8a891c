#pragma once
// SkinAdaptive — skin that adapts to the person in view (robust pipeline). A Bayes log-likelihood ratio over (Cb, Cr)
// learned from labeled pixels (its trainer: `gestureflow train --type SkinAdaptive --data TABLE --out skin.model`,
// alias `gestureflow fit-skin-hist TABLE`), combined with a Gaussian of the person's own skin, under the update
// rule and bounds of skin_bayes.hpp (docs/robust.md). Where the person's skin is sampled (`adapt`): a detected face;
// or the hand itself — the prior's skin pixels are split into `clusters` colour groups (k-means on Cb, Cr, luma),
// each group's Gaussian makes a mask, and the group whose mask holds the best hand (hand_select.hpp's score) is the
// person (with rate < 1, the running model of earlier frames competes too); or the core of the confident skin.
// Computed at `work_width` (the mask scaled back up). The mask keeps weak skin (score >= low) joined to strong skin (>= high), so a shadowed palm stays
// whole, then opens and closes it; faces (and necks) from FACES are blanked.
//
// Inputs:  FRAME (Frame), FACES (Faces, optional)
// Outputs: MASK (Mask, 0/255), SCORE (Mask: 128 + 16 * log-likelihood ratio)
//
//   - id: skin
//     type: SkinAdaptive
//     params: {model: out/models/skin_hist.model}
//     inputs: {FRAME: frames, FACES: faces}
//     outputs: {MASK: skin}
#include "faces.hpp"
#include "gf/param_schema.hpp"
#include "gf/image_pool.hpp"
#include "hand_select.hpp"
#include "skin_bayes.hpp"

namespace gf::robust {

struct SkinAdaptiveParams {
  std::string model, fit_from;
  std::string adapt = "face_or_hand", cast = "grey_world";
  int clusters = 4, work_width = 320;
  double luma_band = 3, max_contact = 4, cast_hypothesis = 2;
  double lambda = 0.6, person_radius = 3, rate = 1, max_shift = 3.0, min_var = 4;
  int min_samples = 150;
  double low = -0.5, high = 1.5;
  int min_luma = 30;
  bool mask_faces = true;
  static const ParamSchema<SkinAdaptiveParams>& schema();
};

class SkinAdaptiveNode : public Node {
 public:
  static constexpr In<Frame> kFrame{"FRAME", "BGR frame"};
  static constexpr In<Faces> kFaces = optional_in<Faces>("FACES", "faces (FaceDetect): skin samples, blanked from the mask");
  static constexpr Out<Mask> kMask{"MASK", "skin mask, 0/255"};
  static constexpr Out<Mask> kScore{"SCORE", "skin score image: 128 + 16 * log-likelihood ratio (for overlays)"};
  static NodeSpec spec();
  Status open(const Params& p) override;
  Status process(ProcessContext& ctx) override;

 private:
  SkinAdaptiveParams p_;
  AdaptParams ap_;
  SkinPrior prior_;
  PersonModel person_;
  std::string last_source_;
  // Kept between frames, so a warm node allocates no image: the work-size images, a score and mask per colour group,
  // the hysteresis' and the table's buffers, the hand score's, and pools for the two full-size outputs.
  cv::Mat small_, ycrcb_, score_, mask_, where_, at_least_, up_, samples_, cast_score_, cast_mask_;
  std::vector<cv::Mat> hyp_score_, hyp_mask_;
  SkinScratch scratch_;
  std::vector<std::uint16_t> cells_;  // the frame's score table entries (table_cells)
  SelectScratch select_;  // the hand score's (select_hands at 160 px)
  ImagePool masks_, scores_;
};

}  // namespace gf::robust
