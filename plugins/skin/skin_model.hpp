#pragma once
// The YCbCr Gaussian skin model of pipeline P1: p(x) = exp(-1/2 (x - m)^T C^-1 (x - m)) on x = (Cb, Cr),
// tabulated as a 256 x 256 lookup table scaled to 0..255; and fitting m and C from labeled pixels. Shared by the
// SkinYCbCrOtsu node and `gestureflow fit-skin`.
#include <array>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace gf {

struct SkinGaussian {
  std::array<double, 2> mean{117.4361, 156.5599};                   // (Cb, Cr): the classic YCbCr skin model
  std::array<double, 4> cov{160.1301, 12.1430, 12.1430, 299.4574};  // row-major 2x2
};

/// Empty when the model is usable, else why not (not symmetric, not positive definite).
std::string check_model(const SkinGaussian& g);
/// lut.at<uchar>(cb, cr) = round(255 * p(cb, cr)).
cv::Mat similarity_lut(const SkinGaussian& g);
/// The similarity image of a BGR frame (CV_8UC1), through OpenCV's YCrCb conversion and the table.
void similarity_map(const cv::Mat& bgr, const cv::Mat& lut, cv::Mat& out, cv::Mat* ycrcb = nullptr);  // ycrcb: a scratch buffer kept between calls

struct SkinFit {
  SkinGaussian model;
  std::size_t skin = 0, non_skin = 0;
  double tpr = 0, fpr = 0;  ///< at similarity > 127, on the same table
};
/// Reads a UCI-style table (CSV with header B,G,R,S; S = 1 skin, 2 non-skin; CRLF or LF) into BGR pixels.
/// Throws std::runtime_error naming the file and line.
void read_skin_table(const std::string& path, std::vector<cv::Vec3b>& skin, std::vector<cv::Vec3b>& other);
/// Fits from a UCI-style table: CSV with header B,G,R,S (S = 1 skin, 2 non-skin), CRLF or LF.
/// Throws std::runtime_error naming the file and line.
SkinFit fit_skin_table(const std::string& path);

}  // namespace gf
