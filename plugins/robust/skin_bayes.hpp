#pragma once
// The adaptive skin model of the robust pipeline (SkinAdaptive), shared by the node, its trainer and the tests.
//
// Prior: a Bayes log-likelihood ratio over chrominance, LLR(cb, cr) = log p(cb, cr | skin) - log p(cb, cr | not
// skin), from two 64 x 64 histograms (4 units a bin) of labeled pixels (fitted by the node's trainer on a table
// like ../shared/data/uci-skin; add-one smoothing, then a Gaussian of one bin), or, without a model, from the
// classic YCbCr Gaussian (mean/cov of SkinYCbCrOtsu's defaults) as LLR = 2 - d^2 / 2 (d: Mahalanobis distance).
//
// Person: a Gaussian (mu, Sigma) on (cb, cr) of the person in view (and a band of luma around theirs), fitted from sample pixels (a detected face's
// centre, or the core of the most confident skin region of the frame). Its term is LLR_p = (k^2 - d_p^2) / 2 with
// k = person_radius, and the score of a pixel is (1 - lambda) LLR + lambda LLR_p while a person model is held.
// Update rule (per frame, from S sample pixels): mu_f, Sigma_f of the samples; refused when S < min_samples or when
// mu_f lies farther than max_shift (Mahalanobis, under the prior's skin covariance) from the prior's skin mean, and
// from that mean moved by the frame's colour cast (cast_offset, when the node estimates one) — the bound that keeps
// it off a beige wall or a desk; Sigma_f's eigenvalues clamped to [min_var, the prior's];
// then mu <- (1 - rate) mu + rate mu_f, Sigma likewise (rate 1: this frame only). See docs/robust.md.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <yaml-cpp/yaml.h>

#include "binary_ops.hpp"

namespace gf::robust {

constexpr int kBins = 64;  ///< per chrominance axis
constexpr int kBinWidth = 256 / kBins;
/// Added to every bin of the skin histogram before its density is taken (the non-skin one gets 1): small, so that a
/// colour never counted as skin has a low ratio instead of one set by the two classes' sizes.
constexpr double kSkinPseudoCount = 0.01;

struct SkinHistogram {
  cv::Mat skin, other;  ///< CV_64FC1 kBins x kBins counts, row = cb bin, col = cr bin
  std::size_t n_skin = 0, n_other = 0;
};

/// Counts (cb, cr) of labeled BGR pixels.
SkinHistogram fit_histogram(const std::vector<cv::Vec3b>& skin, const std::vector<cv::Vec3b>& other);
void write_histogram(const std::string& path, const SkinHistogram& h, const YAML::Node& training);
/// Throws std::runtime_error naming the file and what is wrong.
SkinHistogram read_histogram(const std::string& path);

struct Gauss2 {
  cv::Vec2d mean{117.4361, 156.5599};
  cv::Matx22d cov{160.1301, 12.1430, 12.1430, 299.4574};
  double mahal2(double cb, double cr) const {  // inline: score_map's table calls it 16,384 times a hypothesis
    const double det = cov(0, 0) * cov(1, 1) - cov(0, 1) * cov(1, 0);
    const double a = cb - mean[0], b = cr - mean[1];
    return (a * a * cov(1, 1) - 2 * a * b * cov(0, 1) + b * b * cov(0, 0)) / det;
  }
};

/// The prior: LLR per (cb, cr) byte pair, CV_32FC1 256 x 256, and the skin distribution's mean/cov (the bound of
/// the person model).
struct SkinPrior {
  cv::Mat llr;
  Gauss2 skin;
  static SkinPrior from_histogram(const SkinHistogram& h);
  static SkinPrior classic();
};

struct AdaptParams {
  double lambda = 0.6;        ///< weight of the person term
  double person_radius = 3;   ///< k: the person term is 0 at this Mahalanobis distance
  double rate = 1;            ///< EMA rate of the update (1: this frame only)
  double max_shift = 3.0;     ///< bound on the person mean's distance from the prior's skin mean
  double min_var = 4;         ///< smallest variance of the person model (units^2)
  int min_samples = 150;
  double luma_band = 3;       ///< person model: pixels outside luma mean +- (luma_band sd + 20) are not skin (0 = off)
  /// The frame's estimated colour cast as an offset of the prior's skin mean in (cb, cr): samples within max_shift of
  /// the prior's mean or of the mean moved by this offset are taken (0, 0: no cast, the plain bound).
  cv::Vec2d cast{0, 0};
  /// score_map reads the prior at (cb, cr) - shift (rounded to whole units, clamped to the table): the prior's skin
  /// as a colour cast moves it (SkinAdaptive's cast hypothesis; 0, 0: the prior as fitted).
  cv::Vec2d shift{0, 0};
};

/// The frame's colour cast as the move it gives the prior's skin mean `skin` (cb, cr): grey world on the pixels of
/// `bgr` whose `score` byte is under `low` (not skin). Their mean colour is the light's; the skin mean at luma 128 gets
/// those channel gains relative to green (each within [0.6, 1.6]) and the offset is where it lands minus `skin`.
/// (0, 0) when under 5% of the pixels are not skin or they are nearly black. `bgr` CV_8UC3 and `score` CV_8UC1 of one
/// size.
cv::Vec2d cast_offset(const cv::Mat& bgr, const cv::Mat& score, int low, const cv::Vec2d& skin);

class PersonModel {
 public:
  /// Offers this frame's samples (cb, cr pairs); returns false (and changes nothing) when the rule refuses them.
  bool update(const std::vector<cv::Vec3d>& samples, const SkinPrior& prior, const AdaptParams& p, std::string* why);
  bool held() const { return held_; }
  const Gauss2& gauss() const { return g_; }
  double luma_mean() const { return y_mean_; }
  double luma_sd() const { return y_sd_; }
  void reset() { held_ = false; }

