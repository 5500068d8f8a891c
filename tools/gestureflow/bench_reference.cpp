#include "bench_reference.hpp"

#include <chrono>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace gf::cli::bench {

P1Reference::P1Reference() : lut_(classic_skin_lut()) {}

RefResult P1Reference::run(const cv::Mat& bgr) {
  RefResult r;
  auto t = Clock::now();
  cv::cvtColor(bgr, ycrcb_, cv::COLOR_BGR2YCrCb);
  sim_.create(bgr.size(), CV_8UC1);
  for (int y = 0; y < bgr.rows; ++y) {
    const cv::Vec3b* p = ycrcb_.ptr<cv::Vec3b>(y);
    uchar* o = sim_.ptr<uchar>(y);
    for (int x = 0; x < bgr.cols; ++x) o[x] = lut_.at<uchar>(p[x][1], p[x][2]);
  }
  r.stage_ms.push_back(ms_since(t));
  cv::threshold(sim_, mask_, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);
  r.stage_ms.push_back(ms_since(t));

  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask_, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  const double min_area = 0.02 * static_cast<double>(mask_.total());
  int best = -1;
  double best_area = 0;
  for (std::size_t i = 0; i < contours.size(); ++i) {
    const double area = cv::contourArea(contours[i]);
    if (area < min_area) continue;
    const cv::Rect box = cv::boundingRect(contours[i]);
    const double k = static_cast<double>(box.height) / box.width;
    if (k < 0.7 || k > 3.0) continue;
    if (area > best_area) {
      best_area = area;
      best = static_cast<int>(i);
    }
  }
  r.stage_ms.push_back(ms_since(t));
  if (best < 0) {
    r.stage_ms.push_back(ms_since(t));
    return r;
  }

  const std::vector<cv::Point>& c = contours[static_cast<std::size_t>(best)];
  const cv::Moments m = cv::moments(c);
  double hu[7];
  cv::HuMoments(m, hu);
  const cv::Point2d centroid(m.m10 / m.m00, m.m01 / m.m00);
  const cv::Rect box = cv::boundingRect(c);
  const double diag = std::hypot(box.width, box.height);
  std::vector<int> hull;
  cv::convexHull(c, hull, false, false);
  const int n = static_cast<int>(c.size());
  const int k = std::max(3, static_cast<int>(std::lround(0.05 * n)));
  std::vector<cv::Point> tips;
  for (int i : hull) {
    const cv::Point p = c[static_cast<std::size_t>(i)];
    const cv::Point a = c[static_cast<std::size_t>((i - k + n) % n)] - p, b = c[static_cast<std::size_t>((i + k) % n)] - p;
    const double na = std::hypot(a.x, a.y), nb = std::hypot(b.x, b.y);
    if (na == 0 || nb == 0 || (a.x * b.x + a.y * b.y) / (na * nb) < 0.5) continue;  // angle above 60 degrees
    if (p.y > centroid.y + 0.15 * box.height) continue;                            // the wrist side
    if (p.x <= 0 || p.y <= 0 || p.x >= bgr.cols - 1 || p.y >= bgr.rows - 1) continue;
    bool near = false;
    for (const cv::Point& q : tips) near = near || cv::norm(q - p) < 0.04 * diag;
    if (!near) tips.push_back(p);
  }
  r.fingers = static_cast<int>(std::min<std::size_t>(tips.size(), 5));
  r.stage_ms.push_back(ms_since(t));
  r.hu1 = hu[0];
  return r;
}

RefResult P2Reference::run(const cv::Mat& bgr) {
  RefResult r;
  auto t = Clock::now();
  cv::split(bgr, ch_);  // B, G, R
  cv::Mat rg = ch_[2] > ch_[1], gb = ch_[1] > ch_[0];
  cv::bitwise_and(rg, gb, rule_);
  cv::cvtColor(bgr, hsv_, cv::COLOR_BGR2HSV);  // H in 0..179 (2 degrees a step)
  // H in (2°, 28°): OpenCV's H in [2, 13]; S in (50, 200): [51, 199]; any V.
  cv::inRange(hsv_, cv::Scalar(2, 51, 0), cv::Scalar(13, 199, 255), hue_);
  cv::bitwise_and(rule_, hue_, mask_);
  r.stage_ms.push_back(ms_since(t));
  cv::medianBlur(mask_, med_, 5);
  r.stage_ms.push_back(ms_since(t));

  const int n = cv::connectedComponentsWithStats(med_, labels_, stats_, cents_, 8, CV_32S);
  int best = 0;
  for (int i = 1; i < n; ++i)
    if (stats_.at<int>(i, cv::CC_STAT_AREA) >= 0.06 * static_cast<double>(med_.total()) &&
        (!best || stats_.at<int>(i, cv::CC_STAT_AREA) > stats_.at<int>(best, cv::CC_STAT_AREA)))
      best = i;
  if (!best) {
    r.stage_ms.push_back(ms_since(t));
    r.stage_ms.push_back(ms_since(t));
    return r;
  }
  cv::compare(labels_, cv::Scalar(best), hand_, cv::CMP_EQ);
  if (kernel_.empty()) kernel_ = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(5, 5));
  cv::dilate(hand_, hand_, kernel_);
  cv::erode(hand_, hand_, kernel_);
  const cv::Rect box = cv::boundingRect(hand_);
  const cv::Rect rect = (box - cv::Point(5, 5) + cv::Size(10, 10)) & cv::Rect(0, 0, bgr.cols, bgr.rows);
  const cv::Point2d centroid(cents_.at<double>(best, 0), cents_.at<double>(best, 1));
  r.stage_ms.push_back(ms_since(t));

  const int band = std::max(1, static_cast<int>(std::lround(rect.height * 7.0 / 24.0)));
  std::vector<int> rows_reaching(64, 0);
  for (int y = rect.y; y < rect.y + band; ++y) {
    const uchar* row = hand_.ptr<uchar>(y);
    int count = 0;
    for (int x = rect.x + 1; x < rect.x + rect.width; ++x)
      if (row[x] && !row[x - 1]) ++count;
    for (int c = 1; c <= std::min(count, 63); ++c) ++rows_reaching[static_cast<std::size_t>(c)];
  }
  int fingers = 0;
  for (int c = 1; c < 64; ++c)
    if (rows_reaching[static_cast<std::size_t>(c)] >= 3) fingers = c;
  const cv::Point2d centre(rect.x + rect.width / 2.0, rect.y + rect.height / 2.0);
  if (fingers >= 5 && cv::norm(centre - centroid) >= 16) fingers = -1;
  r.fingers = fingers >= 1 ? std::min(fingers, 5) : -1;
  r.stage_ms.push_back(ms_since(t));
  return r;
}

}  // namespace gf::cli::bench
