#include "binary_ops.hpp"

#include <algorithm>
#include <climits>
#include <cstring>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <opencv2/imgproc.hpp>
#include <opencv2/imgproc/imgproc_c.h>

namespace gf {

namespace {
// Row y of a 0/255 mask as bits, bit x of word x / 64 set when the pixel is on; the bits past the row's end are 0.
void row_bits(const uchar* p, int w, std::uint64_t* bits) {
  const int words = (w + 63) / 64;
  int x = 0;
#if defined(__SSE2__)
  const __m128i zero = _mm_setzero_si128();
  for (; x + 64 <= w; x += 64) {
    std::uint64_t v = 0;
    for (int k = 0; k < 4; ++k) {
      const __m128i b = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + x + 16 * k));
      const auto off = static_cast<std::uint64_t>(static_cast<unsigned>(_mm_movemask_epi8(_mm_cmpeq_epi8(b, zero))));
      v |= (~off & 0xFFFFu) << (16 * k);
    }
    bits[x / 64] = v;
  }
#endif
  for (int k = x / 64; k < words; ++k) bits[k] = 0;
  for (; x < w; ++x)
    if (p[x]) bits[x / 64] |= std::uint64_t{1} << (x % 64);
}
}  // namespace

void RunComponents::build(const cv::Mat& mask) {
  CV_Assert(mask.type() == CV_8UC1);
  comps.clear();
  const int w = mask.cols, words = (w + 63) / 64;
  bits.resize(static_cast<std::size_t>(words));
  // At most (w + 1) / 2 runs a row: the buffers take the whole mask's worst case (without writing it: NoInitAllocator),
  // are written by index, and are cut to the runs found at the end.
  const std::size_t cap = static_cast<std::size_t>(mask.rows) * static_cast<std::size_t>((w + 1) / 2);
  runs.resize(cap);
  parent.resize(cap);
  Run* R = runs.data();
  int* P = parent.data();
  int n = 0;
  int prev_begin = 0, prev_end = 0;  // the runs of the row above
  for (int y = 0; y < mask.rows; ++y) {
    const uchar* p = mask.ptr<uchar>(y);
    const int row_begin = n;
    // The runs from the row's bits: each change between neighbouring bits starts or ends one, in turn.
    row_bits(p, w, bits.data());
    bool in = false;
    int x0 = 0;
    std::uint64_t carry = 0;  // the last bit of the word before
    for (int k = 0; k < words; ++k) {
      const std::uint64_t b = bits[static_cast<std::size_t>(k)];
      for (std::uint64_t t = b ^ ((b << 1) | carry); t; t &= t - 1) {
        const int x = 64 * k + __builtin_ctzll(t);
        if (!in) {
          x0 = x;
        } else {
          R[n] = {y, x0, x, 0};
          P[n] = n;
          ++n;
        }
        in = !in;
      }
      carry = b >> 63;
    }
    if (in) {
      R[n] = {y, x0, w, 0};
      P[n] = n;
      ++n;
    }
    const int row_end = n;
    // Join this row's runs with those above that touch them, 8-connected: [b0, b1) touches [a0, a1) when
    // b1 >= a0 and b0 <= a1. A union keeps the smaller root; i's own root is followed as it goes (only this loop
    // changes it), the other side's found by path halving.
    if (prev_end > prev_begin) {
      int j = prev_begin;
      for (int i = row_begin; i < row_end; ++i) {
        const int b0 = R[i].x0, b1 = R[i].x1;
        while (j < prev_end && R[j].x1 < b0) ++j;
        int ri = i;
        for (int k = j; k < prev_end && R[k].x0 <= b1; ++k) {
          int rk = k;
          while (P[rk] != rk) rk = P[rk] = P[P[rk]];
          if (rk < ri) {
            P[ri] = rk;
            ri = rk;
          } else if (rk > ri) {
            P[rk] = ri;
          }
        }
      }
    }
    prev_begin = row_begin;
    prev_end = row_end;
  }
  runs.resize(static_cast<std::size_t>(n));
  parent.resize(static_cast<std::size_t>(n));
  // A root is its set's first run (unions keep the smaller index) and every parent link points to a smaller index,
  // so in run order a run's parent already has its root's component number: roots number the components by their
  // first run.
  for (int i = 0; i < n; ++i) {
    Run& r = R[i];
    const int up = P[i];
    if (up == i) {
      r.comp = static_cast<int>(comps.size());
      Component c;
      c.x0 = c.first_x = r.x0;
      c.x1 = r.x1 - 1;
      c.y0 = c.y1 = r.y;
      comps.push_back(c);
    } else {
      r.comp = R[up].comp;
    }
    Component& c = comps[static_cast<std::size_t>(r.comp)];
    const int len = r.x1 - r.x0;
    c.area += len;
    c.x0 = std::min(c.x0, r.x0);
    c.x1 = std::max(c.x1, r.x1 - 1);
    c.y1 = r.y;  // runs come in row order
    c.sum_x += static_cast<std::int64_t>(r.x0 + r.x1 - 1) * len / 2;
    c.sum_y += static_cast<std::int64_t>(r.y) * len;
  }
}

