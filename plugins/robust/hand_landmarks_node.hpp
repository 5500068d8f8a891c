#pragma once
// HandLandmarks — the 21 landmarks of a hand by MediaPipe's hand-landmark model (the npm package @mediapipe/hands,
// Apache-2.0, fetched by tools/fetch_models.sh into third_party/mediapipe-hands/, never committed), run on OpenCV's
// dnn through the project's own TFLite reader (tflite_net.hpp). The crop the model reads (224 x 224, RGB, 0..1) is
// set by `crop`:
//   - box (default; REGIONS): the region's box, squared and widened by `margin` of its side on each side (on the
//     digits 0.1 / 0.2 / 0.3 / 0.4 gave 99.2 / 99.2 / 99.5 / 98.5%; 0.25 sits in the flat part);
//   - palm (POSES, HandSelect's): a square about the palm, `scale` palm radii wide, moved `shift` palm radii towards
//     the fingers, rotated so the arm points down;
//   - frame: the whole frame (images that are hand crops already).
// Outside the image the crop is black.
// With `background: hand` and MASK connected, the crop is black outside the hand mask (dilated in the
// crop by 1/32 of its side); `keep` (default) leaves the scene as the camera saw it.
// Features, in the hand's own frame (origin the wrist, y from the wrist to the middle finger's base, unit that
// distance): lm1_x, lm1_y, lm1_z ... lm20_z, then presence (the model's hand flag) and handedness. points = the 21
// landmarks in image px (for overlays). Below `min_presence` the frame is rejected ("no_hand").
//
// Inputs:  FRAME (Frame), REGIONS (HandRegions, optional), POSES (HandPoses, optional), MASK (Mask, optional)
// Outputs: FEATURES (Features)
#include "gf/node.hpp"
#include "gf/param_schema.hpp"
#include "hand_geometry.hpp"
#include "tflite_net.hpp"

namespace gf::robust {

struct HandLandmarksParams {
  std::string model = "third_party/mediapipe-hands/hand_landmark_lite.tflite";
  std::string crop = "box";
  double scale = 5.2;
  double shift = 1.0;
  double margin = 0.25;
  double min_presence = 0.5;
  std::string background = "keep";
  int hand = 0;
  static const ParamSchema<HandLandmarksParams>& schema();
};

/// What the model gives for one crop.
struct Landmarks {
  std::vector<cv::Point3f> points;  ///< 21, in the crop's 224 x 224 px (z: the model's relative depth)
  double presence = 0;
  double handedness = 0;
};

/// Which of a network's outputs are the landmark model's: the first of 63 values (the image landmarks), then the first
/// two single values (the hand flag, handedness).
struct LandmarkOutputs {
  int points = -1, presence = -1, handedness = -1;
};
/// Finds them by their sizes; false when the network has no such outputs (not a hand-landmark model).
bool find_landmark_outputs(const TfliteNet& net, LandmarkOutputs& out);
/// Runs the landmark model (input 1 x 224 x 224 x 3) on a BGR crop.
Landmarks run_landmarks(TfliteNet& net, const LandmarkOutputs& outputs, const cv::Mat& bgr_crop);
/// The features of 21 landmarks (image px): see the header comment. Empty when the wrist and the middle finger's base coincide.
Features landmark_features(const std::vector<cv::Point3f>& image_points, double presence, double handedness);

class HandLandmarksNode : public Node {
 public:
  static constexpr In<Frame> kFrame{"FRAME", "BGR frame"};
  static constexpr In<HandRegions> kRegions = optional_in<HandRegions>("REGIONS", "hand regions: crop: box reads the region's box; a rejection is passed on");
  static constexpr In<HandPoses> kPoses = optional_in<HandPoses>("POSES", "palm and arm (HandSelect): crop: palm reads about the palm, upright");
  static constexpr In<Mask> kMask = optional_in<Mask>("MASK", "the hand mask: with background: hand, what lies outside it is blacked out");
  static constexpr Out<Features> kFeatures{"FEATURES", "lm*_x/y/z of 20 landmarks in the hand's frame, presence, handedness"};
  static NodeSpec spec();
  Status open(const Params& p) override;
  Status process(ProcessContext& ctx) override;

 private:
  HandLandmarksParams p_;
  TfliteNet net_;
  LandmarkOutputs outputs_;
  cv::Mat crop_, mask_crop_;
};

}  // namespace gf::robust
