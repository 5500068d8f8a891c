#include "hand_geometry.hpp"

#include <cmath>

#include <opencv2/imgproc.hpp>

#include "binary_ops.hpp"

namespace gf::robust {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Inscribed circle: the maximum of the distance transform (the crop edge counts as background).
bool palm_of(const cv::Mat& region, cv::Point2d& c, double& r, GeometryScratch& s) {
  const cv::Size size(region.cols + 2, region.rows + 2);
  cv::Mat padded = scratch_image(s.padded, size, CV_8UC1), dt = scratch_image(s.dt, size, CV_32F);
  // Isolated: a region that is a view of a larger buffer (scratch_image) must not take its parent's pixels as border.
  cv::copyMakeBorder(region, padded, 1, 1, 1, 1, cv::BORDER_CONSTANT | cv::BORDER_ISOLATED, cv::Scalar(0));
  chamfer_distance_5x5(padded, dt, s.dt_temp);  // cv::distanceTransform(DIST_L2, DIST_MASK_5), its buffer kept
  double mx = 0;
  cv::Point at;
  cv::minMaxLoc(dt, nullptr, &mx, nullptr, &at);
  if (mx <= 0) return false;
  c = cv::Point2d(at.x - 1, at.y - 1);
  r = mx;
  return true;
}

// Where a region meets the image border, per side (left, right, top, bottom): its pixels there and the sums of their
// coordinates in the region's own frame. Only the region's rows and columns that lie on the border are read.
struct Side {
  double n = 0, sx = 0, sy = 0;
};
void border_sides(const cv::Mat& region, cv::Point offset, cv::Size image, Side side[4]) {
  for (int k = 0; k < 4; ++k) side[k] = Side{};
  auto column = [&](int x, Side& s) {
    for (int y = 0; y < region.rows; ++y)
      if (region.at<uchar>(y, x)) s.n += 1, s.sx += x, s.sy += y;
  };
  auto row = [&](int y, Side& s) {
    const uchar* m = region.ptr<uchar>(y);
    for (int x = 0; x < region.cols; ++x)
      if (m[x]) s.n += 1, s.sx += x, s.sy += y;
  };
  if (region.empty()) return;
  if (offset.x == 0) column(0, side[0]);
  if (offset.x + region.cols == image.width) column(region.cols - 1, side[1]);
  if (offset.y == 0) row(0, side[2]);
  if (offset.y + region.rows == image.height) row(region.rows - 1, side[3]);
}

}  // namespace

bool analyse_region(cv::Mat& region, cv::Point offset, cv::Size image, const GeometryParams& p, HandPose& pose,
                    GeometryScratch* scratch) {
  GeometryScratch local;
  GeometryScratch& S = scratch ? *scratch : local;
  cv::Point2d c;
  double r = 0;
  if (!palm_of(region, c, r, S)) return false;
  // Where the region meets the image border: the side with the most pixels.
  Side side[4];
  border_sides(region, offset, image, side);
  int best = 0;
  for (int k = 1; k < 4; ++k)
    if (side[k].n > side[best].n) best = k;
  cv::Point2d dir(0, 1);
  pose.from_border = false;
  pose.entry = side[best].n / r;
  const double touching = side[0].n + side[1].n + side[2].n + side[3].n;
  if (side[best].n >= std::max(3.0, 0.4 * r)) {
    const cv::Point2d e(side[best].sx / side[best].n, side[best].sy / side[best].n);
    const cv::Point2d d = e - c;
    const double len = std::hypot(d.x, d.y);
    if (len > 1e-6) {
      dir = d / len;
      pose.from_border = true;
    }
  }
  // Wrist cut: drop what lies beyond the wrist line, keep the part joined to the palm.
  const double limit = p.cut * r;
  bool cut = false;
  for (int y = 0; y < region.rows; ++y) {
    uchar* m = region.ptr<uchar>(y);
    const double dy = (y - c.y) * dir.y;
    for (int x = 0; x < region.cols; ++x)
      if (m[x] && (x - c.x) * dir.x + dy > limit) {
        m[x] = 0;
        cut = true;
      }
  }
  if (cut) {
    cv::Mat labels = scratch_image(S.labels, region.size(), CV_32S);
    // (the entry is measured again on the cut hand below)
    cv::connectedComponents(region, labels, 8, CV_32S);
    const int keep = labels.at<int>(cv::Point(static_cast<int>(c.x), static_cast<int>(c.y)));
    if (keep > 0) {  // only the part joined to the palm: (labels == keep) & region, in region's own pixels
      cv::Mat joined = scratch_image(S.keep, region.size(), CV_8UC1);
      cv::compare(labels, keep, joined, cv::CMP_EQ);
      cv::bitwise_and(joined, region, region);
    }
    cv::Point2d c2;
    double r2 = 0;
    if (palm_of(region, c2, r2, S)) c = c2, r = r2;
  }
  // Border contact left after the cut, on the side the arm entered by: ~0 for a hand cut at the wrist; wide for a
  // wall or a desk, which the cut hardly changes. And on the other three sides (`aside`): a hand enters the view by
  // one border, at the wrist, so a region that still meets another one runs on into a wall, a desk or a body.
  pose.aside = 0;
  if (pose.from_border) {
    border_sides(region, offset, image, side);
    const double other = side[0].n + side[1].n + side[2].n + side[3].n - side[best].n;
    pose.entry = side[best].n / std::max(1.0, r);
    pose.aside = other / std::max(1.0, r);
  }
  pose.contact = touching / std::max(1.0, r);
  pose.palm = c + cv::Point2d(offset);
  pose.radius = r;
  pose.arm_dir = dir;
  pose.cut = cut;
  pose.fingers = circle_runs(region, c, 2.0 * r, dir, p.exclude_deg, p.min_run_ratio * r);
  return true;
}

