#include "overlay_draw.hpp"

#include <array>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include <opencv2/imgproc.hpp>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "gf/media.hpp"

namespace gf {

void add_overlay_ports(NodeSpec& s) {
  using P = OverlayPorts;
  s.input(P::kFrame).input(P::kMask).input(P::kRegions).input(P::kFeatures).input(P::kGesture).input(P::kCommand).input(P::kSide);
}

OverlayInputs overlay_inputs(const ProcessContext& ctx) {
  using P = OverlayPorts;
  OverlayInputs in;
  in.frame = &ctx.in(P::kFrame);
  if (ctx.has(P::kMask)) in.mask = &ctx.in(P::kMask);
  if (ctx.has(P::kRegions)) in.regions = &ctx.in(P::kRegions);
  if (ctx.has(P::kFeatures)) in.features = &ctx.in(P::kFeatures);
  if (ctx.has(P::kGesture)) in.gesture = &ctx.in(P::kGesture);
  if (ctx.has(P::kCommand)) in.command = &ctx.in(P::kCommand);
  if (ctx.has(P::kSide)) in.side = &ctx.in(P::kSide);
  return in;
}

bool display_available() {
  const char* x = std::getenv("DISPLAY");
  const char* w = std::getenv("WAYLAND_DISPLAY");
  return (x && *x) || (w && *w);
}

bool show_in_window(const std::string& title, const cv::Mat& img) {
  const int key = media::show(title, img, 1);
  return key == 'q' || key == 'Q' || key == 27;
}

double FpsMeter::tick(double ts) {
  if (last_ >= 0 && ts > last_) {
    const double inst = 1.0 / (ts - last_);
    fps_ = fps_ == 0 ? inst : 0.9 * fps_ + 0.1 * inst;
  }
  last_ = ts;
  return fps_;
}

PackedMask pack_mask(const cv::Mat& mask) {
  CV_Assert(mask.type() == CV_8UC1);
  PackedMask p;
  p.size = mask.size();
  p.bits = cv::Mat::zeros(mask.rows, (mask.cols + 7) / 8, CV_8UC1);
  for (int y = 0; y < mask.rows; ++y) {
    const uchar* m = mask.ptr<uchar>(y);
    uchar* b = p.bits.ptr<uchar>(y);
    int x = 0;
#if defined(__SSE2__)
    const __m128i zero = _mm_setzero_si128();
    for (; x + 16 <= mask.cols; x += 16) {  // bit i of the movemask is pixel x + i: two bytes, low first
      const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(m + x));
      const unsigned on = ~static_cast<unsigned>(_mm_movemask_epi8(_mm_cmpeq_epi8(v, zero))) & 0xFFFFu;
      b[x / 8] = static_cast<uchar>(on & 0xFFu);
      b[x / 8 + 1] = static_cast<uchar>(on >> 8);
    }
#endif
    for (; x < mask.cols; ++x)
      if (m[x]) b[x / 8] = static_cast<uchar>(b[x / 8] | (1u << (x % 8)));
  }
  return p;
}

cv::Mat unpack_mask(const PackedMask& p) {
  if (p.bits.empty()) return {};
  // Each byte's 8 pixels at once, from a table of the 256 bytes' pixels.
  static const std::array<std::uint64_t, 256> table = [] {
    std::array<std::uint64_t, 256> t{};
    for (unsigned v = 0; v < 256; ++v)
      for (unsigned b = 0; b < 8; ++b)
        if (v & (1u << b)) t[v] |= std::uint64_t{0xFF} << (8 * b);  // pixel b is byte b in memory (little-endian)
    return t;
  }();
  static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the table's bytes are pixels in memory order");
  cv::Mat m(p.size, CV_8UC1);
  const int whole = p.size.width / 8;
  for (int y = 0; y < m.rows; ++y) {
    const uchar* b = p.bits.ptr<uchar>(y);
    uchar* out = m.ptr<uchar>(y);
    for (int i = 0; i < whole; ++i) std::memcpy(out + 8 * i, &table[b[i]], 8);
    for (int x = 8 * whole; x < p.size.width; ++x) out[x] = (b[x / 8] >> (x % 8)) & 1u ? 255 : 0;
  }
  return m;
}

static void label(cv::Mat& img, const std::string& text, cv::Point org, double scale, const cv::Scalar& color) {
  int base = 0;
  const int thick = std::max(1, static_cast<int>(scale * 2));
  cv::Size sz = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, thick, &base);
  cv::rectangle(img, org + cv::Point(-3, base + 3), org + cv::Point(sz.width + 3, -sz.height - 3), cv::Scalar(0, 0, 0),
                cv::FILLED);
  cv::putText(img, text, org, cv::FONT_HERSHEY_SIMPLEX, scale, color, thick, cv::LINE_AA);
}

