// The compare figures against hand-computed examples.
#include <gtest/gtest.h>

#include <cmath>

#include <opencv2/imgproc.hpp>

#include "gf/metrics.hpp"
#include "gf/results.hpp"

using namespace gf::metrics;

namespace {
Prediction P(const char* t, const char* p) { return {t, p ? std::optional<std::string>(p) : std::nullopt}; }

// truth a: a a b (rejected)      truth b: b b a      truth c: c x (a label outside the classes)
std::vector<Prediction> example() {
  return {P("a", "a"), P("a", "a"), P("a", "b"), P("a", nullptr), P("b", "b"), P("b", "b"), P("b", "a"),
          P("c", "c"), P("c", "x")};
}
}  // namespace

TEST(Metrics, ConfusionHasARejectedColumnAndKeepsForeignLabels) {
  const Confusion c = make_confusion({"a", "b", "c"}, example());
  EXPECT_EQ(c.rows, (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_EQ(c.columns, (std::vector<std::string>{"a", "b", "c", "x"}));
  using Row = std::vector<std::size_t>;
  EXPECT_EQ(c.counts[0], (Row{2, 1, 0, 0, 1}));
  EXPECT_EQ(c.counts[1], (Row{1, 2, 0, 0, 0}));
  EXPECT_EQ(c.counts[2], (Row{0, 0, 1, 1, 0}));
  EXPECT_EQ(c.total(), 9u);
  EXPECT_EQ(c.correct(), 5u);
  EXPECT_EQ(c.rejected(), 1u);
  // A truth label missing from the class list becomes a row rather than being lost.
  const Confusion d = make_confusion({"a"}, {P("a", "a"), P("z", "a")});
  EXPECT_EQ(d.rows, (std::vector<std::string>{"a", "z"}));
  EXPECT_EQ(d.counts[1][0], 1u);
}

TEST(Metrics, PerClassPrecisionRecallF1AndMacroF1ByHand) {
  const auto s = class_scores(make_confusion({"a", "b", "c"}, example()));
  ASSERT_EQ(s.size(), 3u);
  // a: TP 2, predicted a 3 (2 + the b->a), support 4 -> P 2/3, R 1/2, F1 = 2*(2/3)(1/2)/(7/6) = 4/7
  EXPECT_EQ(s[0].support, 4u);
  EXPECT_EQ(s[0].predicted, 3u);
  EXPECT_DOUBLE_EQ(s[0].precision, 2.0 / 3);
  EXPECT_DOUBLE_EQ(s[0].recall, 0.5);
  EXPECT_NEAR(s[0].f1, 4.0 / 7, 1e-12);
  // b: TP 2, predicted 3, support 3 -> P = R = F1 = 2/3
  EXPECT_NEAR(s[1].f1, 2.0 / 3, 1e-12);
  // c: TP 1, predicted 1, support 2 -> P 1, R 1/2, F1 2/3
  EXPECT_DOUBLE_EQ(s[2].precision, 1.0);
  EXPECT_NEAR(s[2].f1, 2.0 / 3, 1e-12);
  EXPECT_NEAR(macro_f1(make_confusion({"a", "b", "c"}, example())), (4.0 / 7 + 2.0 / 3 + 2.0 / 3) / 3, 1e-12);
  // A class never predicted: precision 0/0 counts as 0, and so does its F1.
  const auto z = class_scores(make_confusion({"a", "b"}, {P("a", "a"), P("b", nullptr)}));
  EXPECT_EQ(z[1].precision, 0.0);
  EXPECT_EQ(z[1].f1, 0.0);
  // A class without frames does not count in macro-F1.
  EXPECT_DOUBLE_EQ(macro_f1(make_confusion({"a", "b", "unused"}, {P("a", "a"), P("b", "b")})), 1.0);
}

TEST(Metrics, QuantileInterpolatesLikeNumpy) {
  EXPECT_DOUBLE_EQ(quantile({1, 2, 3, 4}, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(quantile({4, 1, 3, 2}, 0.25), 1.75);
  EXPECT_DOUBLE_EQ(quantile({1, 2, 3, 4}, 1.0), 4);
  EXPECT_DOUBLE_EQ(quantile({7}, 0.9), 7);
  EXPECT_DOUBLE_EQ(quantile({}, 0.5), 0);
}

TEST(Metrics, BootstrapIntervalsOnAFixedSeed) {
  // Two frames, one right: resampled means are 0, 1/2, 1 with probabilities 1/4, 1/2, 1/4, so the 2.5% and
  // 97.5% points of many resamples are exactly 0 and 1.
  const std::vector<double> two{0, 1};
  auto mean_of = [](const std::vector<double>& x) {
    return [&x](const std::vector<std::size_t>& idx) {
      double s = 0;
      for (auto i : idx) s += x[i];
      return s / static_cast<double>(idx.size());
    };
  };
  const Interval t = bootstrap(2, mean_of(two), 2000, 7);
  EXPECT_EQ(t.lo, 0.0);
  EXPECT_EQ(t.hi, 1.0);
  // 100 frames, 80 right: the interval of the accuracy is close to the normal one, 0.8 -+ 1.96 * 0.04.
  std::vector<double> acc(100, 0.0);
  for (int i = 0; i < 80; ++i) acc[static_cast<std::size_t>(i)] = 1;
  const Interval a = bootstrap(100, mean_of(acc), 4000, 1);
  EXPECT_NEAR(a.lo, 0.8 - 1.96 * 0.04, 0.015);
  EXPECT_NEAR(a.hi, 0.8 + 1.96 * 0.04, 0.015);
  // The same seed gives the same interval; another seed almost surely not the same one.
  const Interval a2 = bootstrap(100, mean_of(acc), 4000, 1);
  EXPECT_EQ(a.lo, a2.lo);
  EXPECT_EQ(a.hi, a2.hi);
  // Macro-F1: a perfect classifier has [1, 1]; the interval holds the point estimate.
  std::vector<Prediction> perfect;
  for (int i = 0; i < 30; ++i) perfect.push_back(P(i % 3 == 0 ? "a" : i % 3 == 1 ? "b" : "c", i % 3 == 0 ? "a" : i % 3 == 1 ? "b" : "c"));
  const Interval pf = bootstrap_macro_f1({"a", "b", "c"}, perfect, 500, 3);
  EXPECT_EQ(pf.lo, 1.0);
  EXPECT_EQ(pf.hi, 1.0);
  std::vector<Prediction> ex;
  for (int k = 0; k < 10; ++k)
    for (auto& p : example()) ex.push_back(p);
  const double f = macro_f1(make_confusion({"a", "b", "c"}, ex));
  const Interval fi = bootstrap_macro_f1({"a", "b", "c"}, ex, 1000, 5);
  EXPECT_LT(fi.lo, f);
  EXPECT_GT(fi.hi, f);
  EXPECT_GT(fi.lo, 0.35);
  EXPECT_LT(fi.hi, 0.85);
}

TEST(Metrics, McNemarByHand) {
  // b = 10 frames only A got right, c = 2 only B; 5 both right, 3 both wrong.
  std::vector<bool> a, b;
  auto add = [&](int n, bool x, bool y) {
    for (int i = 0; i < n; ++i) a.push_back(x), b.push_back(y);
  };
  add(10, true, false);
  add(2, false, true);
  add(5, true, true);
  add(3, false, false);
  const McNemar m = mcnemar(a, b);
  EXPECT_EQ(m.frames, 20u);
  EXPECT_EQ(m.b, 10u);
  EXPECT_EQ(m.c, 2u);
  EXPECT_NEAR(m.statistic, 49.0 / 12, 1e-12);  // (|10 - 2| - 1)^2 / 12
  EXPECT_EQ(m.method, "exact");                 // b + c < 25
  EXPECT_NEAR(m.p_value, 2.0 * (1 + 12 + 66) / 4096, 1e-12);  // 2 P(X <= 2), X ~ Bin(12, 1/2)
  // b = 30, c = 10: chi-square, (20 - 1)^2 / 40 = 9.025, p = erfc(sqrt(9.025 / 2)) = 0.002663
  a.clear(), b.clear();
  add(30, true, false);
  add(10, false, true);
  const McNemar m2 = mcnemar(a, b);
  EXPECT_EQ(m2.method, "chi2");
  EXPECT_NEAR(m2.statistic, 9.025, 1e-12);
  EXPECT_NEAR(m2.p_value, 0.0026635, 1e-6);
  // No disagreement: statistic 0, p 1.
  const McNemar same = mcnemar({true, false}, {true, false});
  EXPECT_EQ(same.statistic, 0.0);
  EXPECT_EQ(same.p_value, 1.0);
}

TEST(Metrics, IouAndPixelPrecisionRecallByHand) {
  // Truth: a 10x10 square; prediction: the same square shifted right by 5 -> overlap 50, union 150.
  cv::Mat truth = cv::Mat::zeros(20, 20, CV_8UC1), pred = truth.clone();
  cv::rectangle(truth, cv::Rect(0, 0, 10, 10), 255, cv::FILLED);
  cv::rectangle(pred, cv::Rect(5, 0, 10, 10), 255, cv::FILLED);
  const auto s = gf::score_mask(pred, truth);
  EXPECT_DOUBLE_EQ(s.iou, 50.0 / 150);
  EXPECT_DOUBLE_EQ(s.precision, 0.5);
  EXPECT_DOUBLE_EQ(s.recall, 0.5);
  // Twice the square: all of the truth found, half of the prediction right.
  cv::Mat big = cv::Mat::zeros(20, 20, CV_8UC1);
  cv::rectangle(big, cv::Rect(0, 0, 20, 10), 255, cv::FILLED);
  const auto b = gf::score_mask(big, truth);
  EXPECT_DOUBLE_EQ(b.iou, 0.5);
  EXPECT_DOUBLE_EQ(b.precision, 0.5);
  EXPECT_DOUBLE_EQ(b.recall, 1.0);
}

TEST(Metrics, HistogramClampsIntoTheEndBins) {
  EXPECT_EQ(histogram({0, 0.5, 1.0, 1.5, 2.0, -3, 9}, 0, 2, 4), (std::vector<std::size_t>{2, 1, 1, 3}));
}
