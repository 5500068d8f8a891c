#include "skin_rgb_hsv_node.hpp"

#include <cmath>

namespace gf {

void skin_rgb_hsv(const cv::Mat& bgr, cv::Mat& mask, double h_min, double h_max, double s_min, double s_max) {
  CV_Assert(bgr.type() == CV_8UC3);
  mask.create(bgr.size(), CV_8UC1);
  // H > h_min  <=>  60 (G - B) > h_min (R - B);  S > s_min  <=>  255 (R - B) > s_min R. Scaled by 2^10 to integers
  // (bounds are exact for the paper's whole-number degrees and saturations).
  const int K = 1024;
  const long long hmin = std::llround(h_min * K), hmax = std::llround(h_max * K);
  const long long smin = std::llround(s_min * K), smax = std::llround(s_max * K);
  for (int y = 0; y < bgr.rows; ++y) {
    const uchar* p = bgr.ptr<uchar>(y);
    uchar* m = mask.ptr<uchar>(y);
    for (int x = 0; x < bgr.cols; ++x, p += 3) {
      const int b = p[0], g = p[1], r = p[2];
      uchar on = 0;
      if (r > g && g > b) {
        const long long d = r - b;
        const long long h60 = 60LL * (g - b) * K, s255 = 255LL * d * K;
        on = (h60 > hmin * d && h60 < hmax * d && s255 > smin * r && s255 < smax * r) ? 255 : 0;
      }
      m[x] = on;
    }
  }
}

const ParamSchema<SkinRgbHsvParams>& SkinRgbHsvParams::schema() {
  static const auto s = ParamSchema<SkinRgbHsvParams>::build([](auto& d) {
    using P = SkinRgbHsvParams;
    d.field(&P::h_min, "h_min", "hue lower bound, degrees (exclusive)").range(0, 60);
    d.field(&P::h_max, "h_max", "hue upper bound, degrees (exclusive)").range(0, 60);
    d.field(&P::s_min, "s_min", "saturation lower bound, 0-255 (exclusive)").range(0, 255);
    d.field(&P::s_max, "s_max", "saturation upper bound, 0-255 (exclusive)").range(0, 255);
  });
  return s;
}

NodeSpec SkinRgbHsvNode::spec() {
  NodeSpec s;
  s.type = "SkinRgbHsv";
  s.summary = "P2 skin rule: R>G>B and H in (2°,28°) and S in (50,200), one fused pass";
  s.doc = "Pipeline P2's skin detection. H in degrees (OpenCV 8-bit HSV stores H/2: the paper's (2°,28°) is (1,14) "
          "there), S on 0-255. With R>G>B, H = 60(G-B)/(R-B) and S = 255(R-B)/R, so no HSV image is built. "
          "All bounds are exclusive.";
  s.input(kFrame).output(kMask).params_from(SkinRgbHsvParams::schema());
  s.example = "- id: skin\n  type: SkinRgbHsv\n  inputs: {FRAME: frames}\n  outputs: {MASK: skin}";
  return s;
}

Status SkinRgbHsvNode::open(const Params& p) {
  p_ = SkinRgbHsvParams::schema().read(p);
  if (p_.h_min >= p_.h_max) return Status::error("h_min must be below h_max");
  if (p_.s_min >= p_.s_max) return Status::error("s_min must be below s_max");
  return Status::ok();
}

Status SkinRgbHsvNode::process(ProcessContext& ctx) {
  const cv::Mat& bgr = ctx.in(kFrame).bgr;
  Mask m;
  m.mask = masks_.get(bgr.size(), CV_8UC1);  // every pixel written
  skin_rgb_hsv(bgr, m.mask, p_.h_min, p_.h_max, p_.s_min, p_.s_max);
  ctx.emit(kMask, std::move(m));
  return Status::ok();
}

}  // namespace gf
