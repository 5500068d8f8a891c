#include "hand_shape_features_node.hpp"

#include <climits>
#include <cmath>

#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>

#include "binary_ops.hpp"

namespace gf::robust {

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kRings[] = {1.5, 1.9, 2.3, 2.7};
constexpr int kDirs = 24;
}  // namespace

const ParamSchema<HandShapeParams>& HandShapeParams::schema() {
  static const auto s = ParamSchema<HandShapeParams>::build([](auto& d) {
    d.field(&HandShapeParams::size, "size", "side of the normalised crop the HOG reads (px; a multiple of 8)").range(16, 128);
    d.choice(&HandShapeParams::frame, "frame", {"palm", "box", "arm_box"},
             "the crop: palm (rotated by the arm, scaled by the palm radius), box (the hand's upright bounding square) or "
             "arm_box (its bounding square once rotated so the arm points down)");
    d.field(&HandShapeParams::hand, "hand", "which region of REGIONS to describe (0 = the first)").range(0, 1);
  });
  return s;
}

Features hand_shape_features(const cv::Mat& hand_mask, const HandPose& pose, const HandShapeParams& p, const cv::Mat& gray,
                             OuterContours* contours) {
  Features f;
  // The crop's frame: the palm's (rotated by the arm, scaled by the palm radius), the hand's upright bounding square
  // (box), or its bounding square once rotated so the arm points down (arm_box).
  cv::Rect box = cv::boundingRect(hand_mask);
  // The outer contours (the rotated box and the extents read them).
  // (cv::findContours(RETR_EXTERNAL, CHAIN_APPROX_NONE)'s contours, in the caller's buffers when it keeps them)
  OuterContours local;
  const std::span<const std::vector<cv::Point>> outer = (contours ? *contours : local).find(hand_mask, box);
  cv::Matx23d rot(1, 0, 0, 0, 1, 0);
  if (p.frame == "arm_box") {
    const double ang = std::atan2(pose.arm_dir.y, pose.arm_dir.x) * 180 / kPi - 90;  // arm -> (0, 1)
    rot = cv::getRotationMatrix2D(cv::Point2f(static_cast<float>(pose.palm.x), static_cast<float>(pose.palm.y)), ang, 1.0);
    // The rotated hand's box, from its outer contour points.
    std::vector<cv::Point2f> moved;
    for (auto& c : outer)
      for (auto& q : c) {
        const double x = q.x, y = q.y;
        moved.emplace_back(static_cast<float>(rot(0, 0) * x + rot(0, 1) * y + rot(0, 2)), static_cast<float>(rot(1, 0) * x + rot(1, 1) * y + rot(1, 2)));
      }
    if (!moved.empty()) box = cv::boundingRect(moved);
  }
  const int side = std::max(1, std::max(box.width, box.height));
  const double cxb = box.x + box.width / 2.0, cyb = box.y + box.height / 2.0;
  auto norm = [&](const cv::Mat& img) {
    if (p.frame == "palm") return normalised_crop(img, pose, p.size, cv::INTER_AREA);
    // out = k * (rot * p - (cxb, cyb)) + size/2
    const double k = static_cast<double>(p.size) / side;
    cv::Matx23d m = rot * k;
    m(0, 2) = k * (rot(0, 2) - cxb) + p.size / 2.0;
    m(1, 2) = k * (rot(1, 2) - cyb) + p.size / 2.0;
    cv::Mat out;
    cv::warpAffine(img, out, cv::Mat(m), cv::Size(p.size, p.size), cv::INTER_AREA, cv::BORDER_CONSTANT, cv::Scalar(0));
    return out;
  };
  const cv::Mat crop = norm(hand_mask);
  cv::HOGDescriptor hog(cv::Size(p.size, p.size), cv::Size(16, 16), cv::Size(8, 8), cv::Size(8, 8), 9);
  std::vector<float> h;
  hog.compute(crop, h);
  for (std::size_t i = 0; i < h.size(); ++i) {
    f.names.push_back("hog" + std::to_string(i + 1));
    f.values.push_back(h[i]);
  }
  const double r = std::max(1.0, pose.radius);
  for (int k = 0; k < 4; ++k) {
    f.names.push_back("ring" + std::to_string(k + 1));
    f.values.push_back(circle_runs(hand_mask, pose.palm, kRings[k] * r, pose.arm_dir, 100, 0.12 * r));
  }
  // Extent per direction, in the hand's own frame (0 = away from the arm), from the mask's outer contour.
  std::size_t best = 0;
  for (std::size_t k = 1; k < outer.size(); ++k)
    if (outer[k].size() > outer[best].size()) best = k;
  std::vector<double> ext(kDirs, 0.0);
  const double up = std::atan2(-pose.arm_dir.y, -pose.arm_dir.x);
  if (!outer.empty())
    for (auto& q : outer[best]) {
      const double dx = q.x - pose.palm.x, dy = q.y - pose.palm.y;
      double a = std::atan2(dy, dx) - up;  // 0 = up in the hand's frame
      a = std::remainder(a, 2 * kPi);
      if (a < 0) a += 2 * kPi;
      const int bin = std::min(kDirs - 1, static_cast<int>(a / (2 * kPi) * kDirs));
      ext[static_cast<std::size_t>(bin)] = std::max(ext[static_cast<std::size_t>(bin)], std::hypot(dx, dy) / r);
    }
  for (int k = 0; k < kDirs; ++k) {
    f.names.push_back("ext" + std::to_string(k + 1));
    f.values.push_back(ext[static_cast<std::size_t>(k)]);
  }
  const double area = cv::countNonZero(hand_mask);
  double hull_area = area, filled = area;
  if (!outer.empty()) {
    std::vector<cv::Point> hull;
    cv::convexHull(outer[best], hull);
    hull_area = std::max(1.0, cv::contourArea(hull));
    filled = std::max(area, cv::contourArea(outer[best]));
  }
  f.names.insert(f.names.end(), {"area", "solidity", "holes", "border"});
  f.values.push_back(area / (r * r));
  f.values.push_back(std::min(1.0, area / hull_area));
  f.values.push_back(area > 0 ? std::max(0.0, filled - area) / area : 0.0);
  f.values.push_back(pose.from_border ? 1.0 : 0.0);
  if (!gray.empty()) {
    cv::Mat g = norm(gray);
    cv::Mat inside;
    static const cv::Mat k = cv::getStructuringElement(cv::MORPH_ELLIPSE, {3, 3});
    cv::dilate(crop, inside, k);
    cv::Mat masked = cv::Mat::zeros(g.size(), CV_8UC1);
    g.copyTo(masked, inside > 0);
    std::vector<float> a;
    hog.compute(masked, a);
    for (std::size_t i = 0; i < a.size(); ++i) {
      f.names.push_back("app" + std::to_string(i + 1));
      f.values.push_back(a[i]);
    }
  }
  f.points.emplace_back(static_cast<float>(pose.palm.x), static_cast<float>(pose.palm.y));
  return f;
}

