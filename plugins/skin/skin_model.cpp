#include "skin_model.hpp"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace gf {

std::string check_model(const SkinGaussian& g) {
  const auto& c = g.cov;
  if (std::abs(c[1] - c[2]) > 1e-9 * (std::abs(c[1]) + 1)) return "cov must be symmetric (cov[1] == cov[2])";
  const double det = c[0] * c[3] - c[1] * c[2];
  if (!(c[0] > 0 && det > 0)) return "cov must be positive definite";
  return {};
}

cv::Mat similarity_lut(const SkinGaussian& g) {
  const auto& c = g.cov;
  const double det = c[0] * c[3] - c[1] * c[2];
  const double i00 = c[3] / det, i01 = -c[1] / det, i11 = c[0] / det;  // C^-1
  cv::Mat lut(256, 256, CV_8UC1);
  for (int cb = 0; cb < 256; ++cb)
    for (int cr = 0; cr < 256; ++cr) {
      const double a = cb - g.mean[0], b = cr - g.mean[1];
      const double q = a * a * i00 + 2 * a * b * i01 + b * b * i11;
      lut.at<uchar>(cb, cr) = static_cast<uchar>(std::lround(255.0 * std::exp(-0.5 * q)));
    }
  return lut;
}

void similarity_map(const cv::Mat& bgr, const cv::Mat& lut, cv::Mat& out, cv::Mat* scratch) {
  cv::Mat local;
  cv::Mat& ycrcb = scratch ? *scratch : local;
  cv::cvtColor(bgr, ycrcb, cv::COLOR_BGR2YCrCb);  // channels: Y, Cr, Cb
  out.create(bgr.size(), CV_8UC1);
  for (int y = 0; y < bgr.rows; ++y) {
    const uchar* p = ycrcb.ptr<uchar>(y);
    uchar* o = out.ptr<uchar>(y);
    for (int x = 0; x < bgr.cols; ++x, p += 3) o[x] = lut.ptr<uchar>(p[2])[p[1]];
  }
}

void read_skin_table(const std::string& path, std::vector<cv::Vec3b>& skin, std::vector<cv::Vec3b>& other) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open the pixel table");
  std::string line;
  std::size_t lineno = 0;
  skin.clear();
  other.clear();
  while (std::getline(in, line)) {
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    if (lineno == 1) {
      if (line != "B,G,R,S")
        throw std::runtime_error(path + ":1: expected the header 'B,G,R,S' (the UCI skin table), got '" + line + "'");
      continue;
    }
    int v[4];
    std::stringstream ss(line);
    std::string f;
    int k = 0;
    bool ok = true;
    while (std::getline(ss, f, ',')) {
      if (k == 4) { ok = false; break; }
      try {
        std::size_t used = 0;
        v[k] = std::stoi(f, &used);
        ok = ok && used == f.size();
      } catch (...) {
        ok = false;
      }
      ++k;
    }
    if (!ok || k != 4 || v[0] < 0 || v[0] > 255 || v[1] < 0 || v[1] > 255 || v[2] < 0 || v[2] > 255 ||
        (v[3] != 1 && v[3] != 2))
      throw std::runtime_error(path + ":" + std::to_string(lineno) + ": expected B,G,R in 0..255 and S 1 or 2, got '" +
                               line + "'");
    (v[3] == 1 ? skin : other).push_back(cv::Vec3b(static_cast<uchar>(v[0]), static_cast<uchar>(v[1]), static_cast<uchar>(v[2])));
  }
  if (skin.size() < 3) throw std::runtime_error(path + ": fewer than 3 skin rows (S = 1)");
}

SkinFit fit_skin_table(const std::string& path) {
  std::vector<cv::Vec3b> skin, other;
  read_skin_table(path, skin, other);
  auto to_ycrcb = [](const std::vector<cv::Vec3b>& px) {
    cv::Mat m(static_cast<int>(px.size()), 1, CV_8UC3, const_cast<cv::Vec3b*>(px.data())), out;
    cv::cvtColor(m, out, cv::COLOR_BGR2YCrCb);
    return out;
  };
  cv::Mat s = to_ycrcb(skin);
  double mcb = 0, mcr = 0;
  for (int i = 0; i < s.rows; ++i) {
    mcb += s.at<cv::Vec3b>(i, 0)[2];
    mcr += s.at<cv::Vec3b>(i, 0)[1];
  }
  const double n = static_cast<double>(s.rows);
  mcb /= n;
  mcr /= n;
  double sbb = 0, sbr = 0, srr = 0;
  for (int i = 0; i < s.rows; ++i) {
    const double a = s.at<cv::Vec3b>(i, 0)[2] - mcb, b = s.at<cv::Vec3b>(i, 0)[1] - mcr;
    sbb += a * a;
    sbr += a * b;
    srr += b * b;
  }
  SkinFit fit;
  fit.model.mean = {mcb, mcr};
  fit.model.cov = {sbb / (n - 1), sbr / (n - 1), sbr / (n - 1), srr / (n - 1)};
  fit.skin = skin.size();
  fit.non_skin = other.size();
  const cv::Mat lut = similarity_lut(fit.model);
  auto rate = [&](const cv::Mat& px) {
    if (px.rows == 0) return 0.0;
    std::size_t on = 0;
    for (int i = 0; i < px.rows; ++i) on += lut.at<uchar>(px.at<cv::Vec3b>(i, 0)[2], px.at<cv::Vec3b>(i, 0)[1]) > 127;
    return static_cast<double>(on) / px.rows;
  };
  fit.tpr = rate(s);
  fit.fpr = other.empty() ? 0.0 : rate(to_ycrcb(other));
  return fit;
}

}  // namespace gf
