#include "hand_landmarks_node.hpp"

#include <cmath>

#include <opencv2/imgproc.hpp>

namespace gf::robust {

namespace {
constexpr int kPoints = 21;
constexpr int kSide = 224;  // the model's input
constexpr double kPi = 3.14159265358979323846;
}  // namespace

const ParamSchema<HandLandmarksParams>& HandLandmarksParams::schema() {
  static const auto s = ParamSchema<HandLandmarksParams>::build([](auto& d) {
    using P = HandLandmarksParams;
    d.field(&P::model, "model", "the hand-landmark TFLite model (tools/fetch_models.sh puts MediaPipe's there)");
    d.choice(&P::crop, "crop", {"palm", "box", "frame"},
             "palm: about the palm, upright (POSES); box: the region's box, squared and widened by margin (REGIONS); "
             "frame: the whole frame");
    d.field(&P::scale, "scale", "crop: palm: the crop's side, in palm radii").range(1.0, 20.0);
    d.field(&P::shift, "shift", "crop: palm: the crop's centre moved from the palm towards the fingers, in palm radii").range(-5.0, 5.0);
    d.field(&P::margin, "margin", "crop: box: the squared box widened by this share of its side on each side").range(0.0, 2.0);
    d.field(&P::min_presence, "min_presence", "reject the frame (no_hand) when the model's hand flag is below this").range(0.0, 1.0);
    d.choice(&P::background, "background", {"keep", "hand"},
             "keep: the crop as the camera saw it; hand: black outside MASK (dilated by 1/32 of the crop)");
    d.field(&P::hand, "hand", "which region of REGIONS / POSES to read (0 = the first)").range(0, 1);
  });
  return s;
}

bool find_landmark_outputs(const TfliteNet& net, LandmarkOutputs& out) {
  out = {};
  for (std::size_t i = 0; i < net.outputs.size(); ++i) {
    long long n = 1;
    for (int d : net.outputs[i].shape) n *= d;
    const int k = static_cast<int>(i);
    if (n == 3 * kPoints && out.points < 0) out.points = k;
    else if (n == 1 && out.presence < 0) out.presence = k;
    else if (n == 1 && out.handedness < 0) out.handedness = k;
  }
  return out.points >= 0 && out.presence >= 0 && out.handedness >= 0;
}

Landmarks run_landmarks(TfliteNet& net, const LandmarkOutputs& outputs, const cv::Mat& bgr_crop) {
  cv::Mat blob = cv::dnn::blobFromImage(bgr_crop, 1.0 / 255, cv::Size(kSide, kSide), cv::Scalar(), /*swapRB=*/true, false);
  net.net.setInput(blob);
  std::vector<cv::Mat> out;
  net.net.forward(out, net.output_layers);
  Landmarks l;
  const float* v = out[static_cast<std::size_t>(outputs.points)].ptr<float>();
  for (int i = 0; i < kPoints; ++i) l.points.emplace_back(v[3 * i], v[3 * i + 1], v[3 * i + 2]);
  l.presence = out[static_cast<std::size_t>(outputs.presence)].ptr<float>()[0];
  l.handedness = out[static_cast<std::size_t>(outputs.handedness)].ptr<float>()[0];
  return l;
}

Features landmark_features(const std::vector<cv::Point3f>& pts, double presence, double handedness) {
  Features f;
  if (pts.size() != kPoints) return f;
  const cv::Point2f wrist(pts[0].x, pts[0].y), base(pts[9].x, pts[9].y);
  const double unit = std::hypot(base.x - wrist.x, base.y - wrist.y);
  if (unit < 1e-6) return f;
  // y: from the wrist to the middle finger's base; x: 90 degrees from it (image orientation kept: not mirrored).
  const double ux = (base.x - wrist.x) / unit, uy = (base.y - wrist.y) / unit;
  for (int i = 1; i < kPoints; ++i) {
    const double dx = (pts[static_cast<std::size_t>(i)].x - wrist.x) / unit, dy = (pts[static_cast<std::size_t>(i)].y - wrist.y) / unit;
    const std::string n = "lm" + std::to_string(i);
    f.names.insert(f.names.end(), {n + "_x", n + "_y", n + "_z"});
    f.values.push_back(-uy * dx + ux * dy);
    f.values.push_back(ux * dx + uy * dy);
    f.values.push_back((pts[static_cast<std::size_t>(i)].z - pts[0].z) / unit);
  }
  f.names.insert(f.names.end(), {"presence", "handedness"});
  f.values.push_back(presence);
  f.values.push_back(handedness);
  for (auto& p : pts) f.points.emplace_back(p.x, p.y);
  return f;
}

NodeSpec HandLandmarksNode::spec() {
  NodeSpec s;
  s.type = "HandLandmarks";
  s.summary = "21 hand landmarks by MediaPipe's hand-landmark model (npm @mediapipe/hands) on OpenCV's dnn";
  s.doc = "Crops the hand (crop: the region's box widened by margin, about the palm and upright, or the whole frame), "
          "runs the TFLite hand-landmark model through the project's own reader and emits the 20 landmarks beyond the "
          "wrist in the hand's frame, the hand flag and handedness, for SvmClassifier trained with gestureflow train. "
          "Rejects the frame when the hand flag is below min_presence. The model is fetched by tools/fetch_models.sh "
          "(the quick start runs it). See docs/robust.md.";
  s.input(kFrame).input(kRegions).input(kPoses).input(kMask).output(kFeatures).params_from(HandLandmarksParams::schema());
  s.example = "- id: landmarks\n  type: HandLandmarks\n  inputs: {FRAME: frames, REGIONS: regions, POSES: poses}\n"
              "  outputs: {FEATURES: features}";
  return s;
}

Status HandLandmarksNode::open(const Params& params) {
  p_ = HandLandmarksParams::schema().read(params);
  std::string error;
  if (!load_tflite(p_.model, net_, error)) {
    std::string hint = error.find("cannot open") != std::string::npos ? " (fetch it: bash tools/fetch_models.sh)" : "";
    return Status::error("param 'model': " + error + hint);
  }
  if (net_.input.shape != std::vector<int>{1, kSide, kSide, 3})
    return Status::error("param 'model': " + p_.model + ": the input is not 1 x 224 x 224 x 3 (not a hand-landmark model)");
  if (!find_landmark_outputs(net_, outputs_))
    return Status::error("param 'model': " + p_.model + ": no 63-value landmark output with a hand flag and handedness (not a hand-landmark model)");
  net_.net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  net_.net.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
  return Status::ok();
}

Status HandLandmarksNode::process(ProcessContext& ctx) {
  const cv::Mat& bgr = ctx.in(kFrame).bgr;
  const auto idx = static_cast<std::size_t>(p_.hand);
  auto reject = [&](const std::string& why) {
    Features f;
    f.reject_reason = why;
    ctx.emit(kFeatures, std::move(f));
    return Status::ok();
  };
  // The crop: image px -> crop px, an affine map.
  cv::Matx23d to_crop;
  if (p_.crop != "frame" && ctx.has(kRegions)) {
    const HandRegions& r = ctx.in(kRegions);
    if (!r.reject_reason.empty()) return reject(r.reject_reason);
    if (r.regions.size() <= idx) return reject("no_hand");
  }
  if (p_.crop == "palm") {
    if (!ctx.has(kPoses) || ctx.in(kPoses).hands.size() <= idx) return reject("no_hand");
    const HandPose& pose = ctx.in(kPoses).hands[idx];
    const double r = std::max(1.0, pose.radius), side = p_.scale * r;
    const cv::Point2d c = pose.palm - pose.arm_dir * (p_.shift * r);
    const double ang = std::atan2(pose.arm_dir.y, pose.arm_dir.x) * 180 / kPi - 90;  // arm -> (0, 1)
    to_crop = cv::getRotationMatrix2D(c, ang, kSide / side);
    to_crop(0, 2) += kSide / 2.0 - c.x;
    to_crop(1, 2) += kSide / 2.0 - c.y;
  } else {
    cv::Rect2d box(0, 0, bgr.cols, bgr.rows);
    double m = 0;
    if (p_.crop == "box") {
      if (!ctx.has(kRegions)) return reject("no_hand");
      box = ctx.in(kRegions).regions[idx].box;
      m = p_.margin;
    }
    const double side = std::max(1.0, std::max(box.width, box.height) * (1 + 2 * m));
    const double k = kSide / side;
    to_crop = cv::Matx23d(k, 0, kSide / 2.0 - k * (box.x + box.width / 2.0), 0, k, kSide / 2.0 - k * (box.y + box.height / 2.0));
  }
  cv::warpAffine(bgr, crop_, cv::Mat(to_crop), cv::Size(kSide, kSide), cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar::all(0));
  if (p_.background == "hand" && ctx.has(kMask)) {
    cv::warpAffine(ctx.in(kMask).mask, mask_crop_, cv::Mat(to_crop), cv::Size(kSide, kSide), cv::INTER_NEAREST, cv::BORDER_CONSTANT, cv::Scalar(0));
    static const cv::Mat k = cv::getStructuringElement(cv::MORPH_ELLIPSE, {kSide / 32 * 2 + 1, kSide / 32 * 2 + 1});
    cv::dilate(mask_crop_, mask_crop_, k);
    crop_.setTo(cv::Scalar::all(0), mask_crop_ == 0);
  }
  const Landmarks l = run_landmarks(net_, outputs_, crop_);  // on the OpenCV threads the runtime leaves (share_cores_with_opencv)
  if (l.presence < p_.min_presence) return reject("no_hand");
  // Back to image px.
  cv::Matx23d back;
  cv::invertAffineTransform(to_crop, back);
  std::vector<cv::Point3f> img;
  const double k = std::sqrt(std::abs(back(0, 0) * back(1, 1) - back(0, 1) * back(1, 0)));
  for (auto& p : l.points)
    img.emplace_back(static_cast<float>(back(0, 0) * p.x + back(0, 1) * p.y + back(0, 2)),
                     static_cast<float>(back(1, 0) * p.x + back(1, 1) * p.y + back(1, 2)), static_cast<float>(p.z * k));
  Features f = landmark_features(img, l.presence, l.handedness);
  if (f.values.empty()) return reject("no_hand");
  ctx.emit(kFeatures, std::move(f));
  return Status::ok();
}

}  // namespace gf::robust