void RunComponents::paint(int c, cv::Mat& out, cv::Rect roi) const {
  zero_mask(out, roi.size());
  if (c < 0 || c >= static_cast<int>(comps.size())) return;
  // Only the rows the component spans inside roi: the runs are in row order.
  const Component& k = comps[static_cast<std::size_t>(c)];
  const int y0 = std::max(k.y0, roi.y), y1 = std::min(k.y1, roi.y + roi.height - 1);
  auto it = std::lower_bound(runs.begin(), runs.end(), y0, [](const Run& r, int y) { return r.y < y; });
  for (; it != runs.end() && it->y <= y1; ++it) {
    if (it->comp != c) continue;
    const int x0 = std::max(it->x0, roi.x), x1 = std::min(it->x1, roi.x + roi.width);
    if (x0 < x1) std::memset(out.ptr<uchar>(it->y - roi.y) + (x0 - roi.x), 255, static_cast<std::size_t>(x1 - x0));
  }
}

void RunComponents::first_blocks(std::vector<std::uint64_t>& key) const {
  key.assign(comps.size(), UINT64_MAX);
  for (const Run& r : runs) {
    std::uint64_t& b = key[static_cast<std::size_t>(r.comp)];
    b = std::min(b, (static_cast<std::uint64_t>(r.y >> 1) << 32) | static_cast<std::uint32_t>(r.x0 >> 1));
  }
}

void binary_median(const cv::Mat& mask, cv::Mat& out, int k, GateScratch* s) {
  CV_Assert(mask.type() == CV_8UC1 && k % 2 == 1);
  if (k <= 1) {
    mask.copyTo(out);
    return;
  }
  cv::Mat local_ones, local_sum;
  cv::Mat& ones = s ? s->ones : local_ones;
  cv::Mat& sum = s ? s->sum : local_sum;
  cv::threshold(mask, ones, 0, 1, cv::THRESH_BINARY);
  cv::boxFilter(ones, sum, CV_16U, cv::Size(k, k), cv::Point(-1, -1), false, cv::BORDER_REPLICATE);
  cv::compare(sum, cv::Scalar(k * k / 2), out, cv::CMP_GT);
}

