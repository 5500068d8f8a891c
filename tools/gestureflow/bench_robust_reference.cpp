// The robust pipeline's straight-line reference (bench_robust_reference.hpp): a module the bench loads, linking
// OpenCV's objdetect and libsvm, which the command does not.
#include "bench_robust_reference.hpp"

#include <libsvm/svm.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>

#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>

namespace gf::cli::bench {

namespace {

void quiet(const char*) {}

struct ModelFree {
  void operator()(svm_model* m) const { svm_free_and_destroy_model(&m); }
};

class Reference final : public RobustReference {
 public:
  // The classic YCbCr skin Gaussian, as P1's reference.
  explicit Reference(cv::CascadeClassifier cascade) : cascade_(std::move(cascade)), lut_(classic_skin_lut()) {}

  bool train(const std::vector<cv::Mat>& frames, std::string& error) override {
    std::vector<std::vector<float>> x;
    std::vector<double> y;
    std::vector<double> times;
    for (std::size_t i = 0; i < frames.size(); ++i) {
      std::vector<float> f;
      if (!features_of(frames[i], f, times)) continue;
      x.push_back(std::move(f));
      y.push_back(static_cast<double>(i % 6));
    }
    int classes = 0;
    for (int c = 0; c < 6; ++c) classes += std::find(y.begin(), y.end(), c) != y.end();
    if (classes < 2) {
      error = "the robust reference found a hand in " + std::to_string(x.size()) + " of " +
              std::to_string(frames.size()) + " frames, of fewer than two classes: nothing to train";
      return false;
    }
    // svm-scale's [-1, 1] per feature, from the training set.
    const std::size_t dim = x[0].size();
    lo_.assign(dim, 1e30f);
    hi_.assign(dim, -1e30f);
    for (const auto& f : x)
      for (std::size_t d = 0; d < dim; ++d) {
        lo_[d] = std::min(lo_[d], f[d]);
        hi_[d] = std::max(hi_[d], f[d]);
      }
    nodes_.assign(x.size(), {});
    std::vector<svm_node*> rows;
    for (std::size_t i = 0; i < x.size(); ++i) {
      scale(x[i], nodes_[i]);
      rows.push_back(nodes_[i].data());
    }
    svm_problem prob{};
    prob.l = static_cast<int>(x.size());
    prob.y = y.data();
    prob.x = rows.data();
    svm_parameter par{};
    par.svm_type = C_SVC;
    par.kernel_type = RBF;
    par.gamma = 1.0 / static_cast<double>(dim);
    par.C = 8;
    par.cache_size = 64;
    par.eps = 1e-3;
    par.shrinking = 1;
    par.probability = 1;
    svm_set_print_string_function(&quiet);
    if (const char* why = svm_check_parameter(&prob, &par)) {
      error = std::string("libsvm: ") + why;
      return false;
    }
    model_.reset(svm_train(&prob, &par));  // keeps pointers into nodes_ (kept with the model)
    probs_.assign(static_cast<std::size_t>(svm_get_nr_class(model_.get())), 0.0);
    return true;
  }

  RefResult run(const cv::Mat& bgr) override {
    RefResult r;
    std::vector<float> f;
    const bool found = features_of(bgr, f, r.stage_ms);
    auto t = Clock::now();
    if (found && model_) {
      std::vector<svm_node> n;
      scale(f, n);
      const double label = svm_predict_probability(model_.get(), n.data(), probs_.data());
      double best = 0;
      for (double p : probs_) best = std::max(best, p);
      r.fingers = best >= 0.3 ? static_cast<int>(label) : -1;
    }
    r.stage_ms.resize(stages().size() - 1, 0.0);  // a frame without a hand skipped the later stages
    r.stage_ms.push_back(ms_since(t));
    return r;
  }

