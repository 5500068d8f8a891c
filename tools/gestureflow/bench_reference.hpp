#pragma once
// The straight-line references of `gestureflow bench`: the papers' steps written plainly with OpenCV calls, sharing
// no code with the nodes (nothing from plugins/ is linked), so a graph/reference ratio measures the nodes'
// algorithms and the runtime together. Each step is timed on its own.
#include <array>
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace gf::cli::bench {

// Header-only helpers, shared with the robust reference module (bench_robust_reference.cpp), which does not link
// bench_reference.cpp.
using Clock = std::chrono::steady_clock;

/// Milliseconds since `t`, and `t` moved on to now: a stage's time, one after another.
inline double ms_since(Clock::time_point& t) {
  const auto now = Clock::now();
  const double ms = std::chrono::duration<double, std::milli>(now - t).count();
  t = now;
  return ms;
}

/// The classic YCbCr skin Gaussian as a table (row Cr, column Cb): mean (Cb, Cr) = (117.4361, 156.5599), covariance
/// [[160.1301, 12.1430], [12.1430, 299.4574]]; similarity = exp(-d^2 / 2) of the Mahalanobis distance, 0..255.
inline cv::Mat classic_skin_lut() {
  const double mb = 117.4361, mr = 156.5599, sbb = 160.1301, sbr = 12.1430, srr = 299.4574;
  const double det = sbb * srr - sbr * sbr;
  cv::Mat lut(256, 256, CV_8UC1);
  for (int cr = 0; cr < 256; ++cr)
    for (int cb = 0; cb < 256; ++cb) {
      const double db = cb - mb, dr = cr - mr;
      const double d2 = (db * db * srr - 2 * db * dr * sbr + dr * dr * sbb) / det;
      lut.at<uchar>(cr, cb) = cv::saturate_cast<uchar>(255.0 * std::exp(-0.5 * d2));
    }
  return lut;
}

/// What a reference computed on one frame: the finger count (-1 when rejected) and each stage's time.
struct RefResult {
  int fingers = -1;
  double hu1 = 0;  ///< P1's first Hu moment (the moments are the classifier's input; kept so they are computed)
  std::vector<double> stage_ms;
};

/// Pipeline P1 as the NAO paper describes it: YCbCr skin similarity (a Gaussian over Cb, Cr) thresholded by Otsu;
/// blobs from findContours: area >= 2% of the image, height/width in [0.7, 3.0] (border blobs kept, as the shipped
/// P1 does); the largest one's Hu moments (cv::moments, cv::HuMoments); fingertips = convex-hull vertices of sharp
/// k-cosine curvature above the centroid; the count is the gesture.
class P1Reference {
 public:
  P1Reference();
  static std::vector<std::string> stages() { return {"skin", "otsu", "gating", "features"}; }
  RefResult run(const cv::Mat& bgr);

 private:
  cv::Mat lut_, ycrcb_, sim_, mask_;
};

/// Pipeline P2 as the TurtleBot paper describes it: R > G > B and HSV H in (2°, 28°), S in (50, 200); a 5x5 median
/// filter; the largest blob of at least 6% of the image (connectedComponentsWithStats); dilate and erode (5x5);
/// its bounding rectangle with a 5 px margin; 0→1 transitions along the rows of the rectangle's top 7/24, the count
/// that at least 3 rows reach; "five" needs the rectangle's centre within 16 px of the blob's centroid.
class P2Reference {
 public:
  static std::vector<std::string> stages() { return {"skin", "median", "gating", "count"}; }
  RefResult run(const cv::Mat& bgr);

 private:
  cv::Mat hsv_, ch_[3], rule_, hue_, mask_, med_, labels_, stats_, cents_, hand_, kernel_;
};

}  // namespace gf::cli::bench