void mask_outline(cv::Mat& img, const cv::Mat& mask, int t, const cv::Scalar& color) {
  // A band t pixels wide on the edge of the on pixels: t/2 of it outside, the rest inside. A speckled skin mask has
  // thousands of outer contours; tracing and anti-aliasing them took 4-13 ms a 640x480 frame (the gallery's main
  // cost), the band 0.2 ms, and it shows the same pixels a thick contour line would.
  const int out = t / 2, in = std::max(1, t - out);
  cv::Mat on = mask != 0, grown, shrunk;
  if (out > 0) cv::dilate(on, grown, cv::getStructuringElement(cv::MORPH_RECT, {2 * out + 1, 2 * out + 1}));
  else grown = on;
  // Off beyond the image's border, as for findContours: a mask running off the frame is outlined along the edge.
  cv::erode(on, shrunk, cv::getStructuringElement(cv::MORPH_RECT, {2 * in + 1, 2 * in + 1}), {-1, -1}, 1,
            cv::BORDER_CONSTANT, cv::Scalar(0));
  img.setTo(color, grown > shrunk);
}

cv::Mat draw_overlay(const OverlayInputs& in) {
  cv::Mat img = in.frame->bgr.clone();
  const double s = std::max(0.4, img.rows / 480.0);
  const int t = std::max(1, static_cast<int>(std::lround(2 * s)));
  if (in.show_truth && !in.frame->truth_mask.empty() && in.frame->truth_mask.size() == img.size()) {
    std::vector<std::vector<cv::Point>> c;
    cv::findContours(in.frame->truth_mask.clone(), c, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
    cv::drawContours(img, c, -1, cv::Scalar(255, 0, 255), 1, cv::LINE_AA);  // truth: thin magenta
  }
  if (in.mask && !in.mask->mask.empty() && in.mask->mask.size() == img.size()) mask_outline(img, in.mask->mask, t);
  if (in.regions)
    for (const auto& r : in.regions->regions) {
      if (!r.contour.empty()) {
        cv::polylines(img, r.contour, true, cv::Scalar(0, 230, 255), t, cv::LINE_AA);
        std::vector<cv::Point> hull;
        cv::convexHull(r.contour, hull);
        cv::polylines(img, hull, true, cv::Scalar(255, 255, 0), 1, cv::LINE_AA);
      }
      cv::rectangle(img, r.box, cv::Scalar(255, 120, 0), 1);
      cv::circle(img, cv::Point(static_cast<int>(r.centroid.x), static_cast<int>(r.centroid.y)), 3 * t,
                 cv::Scalar(255, 120, 0), cv::FILLED);
    }
  if (in.features)
    for (const auto& p : in.features->points) cv::circle(img, p, 5 * t, cv::Scalar(0, 0, 255), t, cv::LINE_AA);
  char buf[256];
  int y = static_cast<int>(34 * s);
  if (in.gesture) {
    if (in.gesture->rejected)
      std::snprintf(buf, sizeof buf, "rejected: %s", in.gesture->reason.c_str());
    else
      std::snprintf(buf, sizeof buf, "gesture %s  %.2f", in.gesture->label.c_str(), in.gesture->score);
    label(img, buf, cv::Point(static_cast<int>(10 * s), y), 0.9 * s,
          in.gesture->rejected ? cv::Scalar(80, 80, 255) : cv::Scalar(80, 255, 80));
    y += static_cast<int>(34 * s);
  }
  if (in.show_truth && in.frame->label) {
    std::snprintf(buf, sizeof buf, "truth %s", in.frame->label->c_str());
    label(img, buf, cv::Point(static_cast<int>(10 * s), y), 0.6 * s, cv::Scalar(255, 160, 255));
  }
  if (in.command) {
    std::snprintf(buf, sizeof buf, "%s  v=%.2f w=%.2f", in.command->action.c_str(), in.command->linear,
                  in.command->angular);
    label(img, buf, cv::Point(static_cast<int>(10 * s), img.rows - static_cast<int>(12 * s)), 0.7 * s,
          cv::Scalar(255, 255, 255));
  }
  if (in.fps > 0) {
    std::snprintf(buf, sizeof buf, "%.1f fps", in.fps);
    label(img, buf, cv::Point(img.cols - static_cast<int>(110 * s), static_cast<int>(24 * s)), 0.55 * s,
          cv::Scalar(255, 255, 255));
  }
  if (in.side && !in.side->bgr.empty() && in.side->bgr.type() == CV_8UC3) {
    // Beside it, at the overlay's height.
    cv::Mat side;
    const int w = std::max(1, static_cast<int>(std::lround(in.side->bgr.cols * static_cast<double>(img.rows) / in.side->bgr.rows)));
    cv::resize(in.side->bgr, side, {w, img.rows}, 0, 0, cv::INTER_AREA);
    cv::Mat both;
    cv::hconcat(img, side, both);
    return both;
  }
  return img;
}

}  // namespace gf