int circle_runs(const cv::Mat& mask, cv::Point2d c, double radius, cv::Point2d arm_dir, double exclude_deg, double min_run) {
  if (radius <= 0) return 0;
  const double arm = std::atan2(arm_dir.y, arm_dir.x);
  const int n = std::max(64, static_cast<int>(2 * kPi * radius));  // about a pixel a step
  const double step_len = 2 * kPi * radius / n;
  const double half_ex = exclude_deg * kPi / 360.0;
  std::vector<uchar> on(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const double a = arm + 2 * kPi * i / n;  // from the arm round
    const bool excluded = std::abs(std::remainder(a - arm, 2 * kPi)) < half_ex;
    const int x = static_cast<int>(std::lround(c.x + radius * std::cos(a)));
    const int y = static_cast<int>(std::lround(c.y + radius * std::sin(a)));
    on[static_cast<std::size_t>(i)] = !excluded && x >= 0 && y >= 0 && x < mask.cols && y < mask.rows && mask.at<uchar>(y, x) != 0;
  }
  // Start at an unset sample so that no run wraps around.
  int start = -1;
  for (int i = 0; i < n && start < 0; ++i)
    if (!on[static_cast<std::size_t>(i)]) start = i;
  if (start < 0) return 0;  // the whole circle inside the hand: no finger crosses it
  int runs = 0, len = 0;
  for (int k = 1; k <= n; ++k) {
    if (on[static_cast<std::size_t>((start + k) % n)]) {
      ++len;
    } else {
      if (len > 0 && len * step_len >= min_run) ++runs;
      len = 0;
    }
  }
  return runs;
}

cv::Mat normalised_crop(const cv::Mat& mask, const HandPose& pose, int size, int interpolation) {
  const double r = std::max(1.0, pose.radius);
  const double s = size / (6.4 * r);  // image px -> crop px
  // Rotation taking arm_dir to (0, 1).
  const double ang = std::atan2(pose.arm_dir.y, pose.arm_dir.x) - kPi / 2;
  const double ca = std::cos(-ang), sa = std::sin(-ang);
  // crop = s * R * (p - palm) + (size/2, size/2 + 0.9 r s)
  const double tx = size / 2.0, ty = size / 2.0 + 0.9 * r * s;
  cv::Matx23d m(s * ca, -s * sa, 0, s * sa, s * ca, 0);
  m(0, 2) = tx - (m(0, 0) * pose.palm.x + m(0, 1) * pose.palm.y);
  m(1, 2) = ty - (m(1, 0) * pose.palm.x + m(1, 1) * pose.palm.y);
  cv::Mat out;
  cv::warpAffine(mask, out, cv::Mat(m), cv::Size(size, size), interpolation, cv::BORDER_CONSTANT, cv::Scalar(0));
  return out;
}

}  // namespace gf::robust
