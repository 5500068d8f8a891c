#include "hand_select.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include <opencv2/imgproc.hpp>

#include "binary_ops.hpp"
#include "faces.hpp"

namespace gf::robust {

const ParamSchema<HandSelectParams>& HandSelectParams::schema() {
  static const auto s = ParamSchema<HandSelectParams>::build([](auto& d) {
    using P = HandSelectParams;
    d.field(&P::min_area_ratio, "min_area_ratio", "drop regions smaller than this share of the image").range(0, 1);
    d.field(&P::cut, "cut", "wrist line: palm radii beyond the palm centre, along the arm").range(0.5, 5);
    d.field(&P::hands, "hands", "hands to keep (2: both, ordered left then right)").range(1, 2);
    d.choice(&P::pick, "pick", {"best", "left", "right"}, "of the two best candidates: the best, the left or the right one");
    d.field(&P::track, "track", "prefer the candidate near the previous frame's hand");
    d.field(&P::max_contact, "max_contact",
            "a region meeting the image border over more than this many palm radii before the wrist cut scores "
            "1 / (1 + excess / max_contact) as much (a wall, a desk; 0 = off)")
        .range(0, 100);
    d.field(&P::min_score, "min_score", "reject (not_hand) when the best hand score is below this").range(0, 100);
    d.field(&P::work_width, "work_width", "choose on the mask scaled down to this width (px), the hands scaled back up (0 = full size)")
        .range(0, 8192);
  });
  return s;
}

std::vector<HandCandidate> select_hands(const cv::Mat& skin_in, const std::vector<cv::Rect>& faces, const HandSelectParams& p,
                                        const HandPose* prev, std::string& reject, SelectScratch* scratch) {
  SelectScratch local;
  SelectScratch& S = scratch ? *scratch : local;
  // A crop slot's buffer (scratch_image), at most six candidates a step.
  auto slot = [](std::vector<cv::Mat>& slots, std::size_t i, cv::Size size) {
    if (slots.size() <= i) slots.resize(i + 1);
    return scratch_image(slots[i], size, CV_8UC1);
  };
  if (p.work_width > 0 && skin_in.cols > p.work_width) {
    // Choose at work_width, then scale the chosen hands back up.
    const double k = static_cast<double>(p.work_width) / skin_in.cols;
    cv::Mat& small = S.small;
    cv::resize(skin_in, small, cv::Size(), k, k, cv::INTER_AREA);
    cv::threshold(small, small, 127, 255, cv::THRESH_BINARY);
    std::vector<cv::Rect> sf;
    for (auto& f : faces)
      sf.emplace_back(static_cast<int>(f.x * k), static_cast<int>(f.y * k), static_cast<int>(std::ceil(f.width * k)),
                      static_cast<int>(std::ceil(f.height * k)));
    HandSelectParams q = p;
    q.work_width = 0;
    HandPose prev_small;
    if (prev) {
      prev_small = *prev;
      prev_small.palm *= k;
      prev_small.radius *= k;
    }
    auto out = select_hands(small, sf, q, prev ? &prev_small : nullptr, reject, &S);
    const cv::Rect image(0, 0, skin_in.cols, skin_in.rows);
    for (std::size_t i = 0; i < out.size(); ++i) {
      HandCandidate& c = out[i];
      const cv::Rect big = cv::Rect(static_cast<int>(c.box.x / k), static_cast<int>(c.box.y / k),
                                    static_cast<int>(std::ceil(c.box.width / k)), static_cast<int>(std::ceil(c.box.height / k))) & image;
      cv::Mat up = scratch_image(S.up, big.size(), CV_8UC1), on = scratch_image(S.skin_on, big.size(), CV_8UC1);
      cv::resize(c.crop, up, big.size(), 0, 0, cv::INTER_LINEAR);
      // Back on the full-size mask: the scaled hand's pixels that are skin there, (up > 127) & (skin > 0).
      cv::compare(up, 127, up, cv::CMP_GT);
      cv::compare(skin_in(big), 0, on, cv::CMP_GT);
      c.crop = slot(S.big, i, big.size());
      cv::bitwise_and(up, on, c.crop);
      c.box = big;
      c.area = cv::countNonZero(c.crop);
      c.pose.palm /= k;
      c.pose.radius /= k;
    }
    return out;
  }
  cv::Mat& skin = S.skin;
  skin_in.copyTo(skin);
  for (auto& f : faces) skin(face_and_neck(f, skin.size())).setTo(0);
  // The 8-connected components as runs (RunComponents) instead of a label per pixel. The large ones are taken in the
  // order of cv::connectedComponents' labels (used here before), so that candidates of equal area sort as they always
  // did: by each component's first 2 x 2 block in the raster order of blocks (RunComponents::first_blocks; the label
  // order on 3,000 random masks of 178,339 components, and BinaryOps.FirstBlocksAscendingAreTheLabellingsLabelOrder tests it).
  RunComponents& rc = S.runs;
  rc.build(skin);
  std::vector<std::uint64_t>& first_block = S.first_block;
  rc.first_blocks(first_block);
  const double image_area = static_cast<double>(skin.total());
  std::vector<int> big;  // components, in label order
  for (std::size_t i = 0; i < rc.comps.size(); ++i)
    if (rc.comps[i].area >= p.min_area_ratio * image_area) big.push_back(static_cast<int>(i));
  std::sort(big.begin(), big.end(), [&](int a, int b) {
    return first_block[static_cast<std::size_t>(a)] < first_block[static_cast<std::size_t>(b)];
  });
  const auto comp = [&](int i) -> const RunComponents::Component& { return rc.comps[static_cast<std::size_t>(i)]; };
  if (rc.comps.empty()) {
    reject = "no_skin";
    return {};
  }
  if (big.empty()) {
    reject = "too_small";
    return {};
  }
  // The six largest are enough candidates.
  std::sort(big.begin(), big.end(), [&](int a, int b) { return comp(a).area > comp(b).area; });
  if (big.size() > 6) big.resize(6);
  GeometryParams g;
  g.cut = p.cut;
  std::vector<HandCandidate> cands;
  for (std::size_t b = 0; b < big.size(); ++b) {
    const int i = big[b];
    HandCandidate c;
    c.box = comp(i).box();
    c.crop = slot(S.crops, b, c.box.size());
    rc.paint(i, c.crop, c.box);  // the component's pixels in its box (what labels(box) == i gave)
    if (!analyse_region(c.crop, c.box.tl(), skin.size(), g, c.pose, &S.geometry)) continue;
    c.area = cv::countNonZero(c.crop);
    if (c.area <= 0) continue;
    const double palm_share = 3.14159265358979 * c.pose.radius * c.pose.radius / c.area;
    const double share = c.area / image_area;
    double s = std::sqrt(share);
    if (share > 0.3) s *= 0.3;  // a hand seldom fills a third of the view: a wall, a desk, a torso
    // An arm enters from below or a side and the wrist cut takes it off; a desk or a wall still meets the border wide.
    const bool arm = c.pose.from_border && c.pose.arm_dir.y > -0.3 && c.pose.entry <= 5;
    if (arm) s *= 1.5;
    else if (c.pose.from_border && c.pose.entry > 5) s *= 0.5;
    s *= 1 + 0.3 * std::min(c.pose.fingers, 5);
    // A hand meets the view's border only where its arm enters; contact on the other borders after the cut means the
    // region runs on into a wall, a desk or a body (a beige wall below a dark hand: 2.1-2.3 palm radii).
    s /= 1 + c.pose.aside;
    // And before the cut: a forearm meets the border over about its width, two palm radii (three or four where it
    // enters at a slant or at a corner); a wall, a desk or a band of background across the view, over many more.
    if (p.max_contact > 0 && c.pose.contact > p.max_contact) s /= 1 + (c.pose.contact - p.max_contact) / p.max_contact;
    if (palm_share < 0.15 || palm_share > 0.8) s *= 0.6;
    if (prev && std::hypot(c.pose.palm.x - prev->palm.x, c.pose.palm.y - prev->palm.y) < 3 * prev->radius) s *= 1.5;
    c.pose.score = s;
    cands.push_back(std::move(c));
  }
  if (cands.empty()) {
    reject = "too_small";
    return {};
  }
  std::sort(cands.begin(), cands.end(), [](const HandCandidate& a, const HandCandidate& b) { return a.pose.score > b.pose.score; });
  if (cands.front().pose.score < p.min_score) {
    reject = "not_hand";
    return {};
  }
  const std::size_t keep = std::min<std::size_t>(cands.size(), p.hands == 2 || p.pick != "best" ? 2 : 1);
  cands.resize(keep);
  if (keep == 2) {
    std::sort(cands.begin(), cands.end(), [](const HandCandidate& a, const HandCandidate& b) { return a.pose.palm.x < b.pose.palm.x; });
    cands[0].pose.side = "left";
    cands[1].pose.side = "right";
    if (p.hands == 1) {
      // pick: left/right of the two best
      HandCandidate c = std::move(p.pick == "left" ? cands[0] : cands[1]);
      cands.clear();
      cands.push_back(std::move(c));
    }
  }
  return cands;
}

}  // namespace gf::robust