 private:
  // The stages up to the features, each timed into `ms`; false when no hand was found (the later stages not run).
  bool features_of(const cv::Mat& bgr, std::vector<float>& out, std::vector<double>& ms) {
    auto t = Clock::now();
    // Faces, on a copy 240 px wide; none smaller than 15% of the image height.
    const double s = std::min(1.0, 240.0 / bgr.cols);
    cv::cvtColor(bgr, gray_, cv::COLOR_BGR2GRAY);
    cv::resize(gray_, small_, cv::Size(), s, s, cv::INTER_AREA);
    cv::equalizeHist(small_, small_);
    std::vector<cv::Rect> faces;
    const int min_px = std::max(12, static_cast<int>(0.15 * small_.rows));
    if (small_.rows >= min_px) cascade_.detectMultiScale(small_, faces, 1.15, 4, 0, cv::Size(min_px, min_px));
    ms.push_back(ms_since(t));
    // Skin: the Gaussian's similarity above half its peak; each face and the band below it (neck, collar) blanked.
    cv::cvtColor(bgr, ycrcb_, cv::COLOR_BGR2YCrCb);
    mask_.create(bgr.size(), CV_8UC1);
    for (int y = 0; y < bgr.rows; ++y) {
      const cv::Vec3b* p = ycrcb_.ptr<cv::Vec3b>(y);
      uchar* o = mask_.ptr<uchar>(y);
      for (int x = 0; x < bgr.cols; ++x) o[x] = lut_.at<uchar>(p[x][1], p[x][2]) > 127 ? 255 : 0;
    }
    for (const cv::Rect& f : faces) {
      const cv::Rect big(static_cast<int>(f.x / s), static_cast<int>(f.y / s), static_cast<int>(f.width / s),
                         static_cast<int>(f.height / s));
      const cv::Rect band(big.x - big.width / 4, big.y - big.height / 4, big.width * 3 / 2, big.height * 2);
      mask_(band & cv::Rect(0, 0, mask_.cols, mask_.rows)).setTo(0);
    }
    ms.push_back(ms_since(t));
    // The hand: the largest blob of at least 1% of the image, its palm from the distance transform, the forearm cut.
    const int n = cv::connectedComponentsWithStats(mask_, labels_, stats_, cents_, 8, CV_32S);
    int best = 0;
    for (int i = 1; i < n; ++i)
      if (stats_.at<int>(i, cv::CC_STAT_AREA) > (best ? stats_.at<int>(best, cv::CC_STAT_AREA) : 0)) best = i;
    if (!best || stats_.at<int>(best, cv::CC_STAT_AREA) < 0.01 * static_cast<double>(mask_.total())) {
      ms.push_back(ms_since(t));
      return false;
    }
    const cv::Rect box(stats_.at<int>(best, cv::CC_STAT_LEFT), stats_.at<int>(best, cv::CC_STAT_TOP),
                       stats_.at<int>(best, cv::CC_STAT_WIDTH), stats_.at<int>(best, cv::CC_STAT_HEIGHT));
    cv::compare(labels_(box), cv::Scalar(best), blob_, cv::CMP_EQ);
    cv::distanceTransform(blob_, dist_, cv::DIST_L2, 3);
    double radius = 0;
    cv::Point palm;
    cv::minMaxLoc(dist_, nullptr, &radius, nullptr, &palm);
    const int cut = std::min(blob_.rows, palm.y + static_cast<int>(1.5 * radius));
    blob_.rowRange(cut, blob_.rows).setTo(0);
    const cv::Rect hand = cv::boundingRect(blob_);
    ms.push_back(ms_since(t));
    if (hand.area() == 0) {
      ms.push_back(ms_since(t));
      return false;
    }
    // Features: HOG of the hand's silhouette scaled to 64 x 64 (16 px blocks, 8 px cells and stride, 9 bins).
    cv::resize(blob_(hand), crop_, cv::Size(64, 64), 0, 0, cv::INTER_AREA);
    hog_.compute(crop_, out);
    ms.push_back(ms_since(t));
    return true;
  }

  void scale(const std::vector<float>& f, std::vector<svm_node>& n) const {
    n.clear();
    for (std::size_t d = 0; d < f.size() && d < lo_.size(); ++d) {
      const double span = hi_[d] - lo_[d];
      const double v = span > 0 ? -1.0 + 2.0 * (f[d] - lo_[d]) / span : 0.0;
      if (v != 0) n.push_back({static_cast<int>(d) + 1, v});
    }
    n.push_back({-1, 0});
  }

  cv::CascadeClassifier cascade_;
  cv::HOGDescriptor hog_{cv::Size(64, 64), cv::Size(16, 16), cv::Size(8, 8), cv::Size(8, 8), 9};
  cv::Mat lut_, gray_, small_, ycrcb_, mask_, labels_, stats_, cents_, blob_, dist_, crop_;
  std::vector<float> lo_, hi_;
  std::vector<std::vector<svm_node>> nodes_;  // the training set, which libsvm's model points into
  std::unique_ptr<svm_model, ModelFree> model_;
  std::vector<double> probs_;
};

}  // namespace

}  // namespace gf::cli::bench

extern "C" gf::cli::bench::RobustReference* gf_bench_robust_reference(const char* cascade, char* error, int error_len) {
  std::vector<std::string> paths;
  if (cascade && *cascade)
    paths.emplace_back(cascade);
  else
    paths = {"/usr/share/opencv4/lbpcascades/lbpcascade_frontalface_improved.xml",
             "/usr/share/opencv4/haarcascades/haarcascade_frontalface_default.xml"};
  std::string tried;
  for (const std::string& p : paths) {
    cv::CascadeClassifier c;
    if (std::ifstream(p).good() && c.load(p) && !c.empty()) return new gf::cli::bench::Reference(std::move(c));
    tried += (tried.empty() ? "" : ", ") + p;
  }
  const std::string why = "no face cascade loads (tried " + tried + "): install Debian's opencv-data";
  if (error && error_len > 0) std::snprintf(error, static_cast<std::size_t>(error_len), "%s", why.c_str());
  return nullptr;
}
