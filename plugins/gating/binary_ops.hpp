#pragma once
// Fast operations on 0/255 masks, each identical in result to the plain OpenCV call it replaces (tests prove it).
#include <cstdint>
#include <memory>
#include <new>
#include <span>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

namespace gf {

/// An allocator whose resize() leaves new elements of a trivial type uninitialised (default-, not value-initialised),
/// for buffers that are sized for the worst case and then written by index.
template <class T>
struct NoInitAllocator : std::allocator<T> {
  template <class U>
  struct rebind {
    using other = NoInitAllocator<U>;
  };
  NoInitAllocator() = default;
  template <class U>
  NoInitAllocator(const NoInitAllocator<U>&) noexcept {}
  template <class U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... A>
  void construct(U* p, A&&... a) {
    ::new (static_cast<void*>(p)) U(std::forward<A>(a)...);
  }
};

/// The 8-connected components of a mask's on (non-zero) pixels as runs: each row's spans of on pixels, the spans
/// of neighbouring rows that touch (8-connectivity) joined by union-find. The work is one word-wise scan of the mask
/// plus a step per run, so a clean mask (a few runs a row) costs a fraction of labelling every pixel, and the
/// components' areas, boxes and coordinate sums come from the runs. The components' order is their first run's in
/// raster order; that is not always cv::connectedComponents' label order (it scans 2 x 2 blocks), so a caller that
/// breaks ties by label order falls back to the labels (region_gate_p1 does).
struct RunComponents {
  struct Run {
    int y, x0, x1;  ///< row, first on pixel, one past the last
    int comp;       ///< the component's index in `comps`
  };
  struct Component {
    int area = 0, x0 = 0, y0 = 0, x1 = 0, y1 = 0;  ///< pixel count; box corners, inclusive
    int first_x = 0;                               ///< its first pixel in raster order is (first_x, y0)
    std::int64_t sum_x = 0, sum_y = 0;             ///< sums of the pixels' coordinates (exact)
    cv::Rect box() const { return {x0, y0, x1 - x0 + 1, y1 - y0 + 1}; }
  };
  std::vector<Run, NoInitAllocator<Run>> runs;
  std::vector<Component> comps;
  std::vector<int, NoInitAllocator<int>> parent;  ///< union-find over the runs (scratch)
  std::vector<std::uint64_t> bits;  ///< a row of the mask as bits (scratch)

  /// Finds the components of `mask` (CV_8UC1), replacing what an earlier call found; the buffers are kept.
  void build(const cv::Mat& mask);
  /// `out` = the 0/255 mask of component `c` (of `size`, every pixel written).
  void paint(int c, cv::Mat& out, cv::Size size) const { paint(c, out, cv::Rect({0, 0}, size)); }
  /// `out` = the 0/255 mask of component `c`'s pixels inside `roi`, in roi coordinates (of roi's size, every pixel
  /// written; a buffer of that size and type is written in place).
  void paint(int c, cv::Mat& out, cv::Rect roi) const;
  /// Per component, its first 2 x 2 block in the raster order of blocks (rows 2k and 2k + 1, columns 2j and 2j + 1)
  /// as (k << 32 | j). Ascending, these keys are cv::connectedComponents' (8-way) label order: it labels by blocks.
  void first_blocks(std::vector<std::uint64_t>& key) const;
};

/// The outer contours of a mask's on pixels, found in buffers a caller keeps between frames: the same points in the
/// same order as cv::findContours(mask(roi), c, RETR_EXTERNAL, CHAIN_APPROX_NONE, roi.tl() + origin), without the
/// per-call allocations of that call (its bordered copy of the mask, its storage, a vector per contour). It runs the
/// same border following (OpenCV's contour scanner, through its C interface) on a bordered copy it keeps. A copy of
/// an OuterContours is a fresh, empty one (nothing in it is worth copying).
class OuterContours {
 public:
  OuterContours();
  OuterContours(const OuterContours&);
  OuterContours& operator=(const OuterContours&);
  ~OuterContours();
  /// The contours of `mask(roi)` (CV_8UC1; any non-zero pixel is on), in image coordinates (`origin`: where
  /// mask(0, 0) lies in the image); none for an empty `roi`. Valid until the next call on this object.
  std::span<const std::vector<cv::Point>> find(const cv::Mat& mask, const cv::Rect& roi, cv::Point origin = {0, 0});