namespace {
// largest_component by labelling every pixel: the labelling's order breaks ties between equal areas.
int largest_component_labelled(const cv::Mat& mask, int min_area, cv::Mat& out, int& total, int& kept, GateScratch* s) {
  cv::Mat local;
  cv::Mat& labels = s ? s->labels : local;
  const int n = cv::connectedComponents(mask, labels, 8, CV_32S);
  std::vector<int> area(static_cast<std::size_t>(n), 0);
  for (int y = 0; y < labels.rows; ++y) {
    const int* l = labels.ptr<int>(y);
    for (int x = 0; x < labels.cols; ++x) ++area[static_cast<std::size_t>(l[x])];
  }
  total = 0;
  kept = 0;
  int best = 0, best_area = 0;
  for (int i = 1; i < n; ++i) {
    total += area[static_cast<std::size_t>(i)];
    if (area[static_cast<std::size_t>(i)] >= min_area) {
      ++kept;
      if (area[static_cast<std::size_t>(i)] > best_area) {
        best_area = area[static_cast<std::size_t>(i)];
        best = i;
      }
    }
  }
  if (best == 0) {
    zero_mask(out, mask.size());
    return 0;
  }
  cv::compare(labels, cv::Scalar(best), out, cv::CMP_EQ);
  return best_area;
}
}  // namespace

int largest_component(const cv::Mat& mask, int min_area, cv::Mat& out, int& total, int& kept, GateScratch* s) {
  RunComponents local;
  RunComponents& rc = s ? s->runs : local;
  rc.build(mask);
  total = 0;
  kept = 0;
  int best = -1, best_area = 0;
  bool tie = false;
  for (std::size_t i = 0; i < rc.comps.size(); ++i) {
    const int a = rc.comps[i].area;
    total += a;
    if (a < min_area) continue;
    ++kept;
    if (a > best_area) {
      best_area = a;
      best = static_cast<int>(i);
      tie = false;
    } else if (a == best_area) {
      tie = true;
    }
  }
  if (best < 0) {
    zero_mask(out, mask.size());
    return 0;
  }
  // Two largest regions of one area: which one is kept is the labelling's order, so the labels decide.
  if (tie) return largest_component_labelled(mask, min_area, out, total, kept, s);
  rc.paint(best, out, mask.size());
  return best_area;
}

int components_with_stats(const cv::Mat& mask, cv::Mat& labels, cv::Mat& stats, cv::Mat& centroids) {
  const int n = cv::connectedComponents(mask, labels, 8, CV_32S);
  std::vector<int> x0(static_cast<std::size_t>(n), labels.cols), y0(static_cast<std::size_t>(n), labels.rows),
      x1(static_cast<std::size_t>(n), -1), y1(static_cast<std::size_t>(n), -1), area(static_cast<std::size_t>(n), 0);
  std::vector<double> sx(static_cast<std::size_t>(n), 0), sy(static_cast<std::size_t>(n), 0);
  for (int y = 0; y < labels.rows; ++y) {
    const int* l = labels.ptr<int>(y);
    for (int x = 0; x < labels.cols; ++x) {
      const auto k = static_cast<std::size_t>(l[x]);
      if (x < x0[k]) x0[k] = x;
      if (x > x1[k]) x1[k] = x;
      if (y < y0[k]) y0[k] = y;
      y1[k] = y;
      ++area[k];
      sx[k] += x;
      sy[k] += y;
    }
  }
  stats.create(n, 5, CV_32S);
  centroids.create(n, 2, CV_64F);
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    int* s = stats.ptr<int>(i);
    s[cv::CC_STAT_LEFT] = x0[k];
    s[cv::CC_STAT_TOP] = y0[k];
    s[cv::CC_STAT_WIDTH] = x1[k] - x0[k] + 1;
    s[cv::CC_STAT_HEIGHT] = y1[k] - y0[k] + 1;
    s[cv::CC_STAT_AREA] = area[k];
    centroids.at<double>(i, 0) = area[k] ? sx[k] / area[k] : 0;
    centroids.at<double>(i, 1) = area[k] ? sy[k] / area[k] : 0;
  }
  return n;
}

OuterContours::OuterContours() = default;
OuterContours::OuterContours(const OuterContours&) {}
OuterContours& OuterContours::operator=(const OuterContours&) { return *this; }
OuterContours::~OuterContours() {
  if (storage_) {
    auto* st = static_cast<CvMemStorage*>(storage_);
    cvReleaseMemStorage(&st);
  }
}

