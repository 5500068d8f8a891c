#pragma once
// Choosing the hand among skin regions (HandSelect, and SkinAdaptive's choice among colour hypotheses): faces and
// necks blanked; every region of at least `min_area_ratio` of the image cut at the wrist (hand_geometry.hpp); each
// scored as a hand: sqrt(a) for a hand covering a share a of the image (x 0.3 beyond a third: a wall, a desk, a
// torso) x 1.5 when an arm enters from the bottom or a side and the wrist cut leaves at most 5 palm radii of border
// contact (x 0.5 when more is left: a wall or a desk, not an arm) x (1 + 0.3 min(fingers, 5)) x 0.6 when the palm circle covers under 15% or over 80%
// of the hand x 1.5 near the previous hand (track); the best kept, or the best two (left, right).
#include <cstdint>
#include <string>
#include <vector>

#include "binary_ops.hpp"
#include "gf/param_schema.hpp"
#include "hand_geometry.hpp"

namespace gf::robust {

struct HandSelectParams {
  double min_area_ratio = 0.01;
  double cut = 1.3;
  int hands = 1;
  std::string pick = "best";
  bool track = true;
  double min_score = 0;
  /// Border contact before the cut, in palm radii, past which the score shrinks (0 = off; SkinAdaptive judges its
  /// colour groups with 4).
  double max_contact = 0;
  int work_width = 320;  ///< choose on the mask scaled down to this width; the hands are scaled back up (0 = full size)
  static const ParamSchema<HandSelectParams>& schema();
};

struct HandCandidate {
  cv::Mat crop;  ///< the cut region, at box.tl()
  cv::Rect box;
  HandPose pose;
  double area = 0;
};

/// Buffers select_hands() works in, kept by a caller between frames (HandSelect, SkinAdaptive's hand score) so that
/// no frame allocates them again. The candidates' crops live in them: valid until the next call with the same scratch.
struct SelectScratch {
  cv::Mat small, skin, up, skin_on;
  RunComponents runs;                     ///< the mask's components
  std::vector<std::uint64_t> first_block;  ///< per component: its first 2 x 2 block (row pair << 32 | column pair)
  std::vector<cv::Mat> crops, big;  ///< a candidate's crop per slot, at the work size and scaled back up
  GeometryScratch geometry;
};

/// The whole step on one mask (what the node runs; `prev` is the previous hand for tracking, may be null; `scratch`
/// may be null: buffers of its own).
std::vector<HandCandidate> select_hands(const cv::Mat& skin, const std::vector<cv::Rect>& faces, const HandSelectParams& p,
                                        const HandPose* prev, std::string& reject, SelectScratch* scratch = nullptr);

}  // namespace gf::robust