 private:
  cv::Mat bordered_;
  void* storage_ = nullptr;  ///< the scanner's CvMemStorage, cleared (its blocks kept) by each call
  std::vector<std::vector<cv::Point>> found_;  ///< the first n of them are the contours; all keep their capacity
};

/// Per-frame buffers a caller keeps between frames (the gating nodes do), so no frame allocates them again. Any
/// function taking one also works without (nullptr: its own buffers).
struct GateScratch {
  cv::Mat labels, stats, centroids, ones, sum, filtered, morph;
  RunComponents runs;
  OuterContours contours;
};

/// A `size` image of `type` in `store`'s memory: a scratch image whose size changes from call to call without an
/// allocation each time. `store` grows (to 1.5 times what is asked) when it is too small or of another type and never
/// shrinks. The image is continuous, its pixels undefined; it shares `store`'s buffer and reference count, so it stays
/// valid after `store` is gone, and the next call on the same `store` hands out the same memory again. It is a view
/// of `store` (Mat::isSubmatrix): a function that reads past an image's edge into its parent when not told otherwise
/// (cv::copyMakeBorder, OpenCV's filters) must get BORDER_ISOLATED, or it reads `store`'s other bytes.
inline cv::Mat scratch_image(cv::Mat& store, cv::Size size, int type) {
  const int n = size.width * size.height;
  if (n <= 0) return cv::Mat(size, type);
  if (store.empty() || store.type() != type || static_cast<int>(store.total()) < n) store.create(1, n + n / 2, type);
  return store.colRange(0, n).reshape(0, size.height);
}

/// `m` as a `size` 8-bit mask of zeros, in its own buffer when that has the size already.
inline void zero_mask(cv::Mat& m, cv::Size size) {
  m.create(size, CV_8UC1);
  m.setTo(0);
}

/// Median filter of a 0/255 mask with an odd k x k window: a pixel is on when more than half of its window is
/// on. Same result as cv::medianBlur(mask, out, k) (both replicate the border), computed as a box count.
void binary_median(const cv::Mat& mask, cv::Mat& out, int k, GateScratch* s = nullptr);

/// The largest 8-connected component of `mask` whose area is at least `min_area` pixels: its mask in `out`
/// (0/255) and its area. Returns 0 (and an empty-of-pixels `out`) when none. `total` gets the on-pixel count.
/// The components as runs (RunComponents); where two of the largest area tie, cv::connectedComponents' labels and
/// their order decide, as they always did.
int largest_component(const cv::Mat& mask, int min_area, cv::Mat& out, int& total, int& kept, GateScratch* s = nullptr);

/// Same labels, stats (CC_STAT_LEFT/TOP/WIDTH/HEIGHT/AREA, CV_32S) and centroids (CV_64F) as
/// cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S), about twice as fast on noisy masks:
/// labels only (cv::connectedComponents), then one pass over them for the stats.
int components_with_stats(const cv::Mat& mask, cv::Mat& labels, cv::Mat& stats, cv::Mat& centroids);

/// The longest outer contour of the on pixels inside `roi` (all pixels, image coordinates); empty when none; of two
/// as long, cv::findContours' first. `origin`: where mask(0, 0) lies in the image, for a mask that is a crop of it.
/// `scratch` (kept by the caller; may be null) spares the search's allocations.
std::vector<cv::Point> largest_outer_contour(const cv::Mat& mask, const cv::Rect& roi, cv::Point origin = {0, 0},
                                             OuterContours* scratch = nullptr);

/// cv::distanceTransform(src, dist, DIST_L2, DIST_MASK_5): Borgefors' 5 x 5 chamfer distance to the nearest off pixel,
/// with OpenCV's weights (1, 1.4 and 2.1969 in 16.16 fixed point), one forward and one backward pass, the same values
/// wherever `src` (CV_8UC1) has an off pixel. `dist` becomes CV_32F of `src`'s size (a scratch_image of that size and
/// type is written in place); `temp` is the passes' buffer, kept by the caller (grown, never shrunk: no allocation once
/// it is large enough), where OpenCV allocates one each call.
void chamfer_distance_5x5(const cv::Mat& src, cv::Mat& dist, cv::Mat& temp);

/// The outer border of the 8-connected component whose first on pixel in raster order is `start`, as
/// cv::findContours(RETR_EXTERNAL, CHAIN_APPROX_NONE) traces it: the same points from the same start in the same order
/// (Suzuki and Abe's border following, as OpenCV steps it: the first neighbour clockwise from the background pixel on
/// the left, then counter-clockwise around each pixel from the one it came from). Pixels beyond the mask are off, as
/// in findContours' bordered copy. The work is a few neighbour reads per border pixel, where findContours scans and
/// copies the whole region's box; other components in the mask do not matter (no border pixel of this one touches
/// them). `origin` is added to every point.
std::vector<cv::Point> outer_border(const cv::Mat& mask, cv::Point start, cv::Point origin = {0, 0});

/// The bounding rectangle of the on pixels by row and column scans (empty when there are none).
cv::Rect scan_bounds(const cv::Mat& mask);

}  // namespace gf