std::span<const std::vector<cv::Point>> OuterContours::find(const cv::Mat& mask, const cv::Rect& roi, cv::Point origin) {
  CV_Assert(mask.type() == CV_8UC1);
  if (roi.area() <= 0) return {};
  // What cv::findContours does, in kept buffers: a copy of the region with a 1-pixel off border (the scanner marks
  // the pixels it traces, and the border keeps it inside the image), the scanner on it, the contours copied out in
  // the order of their list (RETR_EXTERNAL: no children, so findContours' tree walk is the list).
  cv::Mat b = scratch_image(bordered_, {roi.width + 2, roi.height + 2}, CV_8UC1);
  cv::copyMakeBorder(mask(roi), b, 1, 1, 1, 1, cv::BORDER_CONSTANT | cv::BORDER_ISOLATED, cv::Scalar(0));
  if (!storage_) storage_ = cvCreateMemStorage(0);
  auto* st = static_cast<CvMemStorage*>(storage_);
  cvClearMemStorage(st);  // its blocks stay for the next call
  CvMat img = cvMat(b);
  CvSeq* first = nullptr;
  const cv::Point at = roi.tl() + origin - cv::Point(1, 1);
  cvFindContours(&img, st, &first, sizeof(CvContour), CV_RETR_EXTERNAL, CV_CHAIN_APPROX_NONE, cvPoint(at.x, at.y));
  std::size_t n = 0;
  for (CvSeq* c = first; c; c = c->h_next, ++n) {
    if (found_.size() <= n) found_.emplace_back();
    std::vector<cv::Point>& out = found_[n];
    out.resize(static_cast<std::size_t>(c->total));
    if (c->total > 0) cvCvtSeqToArray(c, out.data());
  }
  return {found_.data(), n};
}

std::vector<cv::Point> largest_outer_contour(const cv::Mat& mask, const cv::Rect& roi, cv::Point origin,
                                             OuterContours* scratch) {
  OuterContours local;
  OuterContours& s = scratch ? *scratch : local;
  const std::vector<cv::Point>* best = nullptr;
  for (const std::vector<cv::Point>& x : s.find(mask, roi, origin))
    if (!best || x.size() > best->size()) best = &x;
  return best ? *best : std::vector<cv::Point>{};
}

void chamfer_distance_5x5(const cv::Mat& src, cv::Mat& dist, cv::Mat& temp) {
  CV_Assert(src.type() == CV_8UC1);
  const int W = src.cols, H = src.rows;
  dist.create(src.size(), CV_32F);
  if (W == 0 || H == 0) return;
  // OpenCV's mask for DIST_L2 at 5 x 5, in 16.16 fixed point (rounded as cvRound does).
  constexpr int kShift = 16;
  const auto fix = [](float v) { return static_cast<unsigned>(cvRound(v * (1 << kShift))); };  // in float, as OpenCV
  const unsigned hv = fix(1.0f), diag = fix(1.4f), knight = fix(2.1969f);
  const unsigned far = UINT_MAX - knight;  // beyond reach (only where no off pixel is)
  const float scale = 1.f / (1 << kShift);
  constexpr int B = 2;  // two far rows and columns around the image
  const int TW = W + 2 * B;
  cv::Mat t = scratch_image(temp, {TW, H + 2 * B}, CV_32SC1);
  const auto row = [&](int y) { return reinterpret_cast<unsigned*>(t.ptr<int>(y + B)) + B; };
  for (int y : {-2, -1, H, H + 1}) std::fill_n(row(y) - B, TW, far);
  for (int y = 0; y < H; ++y) {
    const uchar* s = src.ptr<uchar>(y);
    unsigned* r = row(y);
    const unsigned *u1 = row(y - 1), *u2 = row(y - 2);
    r[-1] = r[-2] = r[W] = r[W + 1] = far;
    for (int x = 0; x < W; ++x) {
      if (!s[x]) {
        r[x] = 0;
        continue;
      }
      unsigned m = u2[x - 1] + knight;
      m = std::min(m, u2[x + 1] + knight);
      m = std::min(m, u1[x - 2] + knight);
      m = std::min(m, u1[x - 1] + diag);
      m = std::min(m, u1[x] + hv);
      m = std::min(m, u1[x + 1] + diag);
      m = std::min(m, u1[x + 2] + knight);
      m = std::min(m, r[x - 1] + hv);
      r[x] = std::min(m, far);
    }
  }
  for (int y = H - 1; y >= 0; --y) {
    unsigned* r = row(y);
    const unsigned *d1 = row(y + 1), *d2 = row(y + 2);
    float* d = dist.ptr<float>(y);
    for (int x = W - 1; x >= 0; --x) {
      unsigned m = r[x];
      if (m > hv) {
        m = std::min(m, d2[x + 1] + knight);
        m = std::min(m, d2[x - 1] + knight);
        m = std::min(m, d1[x + 2] + knight);
        m = std::min(m, d1[x + 1] + diag);
        m = std::min(m, d1[x] + hv);
        m = std::min(m, d1[x - 1] + diag);
        m = std::min(m, d1[x - 2] + knight);
        m = std::min(m, r[x + 1] + hv);
        r[x] = m;
      }
      d[x] = static_cast<float>(m * scale);
    }
  }
}

