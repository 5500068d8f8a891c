#pragma once
// Fast operations on 0/255 masks, each identical in result to the plain OpenCV call it replaces (tests prove it).
#include <opencv2/core.hpp>

namespace gf {

/// Per-frame buffers a caller keeps between frames (the gating nodes do), so no frame allocates them again. Any
/// function taking one also works without (nullptr: its own buffers).
struct GateScratch {
  cv::Mat labels, region, stats, centroids, ones, sum, filtered, morph;
};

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
/// Labels only (cv::connectedComponents) and one pass over them for the areas.
int largest_component(const cv::Mat& mask, int min_area, cv::Mat& out, int& total, int& kept, GateScratch* s = nullptr);

/// Same labels, stats (CC_STAT_LEFT/TOP/WIDTH/HEIGHT/AREA, CV_32S) and centroids (CV_64F) as
/// cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S), about twice as fast on noisy masks:
/// labels only (cv::connectedComponents), then one pass over them for the stats.
int components_with_stats(const cv::Mat& mask, cv::Mat& labels, cv::Mat& stats, cv::Mat& centroids);

/// The longest outer contour of the on pixels inside `roi` (all pixels, image coordinates); empty when none.
/// `origin`: where mask(0, 0) lies in the image, for a mask that is a crop of it.
std::vector<cv::Point> largest_outer_contour(const cv::Mat& mask, const cv::Rect& roi, cv::Point origin = {0, 0});

/// The bounding rectangle of the on pixels by row and column scans (empty when there are none).
cv::Rect scan_bounds(const cv::Mat& mask);

}  // namespace gf