 private:
  Gauss2 g_;
  double y_mean_ = 128, y_sd_ = 255;
  bool held_ = false;
};

/// Buffers a caller keeps between frames (SkinAdaptive does) so score_map and hysteresis_mask allocate nothing once
/// warm; either works without one (nullptr: buffers of its own).
struct SkinScratch {
  cv::Mat lut, weak, opened;
  RunComponents runs;        ///< hysteresis_mask's components of the weak pixels
  std::vector<uchar> keep;  ///< per component: it holds a strong pixel
};

/// Score image (CV_8UC1): 128 + 16 * score, clamped to 0..255 (so 128 = even odds, one unit = 1/16 nat), through a
/// table at 2 (Cb, Cr) units a step. Pixels with luma under `min_luma` (or outside the person's luma band) score 0.
/// `ycrcb` is OpenCV's YCrCb of the frame.
/// `cells` (from table_cells of the same `ycrcb`): only the table entries its pixels read are computed, the same
/// scores from a fraction of the work when one frame is scored under several models (SkinAdaptive's colour
/// hypotheses).
void score_map(const cv::Mat& ycrcb, const SkinPrior& prior, const PersonModel* person, const AdaptParams& p,
               int min_luma, cv::Mat& out, SkinScratch* scratch = nullptr,
               const std::vector<std::uint16_t>* cells = nullptr);
/// The table entries score_map reads for `ycrcb`'s pixels ((cb >> 1) * 128 + (cr >> 1)), ascending.
void table_cells(const cv::Mat& ycrcb, std::vector<std::uint16_t>& cells);
/// std::lround(128 + 16 * s) clamped to 0..255, without a call to libm: score_map makes a 128 x 128 table of these for
/// every colour hypothesis. The same as lround for |x| < 1e9 (a double's fraction x - trunc(x) is exact, and halves
/// round away from zero as lround rounds them); NaN gives 0, as lround's LONG_MIN did; beyond 1e9 (scores are a few
/// tens of nats, never there) the end of the sign's side, where lround's value cast to int wrapped.
inline int score_byte(double s) {
  const double x = 128 + 16 * s;
  if (!(x > -1e9 && x < 1e9)) return x > 0 ? 255 : 0;
  long long t = static_cast<long long>(x);  // toward zero
  const double f = x - static_cast<double>(t);
  if (f >= 0.5) ++t;
  else if (f <= -0.5) --t;
  return static_cast<int>(std::clamp<long long>(t, 0, 255));
}

/// Hysteresis: pixels >= low that are 8-connected to a pixel >= high; then a 3x3 open and a 5x5 close. The
/// components are runs (RunComponents), where cv::connectedComponents labelled every pixel: the same mask, 2.4x
/// faster at 320 x 240.
void hysteresis_mask(const cv::Mat& score, int low, int high, cv::Mat& mask, SkinScratch* scratch = nullptr);

/// (cb, cr, y) of the pixels of `ycrcb` where `where` is set, at most `max_n` of them spread evenly.
std::vector<cv::Vec3d> sample_chroma(const cv::Mat& ycrcb, const cv::Mat& where, std::size_t max_n = 4000);

}  // namespace gf::robust