NodeSpec HandShapeFeaturesNode::spec() {
  NodeSpec s;
  s.type = "HandShapeFeatures";
  s.summary = "robust features: HOG, finger rings and extents of the hand normalised by its palm and arm";
  s.doc = "The hand mask rotated so the arm points down, its bounding square scaled to size x size (frame); HOG of that "
          "silhouette and (FRAME connected) of its grey levels, runs of hand pixels on four circles around the palm (the "
          "raised fingers, a sideways thumb included), the extent in 24 directions, area, solidity, holes and whether the "
          "arm enters from the border. For SvmClassifier, trained with gestureflow train. Passes the regions' rejection "
          "on. See docs/robust.md.";
  s.input(kRegions).input(kPoses).input(kMask).input(kFrame).output(kFeatures).params_from(HandShapeParams::schema());
  s.example = "- id: shape\n  type: HandShapeFeatures\n  inputs: {REGIONS: regions, POSES: poses, MASK: hand, FRAME: frames}\n"
              "  outputs: {FEATURES: features}";
  return s;
}

Status HandShapeFeaturesNode::open(const Params& params) {
  p_ = HandShapeParams::schema().read(params);
  if (p_.size % 8 != 0) return Status::error("param 'size': " + std::to_string(p_.size) + " is not a multiple of 8");
  return Status::ok();
}

Status HandShapeFeaturesNode::process(ProcessContext& ctx) {
  const HandRegions& regions = ctx.in(kRegions);
  const auto idx = static_cast<std::size_t>(p_.hand);
  if (!regions.reject_reason.empty() || regions.regions.size() <= idx) {
    Features f;
    f.reject_reason = !regions.reject_reason.empty() ? regions.reject_reason : "no_hand";
    ctx.emit(kFeatures, std::move(f));
    return Status::ok();
  }
  const HandRegion& reg = regions.regions[idx];
  // The node's own images, kept between frames (every pixel written before it is read).
  cv::Mat& mask = mask_;
  mask.create(regions.image_size, CV_8UC1);
  mask.setTo(0);
  if (ctx.has(kMask)) {
    // Only this region's pixels (another hand may share the mask), within its box.
    const cv::Rect b = reg.box & cv::Rect(0, 0, regions.image_size.width, regions.image_size.height);
    cv::Mat inside = scratch_image(inside_, b.size(), CV_8UC1);
    inside.setTo(0);
    cv::drawContours(inside, std::vector<std::vector<cv::Point>>{reg.contour}, 0, cv::Scalar(255), cv::FILLED, cv::LINE_8,
                     cv::noArray(), INT_MAX, -b.tl());
    cv::Mat roi = mask(b);
    cv::bitwise_and(ctx.in(kMask).mask(b), inside, roi);
  } else {
    cv::drawContours(mask, std::vector<std::vector<cv::Point>>{reg.contour}, 0, cv::Scalar(255), cv::FILLED);
  }
  HandPose pose;
  if (ctx.has(kPoses) && ctx.in(kPoses).hands.size() > idx) {
    pose = ctx.in(kPoses).hands[idx];
  } else {
    cv::Mat crop = scratch_image(crop_, reg.box.size(), CV_8UC1);
    mask(reg.box).copyTo(crop);
    if (!analyse_region(crop, reg.box.tl(), mask.size(), GeometryParams{}, pose, &geometry_)) {
      Features f;
      f.reject_reason = "no_hand";
      ctx.emit(kFeatures, std::move(f));
      return Status::ok();
    }
    mask.setTo(0);
    crop.copyTo(mask(reg.box));
  }
  cv::Mat gray;
  if (ctx.has(kFrame)) {
    cv::cvtColor(ctx.in(kFrame).bgr, gray_, cv::COLOR_BGR2GRAY);
    gray = gray_;
  }
  ctx.emit(kFeatures, hand_shape_features(mask, pose, p_, gray, &contours_));
  return Status::ok();
}

}  // namespace gf::robust
