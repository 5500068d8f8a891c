#include "binary_ops.hpp"

#include <opencv2/imgproc.hpp>

namespace gf {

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

int largest_component(const cv::Mat& mask, int min_area, cv::Mat& out, int& total, int& kept, GateScratch* s) {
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

std::vector<cv::Point> largest_outer_contour(const cv::Mat& mask, const cv::Rect& roi, cv::Point origin) {
  std::vector<std::vector<cv::Point>> c;
  // No copy of ours: findContours leaves its input as it is (OpenCV >= 3.2) and traces a bordered copy of its own.
  cv::findContours(mask(roi), c, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE, roi.tl() + origin);
  std::vector<cv::Point> best;
  for (auto& x : c)
    if (x.size() > best.size()) best = std::move(x);
  return best;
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