std::vector<cv::Point> outer_border(const cv::Mat& mask, cv::Point start, cv::Point origin) {
  CV_Assert(mask.type() == CV_8UC1);
  // Chain codes as OpenCV numbers them: 0 = right, then counter-clockwise on screen (y grows downwards).
  static constexpr int kDx[8] = {1, 1, 0, -1, -1, -1, 0, 1};
  static constexpr int kDy[8] = {0, -1, -1, -1, 0, 1, 1, 1};
  const auto w = static_cast<unsigned>(mask.cols), h = static_cast<unsigned>(mask.rows);
  const auto on = [&](int x, int y) {
    return static_cast<unsigned>(x) < w && static_cast<unsigned>(y) < h && mask.ptr<uchar>(y)[x] != 0;
  };
  std::vector<cv::Point> out;
  if (!on(start.x, start.y)) return out;
  // The first on neighbour clockwise from the left one (which is off: start is the component's first pixel).
  int s = 4;
  do s = (s - 1) & 7;
  while (s != 4 && !on(start.x + kDx[s], start.y + kDy[s]));
  if (s == 4) {  // a single pixel
    out.push_back(start + origin);
    return out;
  }
  const cv::Point second(start.x + kDx[s], start.y + kDy[s]);
  cv::Point p = start;
  for (;;) {
    // Counter-clockwise from the direction just after the one back to the previous pixel, the first on neighbour
    // (there is one: the previous pixel itself, at most a full turn on).
    cv::Point next = p;
    for (int k = s + 1; k <= s + 8; ++k) {
      const int d = k & 7;
      if (on(p.x + kDx[d], p.y + kDy[d])) {
        s = d;
        next = cv::Point(p.x + kDx[d], p.y + kDy[d]);
        break;
      }
    }
    out.push_back(p + origin);
    if (next == start && p == second) break;
    p = next;
    s = (s + 4) & 7;
  }
  return out;
}

cv::Rect scan_bounds(const cv::Mat& mask) {
  cv::Mat rows, cols;
  cv::reduce(mask, rows, 1, cv::REDUCE_MAX);  // one value per row
  cv::reduce(mask, cols, 0, cv::REDUCE_MAX);  // one value per column
  int y0 = -1, y1 = -1, x0 = -1, x1 = -1;
  for (int y = 0; y < rows.rows; ++y)
    if (rows.at<uchar>(y, 0)) {
      if (y0 < 0) y0 = y;
      y1 = y;
    }
  for (int x = 0; x < cols.cols; ++x)
    if (cols.at<uchar>(0, x)) {
      if (x0 < 0) x0 = x;
      x1 = x;
    }
  if (y0 < 0) return {};
  return {x0, y0, x1 - x0 + 1, y1 - y0 + 1};
}

}  // namespace gf
