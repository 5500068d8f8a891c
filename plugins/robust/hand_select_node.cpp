#include "hand_select_node.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "binary_ops.hpp"

namespace gf::robust {

NodeSpec HandSelectNode::spec() {
  NodeSpec s;
  s.type = "HandSelect";
  s.summary = "robust gating: faces left out, each region cut at the wrist, the region with the best hand score kept";
  s.doc = "Finds the hand, not the face or the arm: detected faces and necks are blanked, every region of at least "
          "min_area_ratio is cut at the wrist (palm = the inscribed circle; arm = the border side it enters by), scored "
          "as a hand (size, an arm from below or a side, finger crossings, palm share, nearness to the last hand) and "
          "the best kept; hands: 2 keeps two (left, right), pick: left|right keeps one of the two best by position. "
          "Rejects with no_skin, too_small or not_hand. See docs/robust.md.";
  s.input(kMask).input(kFaces).output(kHand).output(kRegions).output(kPoses).params_from(HandSelectParams::schema());
  s.example = "- id: hand\n  type: HandSelect\n  inputs: {MASK: skin, FACES: faces}\n"
              "  outputs: {MASK: hand, REGIONS: regions, POSES: poses}";
  return s;
}

Status HandSelectNode::open(const Params& params) {
  p_ = HandSelectParams::schema().read(params);
  if (p_.hands == 2 && p_.pick != "best") return Status::error("param 'pick': left/right picks one hand; with hands: 2 use pick: best");
  return Status::ok();
}

Status HandSelectNode::process(ProcessContext& ctx) {
  const cv::Mat& skin = ctx.in(kMask).mask;
  std::vector<cv::Rect> faces;
  if (ctx.has(kFaces)) faces = ctx.in(kFaces).boxes;
  std::string reject;
  auto cands = select_hands(skin, faces, p_, p_.track && have_prev_ ? &prev_ : nullptr, reject, &scratch_);
  Mask hand;
  hand.mask = hands_.get(skin.size(), CV_8UC1);
  hand.mask.setTo(0);
  HandRegions regions;
  regions.image_size = skin.size();
  HandPoses poses;
  if (cands.empty()) {
    regions.reject_reason = reject;
    have_prev_ = false;
  } else {
    for (auto& c : cands) {
      cv::Mat roi = hand.mask(c.box);
      cv::bitwise_or(roi, c.crop, roi);
      HandRegion r;
      r.contour = largest_outer_contour(c.crop, cv::Rect(0, 0, c.crop.cols, c.crop.rows), c.box.tl(), &contours_);
      r.box = cv::boundingRect(r.contour.empty() ? std::vector<cv::Point>{c.box.tl()} : r.contour);
      const cv::Moments m = cv::moments(c.crop, true);
      r.area = m.m00;
      r.centroid = m.m00 > 0 ? cv::Point2d(m.m10 / m.m00 + c.box.x, m.m01 / m.m00 + c.box.y) : cv::Point2d(c.box.tl());
      regions.regions.push_back(std::move(r));
      poses.hands.push_back(c.pose);
    }
    prev_ = cands.front().pose;
    have_prev_ = true;
  }
  ctx.emit(kHand, std::move(hand));
  ctx.emit(kRegions, std::move(regions));
  ctx.emit(kPoses, std::move(poses));
  return Status::ok();
}

}  // namespace gf::robust
