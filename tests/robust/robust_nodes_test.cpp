// The robust plugin's parts on drawn and rendered inputs with known answers: the skin model and its update rule,
// the hand geometry (palm, arm, wrist cut, finger runs), the hand choice, the shape features' invariance, the
// smoother, the face detector, and the synthetic extras.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>

#include <opencv2/imgproc.hpp>

#include "faces.hpp"
#include "gf/image_pool.hpp"
#include "gf/results.hpp"
#include "node_runner.hpp"
#include "hand_geometry.hpp"
#include "hand_renderer.hpp"
#include "hand_select.hpp"
#include "hand_shape_features_node.hpp"
#include "image_counter.hpp"
#include "io_env.hpp"
#include "skin_bayes.hpp"

using namespace gf;
using namespace gf::robust;
using gf::testing::NodeRunner;

namespace {

constexpr double kPi = 3.14159265358979323846;

std::vector<cv::Vec3b> fill(cv::Vec3b c, int n, int jitter, cv::RNG& rng) {
  std::vector<cv::Vec3b> v;
  for (int i = 0; i < n; ++i) {
    cv::Vec3b p;
    for (int k = 0; k < 3; ++k) p[k] = cv::saturate_cast<uchar>(c[k] + rng.uniform(-jitter, jitter + 1));
    v.push_back(p);
  }
  return v;
}

double chroma_llr(const SkinPrior& p, cv::Vec3b bgr) {
  cv::Mat m(1, 1, CV_8UC3, cv::Scalar(bgr[0], bgr[1], bgr[2])), y;
  cv::cvtColor(m, y, cv::COLOR_BGR2YCrCb);
  return p.llr.at<float>(y.at<cv::Vec3b>(0, 0)[2], y.at<cv::Vec3b>(0, 0)[1]);
}

// A drawn hand: a palm disk of radius r at c, `fingers` rectangles fanned above it, a forearm to the bottom border.
cv::Mat drawn_hand(cv::Size size, cv::Point c, int r, int fingers, bool forearm = true, double rot_deg = 0) {
  cv::Mat m = cv::Mat::zeros(size, CV_8UC1);
  cv::circle(m, c, r, cv::Scalar(255), cv::FILLED);
  for (int f = 0; f < fingers; ++f) {
    const double a = (rot_deg + (f - (fingers - 1) / 2.0) * 25.0) * kPi / 180.0;  // from up
    const cv::Point2d d(std::sin(a), -std::cos(a));
    cv::line(m, c, c + cv::Point(static_cast<int>(d.x * 2.8 * r), static_cast<int>(d.y * 2.8 * r)), cv::Scalar(255),
             std::max(2, r / 3));
  }
  if (forearm) {
    const double a = rot_deg * kPi / 180.0;
    const cv::Point2d down(-std::sin(a), std::cos(a));
    cv::line(m, c, c + cv::Point(static_cast<int>(down.x * 10 * r), static_cast<int>(down.y * 10 * r)), cv::Scalar(255),
             static_cast<int>(1.6 * r));
  }
  return m;
}

bool have_cascade() {
  for (auto& p : default_cascade_paths())
    if (std::filesystem::exists(p)) return true;
  return false;
}

}  // namespace

TEST(SkinBayes, HistogramRatioSeparatesSkinFromBackgroundAndRoundTrips) {
  cv::RNG rng(3);
  auto skin = fill({120, 150, 200}, 2000, 10, rng);  // BGR skin-like
  auto other = fill({200, 120, 60}, 2000, 20, rng);  // blue
  auto more = fill({60, 160, 60}, 2000, 20, rng);    // green
  other.insert(other.end(), more.begin(), more.end());
  const SkinHistogram h = fit_histogram(skin, other);
  EXPECT_EQ(h.n_skin, 2000u);
  EXPECT_EQ(h.n_other, 4000u);
  EXPECT_DOUBLE_EQ(cv::sum(h.skin)[0], 2000);
  const SkinPrior p = SkinPrior::from_histogram(h);
  EXPECT_GT(chroma_llr(p, {120, 150, 200}), 3);
  EXPECT_LT(chroma_llr(p, {200, 120, 60}), -3);
  EXPECT_LT(chroma_llr(p, {60, 160, 60}), -3);
  // The skin moments: the mean is the skin pixels' (Cb, Cr).
  cv::Mat one(1, 1, CV_8UC3, cv::Scalar(120, 150, 200)), y;
  cv::cvtColor(one, y, cv::COLOR_BGR2YCrCb);
  EXPECT_NEAR(p.skin.mean[0], y.at<cv::Vec3b>(0, 0)[2], 3);
  EXPECT_NEAR(p.skin.mean[1], y.at<cv::Vec3b>(0, 0)[1], 3);

  test::TempDir dir("robust_hist");
  YAML::Node t;
  t["table"] = "drawn";
  write_histogram(dir.str("h.model"), h, t);
  const SkinHistogram back = read_histogram(dir.str("h.model"));
  EXPECT_EQ(cv::norm(back.skin, h.skin, cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(back.other, h.other, cv::NORM_INF), 0);
  EXPECT_FALSE(std::filesystem::exists(dir.str("h.model.tmp")));
}

// A colour that neither histogram counted is not skin, even where the non-skin pixels outnumber the skin ones (UCI's
// table: 194,198 against 50,859). With the same add-one count on both sides it scored log((n_other + B) / (n_skin +
// B)) > 0, likelier skin than not, and magenta clutter passed as skin.
TEST(SkinBayes, AColourNeverCountedIsNotSkin) {
  cv::RNG rng(5);
  auto skin = fill({120, 150, 200}, 2000, 10, rng);
  auto other = fill({200, 120, 60}, 8000, 20, rng);  // four times the skin pixels
  auto more = fill({60, 160, 60}, 8000, 20, rng);
  other.insert(other.end(), more.begin(), more.end());
  const SkinPrior p = SkinPrior::from_histogram(fit_histogram(skin, other));
  EXPECT_GT(chroma_llr(p, {120, 150, 200}), 3);
  for (cv::Vec3b unseen : {cv::Vec3b(255, 0, 255), cv::Vec3b(200, 50, 150), cv::Vec3b(220, 80, 120), cv::Vec3b(0, 0, 255)})
    EXPECT_LT(chroma_llr(p, unseen), -2) << unseen;  // below the hysteresis' low threshold (-0.5) by far
}

TEST(SkinBayes, ModelFileErrorsNameTheFileAndField) {
  test::TempDir dir("robust_hist_bad");
  auto expect_error = [&](const std::string& text, const std::string& want) {
    test::write_bytes(dir.str("m.model"), text);
    try {
      read_histogram(dir.str("m.model"));
      ADD_FAILURE() << "no error for: " << text;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(dir.str("m.model")), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(want), std::string::npos) << e.what();
    }
  };
  expect_error("kind: skin_gaussian\n", "not a skin histogram model");
  expect_error("kind: skin_histogram\nbins: 32\n", "field 'bins'");
  expect_error("kind: skin_histogram\nbins: 64\nskin: [1, 2]\n", "field 'skin': expected 64 rows");
  expect_error("{{{", "not a skin histogram model");
}

TEST(SkinBayes, PersonUpdateFollowsTheRuleAndItsBounds) {
  const SkinPrior prior = SkinPrior::classic();
  AdaptParams ap;
  PersonModel m;
  std::string why;
  // Too few samples: refused, nothing held.
  std::vector<cv::Vec3d> few(20, cv::Vec3d(117, 156, 120));
  EXPECT_FALSE(m.update(few, prior, ap, &why));
  EXPECT_NE(why.find("min_samples"), std::string::npos);
  EXPECT_FALSE(m.held());
  // Samples far from the prior's skin (a blue wall): refused by max_shift.
  std::vector<cv::Vec3d> blue(500, cv::Vec3d(170, 100, 120));
  EXPECT_FALSE(m.update(blue, prior, ap, &why));
  EXPECT_NE(why.find("max_shift"), std::string::npos);
  // Good samples: held, mean = theirs, variances clamped to at least min_var.
  std::vector<cv::Vec3d> good;
  for (int i = 0; i < 400; ++i) good.emplace_back(112 + (i % 2), 160, 100 + (i % 5));
  ASSERT_TRUE(m.update(good, prior, ap, &why)) << why;
  EXPECT_NEAR(m.gauss().mean[0], 112.5, 1e-9);
  EXPECT_NEAR(m.gauss().mean[1], 160, 1e-9);
  EXPECT_GE(m.gauss().cov(0, 0), ap.min_var - 1e-9);
  EXPECT_GE(m.gauss().cov(1, 1), ap.min_var - 1e-9);
  EXPECT_NEAR(m.luma_mean(), 102, 1e-9);
  // rate < 1: a running mean.
  ap.rate = 0.25;
  std::vector<cv::Vec3d> moved(400, cv::Vec3d(120.5, 160, 102));
  ASSERT_TRUE(m.update(moved, prior, ap, &why));
  EXPECT_NEAR(m.gauss().mean[0], 0.75 * 112.5 + 0.25 * 120.5, 1e-9);
}

// Grey world on the pixels that are not skin: a warm light (blue x 0.75, red x 1.17) on a background of mixed colours
// moves the bound's centre as it moves a skin colour, and samples of skin under that light, past max_shift from the
// prior's mean, are taken with the cast and refused without it. No light: no cast.
TEST(SkinBayes, AColourCastFromTheBackgroundMovesTheBoundWithTheLight) {
  const SkinPrior prior = SkinPrior::classic();
  cv::RNG rng(7);
  cv::Mat bg(120, 160, CV_8UC3);
  rng.fill(bg, cv::RNG::UNIFORM, cv::Scalar(40, 40, 40), cv::Scalar(216, 216, 216));
  const cv::Mat score(bg.size(), CV_8UC1, cv::Scalar(0));  // every pixel below `low`: not skin
  const cv::Vec2d none = cast_offset(bg, score, 100, prior.skin.mean);
  EXPECT_LT(std::hypot(none[0], none[1]), 1.5) << none;
  cv::Mat warm;
  cv::multiply(bg, cv::Scalar(0.75, 1.0, 1.17), warm);
  const cv::Vec2d cast = cast_offset(warm, score, 100, prior.skin.mean);
  // The same light on a skin colour (OpenCV's conversions, at the prior's mean chroma and luma 128).
  auto chroma = [](const cv::Mat& px) {
    cv::Mat y;
    cv::cvtColor(px, y, cv::COLOR_BGR2YCrCb);
    return cv::Vec2d(y.at<cv::Vec3f>(0, 0)[2] * 255, y.at<cv::Vec3f>(0, 0)[1] * 255);
  };
  cv::Mat ycc(1, 1, CV_32FC3, cv::Scalar(128 / 255.0, prior.skin.mean[1] / 255.0, prior.skin.mean[0] / 255.0)), skin;
  cv::cvtColor(ycc, skin, cv::COLOR_YCrCb2BGR);
  cv::Mat lit;
  cv::multiply(skin, cv::Scalar(0.75, 1.0, 1.17), lit);
  const cv::Vec2d moved = chroma(lit) - chroma(skin);
  EXPECT_LT(moved[0], -8);  // bluer light out, redder in
  EXPECT_GT(moved[1], 8);
  EXPECT_LT(std::hypot(cast[0] - moved[0], cast[1] - moved[1]), 0.2 * std::hypot(moved[0], moved[1])) << cast << " vs " << moved;
  // Skin under the light: past the plain bound, within the cast one.
  const cv::Vec2d lit_mean = prior.skin.mean + moved;
  std::vector<cv::Vec3d> samples;
  for (int i = 0; i < 400; ++i) samples.emplace_back(lit_mean[0] + (i % 3) - 1, lit_mean[1] + (i % 5) - 2, 128);
  AdaptParams ap;
  ap.max_shift = 1.5;  // the classic prior's skin is wider than the fitted one's: this light moves it by 1.8
  ASSERT_GT(std::sqrt(prior.skin.mahal2(lit_mean[0], lit_mean[1])), ap.max_shift);
  PersonModel m;
  std::string why;
  EXPECT_FALSE(m.update(samples, prior, ap, &why));
  EXPECT_NE(why.find("max_shift"), std::string::npos);
  ap.cast = cast;
  EXPECT_TRUE(m.update(samples, prior, ap, &why)) << why;
  // A wall far from any skin stays refused whatever the cast.
  std::vector<cv::Vec3d> blue(500, cv::Vec3d(170, 100, 120));
  EXPECT_FALSE(m.update(blue, prior, ap, &why));
  // Mostly skin (under 5% not skin), or black: no cast.
  const cv::Mat skin_score(bg.size(), CV_8UC1, cv::Scalar(255));
  EXPECT_EQ(cast_offset(warm, skin_score, 100, prior.skin.mean), cv::Vec2d(0, 0));
  EXPECT_EQ(cast_offset(cv::Mat::zeros(bg.size(), CV_8UC3), score, 100, prior.skin.mean), cv::Vec2d(0, 0));
}

TEST(SkinBayes, AShiftReadsThePriorWhereTheCastWouldHaveMovedTheColour) {
  // With shift (6, -10) a pixel (cb, cr) scores what the unmoved prior gives (cb - 6, cr + 10); even shifts keep the
  // table's 2-unit cells, so the two score images are equal byte for byte.
  const SkinPrior prior = SkinPrior::classic();
  cv::RNG rng(3);
  cv::Mat ycrcb(60, 80, CV_8UC3);
  rng.fill(ycrcb, cv::RNG::UNIFORM, cv::Scalar(60, 30, 30), cv::Scalar(230, 225, 225));
  cv::Mat moved = ycrcb.clone();
  for (int y = 0; y < moved.rows; ++y)
    for (int x = 0; x < moved.cols; ++x) {
      cv::Vec3b& v = moved.at<cv::Vec3b>(y, x);  // Y, Cr, Cb
      v[1] = static_cast<uchar>(v[1] + 10);
      v[2] = static_cast<uchar>(v[2] - 6);
    }
  AdaptParams plain, shifted;
  shifted.shift = {6, -10};
  cv::Mat a, b;
  score_map(ycrcb, prior, nullptr, shifted, 0, a);
  score_map(moved, prior, nullptr, plain, 0, b);
  EXPECT_EQ(cv::countNonZero(a != b), 0);
  EXPECT_GT(cv::countNonZero(a != [&] {
              cv::Mat c;
              score_map(ycrcb, prior, nullptr, plain, 0, c);
              return c;
            }()), ycrcb.total() / 4);  // and the shift does move the scores
  // Far beyond the table, the edge cell is read (no read outside the 256 x 256 prior).
  shifted.shift = {-400, 400};
  score_map(ycrcb, prior, nullptr, shifted, 0, a);
  EXPECT_EQ(a.size(), ycrcb.size());
}

TEST(SkinBayes, HysteresisKeepsWeakSkinJoinedToStrongSkin) {
  cv::Mat score(120, 160, CV_8UC1, cv::Scalar(0));
  cv::rectangle(score, cv::Rect(10, 10, 40, 40), cv::Scalar(100), cv::FILLED);  // weak, joined to strong
  cv::rectangle(score, cv::Rect(30, 30, 10, 10), cv::Scalar(200), cv::FILLED);  // strong
  cv::rectangle(score, cv::Rect(100, 40, 30, 30), cv::Scalar(100), cv::FILLED);  // weak only
  cv::Mat mask;
  hysteresis_mask(score, 90, 180, mask);
  EXPECT_EQ(mask.at<uchar>(15, 15), 255);
  EXPECT_EQ(mask.at<uchar>(35, 35), 255);
  EXPECT_EQ(mask.at<uchar>(55, 115), 0);
  // Against a plain reference: the weak blob that holds a strong pixel.
  cv::Mat ref = cv::Mat::zeros(score.size(), CV_8UC1);
  cv::rectangle(ref, cv::Rect(10, 10, 40, 40), cv::Scalar(255), cv::FILLED);
  EXPECT_LE(cv::countNonZero(mask != ref), 4);  // the open/close round the square's four corner pixels
}

TEST(SkinBayes, HysteresisIsTheLabellingOfEveryPixelOnRandomScores) {
  // The former implementation, plainly: cv::connectedComponents over the weak pixels, a component kept when it holds
  // a strong pixel, then the same open and close.
  auto reference = [](const cv::Mat& score, int low, int high) {
    cv::Mat weak = score >= low, labels;
    const int n = cv::connectedComponents(weak, labels, 8, CV_32S);
    std::vector<uchar> keep(static_cast<std::size_t>(n), 0);
    for (int y = 0; y < score.rows; ++y)
      for (int x = 0; x < score.cols; ++x)
        if (score.at<uchar>(y, x) >= high) keep[static_cast<std::size_t>(labels.at<int>(y, x))] = 1;
    keep[0] = 0;
    cv::Mat mask(score.size(), CV_8UC1);
    for (int y = 0; y < score.rows; ++y)
      for (int x = 0; x < score.cols; ++x) mask.at<uchar>(y, x) = keep[static_cast<std::size_t>(labels.at<int>(y, x))] ? 255 : 0;
    cv::morphologyEx(mask, mask, cv::MORPH_OPEN, cv::getStructuringElement(cv::MORPH_ELLIPSE, {3, 3}));
    cv::morphologyEx(mask, mask, cv::MORPH_CLOSE, cv::getStructuringElement(cv::MORPH_ELLIPSE, {5, 5}));
    return mask;
  };
  cv::RNG rng(17);
  SkinScratch scratch;  // kept between calls, as SkinAdaptive keeps it
  int cases = 0, kept_some = 0;
  for (cv::Size sz : {cv::Size(1, 1), cv::Size(7, 3), cv::Size(64, 5), cv::Size(65, 40), cv::Size(160, 120), cv::Size(320, 240)})
    for (int k = 0; k < 6; ++k) {
      // Smoothed noise (blobs of every size, touching diagonally too) plus salt.
      cv::Mat noise(sz, CV_32F), score;
      rng.fill(noise, cv::RNG::UNIFORM, 0, 255);
      if (k % 2) cv::GaussianBlur(noise, noise, {0, 0}, 1 + k);
      cv::normalize(noise, noise, 0, 255, cv::NORM_MINMAX);
      noise.convertTo(score, CV_8U);
      for (int i = 0; i < sz.area() / 50; ++i) score.at<uchar>(rng.uniform(0, sz.height), rng.uniform(0, sz.width)) = 255;
      const int low = rng.uniform(60, 160), high = low + rng.uniform(0, 80);
      cv::Mat got;
      hysteresis_mask(score, low, high, got, k % 3 ? &scratch : nullptr);
      const cv::Mat want = reference(score, low, high);
      ASSERT_EQ(got.size(), want.size());
      EXPECT_EQ(cv::countNonZero(got != want), 0) << sz << " k " << k << " low " << low << " high " << high;
      kept_some += cv::countNonZero(want) > 0;
      ++cases;
    }
  // Scores at the thresholds' edges only (low - 1, low, high - 1, high) in small blocks that touch at corners too.
  for (int k = 0; k < 12; ++k) {
    const cv::Size sz(33 + 40 * k, 17 + 10 * k);
    const int low = 100, high = k % 4 ? 150 : 100;  // high == low too
    const uchar levels[4] = {uchar(low - 1), uchar(low), uchar(high - 1), uchar(high)};
    cv::Mat score(sz, CV_8UC1, cv::Scalar(0));
    for (int i = 0; i < sz.area() / 6; ++i)
      cv::rectangle(score, cv::Rect(rng.uniform(0, sz.width), rng.uniform(0, sz.height), rng.uniform(1, 4), rng.uniform(1, 4)),
                    cv::Scalar(levels[rng.uniform(0, 4)]), cv::FILLED);
    cv::Mat got;
    hysteresis_mask(score, low, high, got, &scratch);
    const cv::Mat want = reference(score, low, high);
    EXPECT_EQ(cv::countNonZero(got != want), 0) << sz << " k " << k;
    kept_some += cv::countNonZero(want) > 0;
    ++cases;
  }
  EXPECT_EQ(cases, 48);
  EXPECT_GT(kept_some, 30);
}

TEST(SkinBayes, ScoresFromTheFramesTableCellsAreTheWholeTables) {
  const SkinPrior prior = SkinPrior::classic();
  AdaptParams ap;
  ap.max_shift = 100;
  cv::RNG rng(8);
  SkinScratch scratch;
  std::vector<std::uint16_t> cells;
  for (int k = 0; k < 8; ++k) {
    cv::Mat bgr(60 + 10 * k, 80 + 13 * k, CV_8UC3), ycrcb;
    rng.fill(bgr, cv::RNG::UNIFORM, cv::Scalar(40, 60, 90), cv::Scalar(140 + 10 * k, 170, 230));
    cv::cvtColor(bgr, ycrcb, cv::COLOR_BGR2YCrCb);
    table_cells(ycrcb, cells);
    ASSERT_FALSE(cells.empty());
    EXPECT_TRUE(std::is_sorted(cells.begin(), cells.end()));
    EXPECT_LT(cells.size(), 128u * 128u / 2) << "a frame reads a part of the table";
    PersonModel person;
    const cv::Mat where = cv::Mat(ycrcb.size(), CV_8UC1, cv::Scalar(255));
    ASSERT_TRUE(person.update(sample_chroma(ycrcb, where), prior, ap, nullptr));
    for (const PersonModel* pm : {static_cast<const PersonModel*>(nullptr), static_cast<const PersonModel*>(&person)}) {
      cv::Mat whole, part;
      score_map(ycrcb, prior, pm, ap, 30, whole);
      score_map(ycrcb, prior, pm, ap, 30, part, &scratch, &cells);  // the scratch's table holds the last frame's too
      EXPECT_EQ(cv::countNonZero(whole != part), 0) << k;
    }
  }
}

TEST(SkinBayes, ScoreByteRoundsAsLround) {
  for (double s = -10; s <= 10; s += 1.0 / 64)  // every half (16 s + 128 = k + 0.5) and many between
    ASSERT_EQ(score_byte(s), std::clamp(static_cast<int>(std::lround(128 + 16 * s)), 0, 255)) << s;
  cv::RNG rng(3);
  for (int i = 0; i < 100000; ++i) {
    const double s = rng.uniform(-12.0, 12.0);
    ASSERT_EQ(score_byte(s), std::clamp(static_cast<int>(std::lround(128 + 16 * s)), 0, 255)) << s;
  }
  for (double s : {std::nextafter(-7.96875, 0.0), -7.96875, std::nextafter(0.03125, 1.0), 0.03125, std::nextafter(0.03125, 0.0)})
    EXPECT_EQ(score_byte(s), std::clamp(static_cast<int>(std::lround(128 + 16 * s)), 0, 255)) << s;
  EXPECT_EQ(score_byte(std::numeric_limits<double>::quiet_NaN()), 0);
  EXPECT_EQ(score_byte(1e300), 255);
  EXPECT_EQ(score_byte(-1e300), 0);
}

TEST(HandGeometry, PalmArmAndWristCutOfADrawnHand) {
  for (double rot : {0.0, 30.0, -35.0}) {
    cv::Mat m = drawn_hand({320, 240}, {160, 120}, 22, 3, true, rot);
    HandPose pose;
    ASSERT_TRUE(analyse_region(m, {0, 0}, m.size(), GeometryParams{}, pose));
    EXPECT_NEAR(pose.palm.x, 160, 5) << rot;
    EXPECT_NEAR(pose.palm.y, 120, 5) << rot;
    EXPECT_NEAR(pose.radius, 22, 3) << rot;
    EXPECT_TRUE(pose.from_border);
    EXPECT_TRUE(pose.cut);
    const double want = (rot + 90) * kPi / 180, got = std::atan2(pose.arm_dir.y, pose.arm_dir.x);
    EXPECT_LT(std::abs(std::remainder(got - want, 2 * kPi)), 15 * kPi / 180) << rot;
    // Nothing is left farther than the cut beyond the palm along the arm.
    double beyond = 0;
    for (int y = 0; y < m.rows; ++y)
      for (int x = 0; x < m.cols; ++x)
        if (m.at<uchar>(y, x)) beyond = std::max(beyond, (x - pose.palm.x) * pose.arm_dir.x + (y - pose.palm.y) * pose.arm_dir.y);
    EXPECT_LE(beyond, 1.3 * pose.radius + 2) << rot;
    EXPECT_EQ(pose.fingers, 3) << rot;
  }
}

TEST(HandGeometry, CircleRunsCountFingersAndLeaveTheArmOut) {
  for (int n = 0; n <= 5; ++n) {
    const cv::Mat m = drawn_hand({320, 240}, {160, 130}, 20, n);
    EXPECT_EQ(circle_runs(m, {160, 130}, 40, {0, 1}, 100, 3), n) << n;
    // The forearm crosses the circle too, inside the excluded sector; with nothing excluded it counts.
    EXPECT_EQ(circle_runs(m, {160, 130}, 40, {0, 1}, 0, 3), n + 1) << n;
  }
}

TEST(HandSelect, TheHandWinsOverABiggerBlobADeskAndAFace) {
  cv::Mat m = drawn_hand({640, 480}, {400, 300}, 30, 2);
  cv::circle(m, {120, 150}, 75, cv::Scalar(255), cv::FILLED);           // a bigger round blob, no arm, no fingers
  cv::rectangle(m, cv::Rect(0, 440, 640, 40), cv::Scalar(255), cv::FILLED);  // a desk edge across the bottom
  std::string why;
  HandSelectParams p;
  auto c = select_hands(m, {}, p, nullptr, why);
  ASSERT_EQ(c.size(), 1u) << why;
  EXPECT_NEAR(c[0].pose.palm.x, 400, 8);
  EXPECT_NEAR(c[0].pose.palm.y, 300, 8);
  // The desk merges with the forearm here; the wrist cut still leaves the hand.
  const cv::Rect kept = cv::boundingRect(c[0].crop) + c[0].box.tl();
  EXPECT_LT(kept.y + kept.height, 360);
  // A face box over the hand leaves it out.
  auto f = select_hands(m, {cv::Rect(360, 190, 80, 80)}, p, nullptr, why);
  ASSERT_FALSE(f.empty());
  EXPECT_GT(std::hypot(f[0].pose.palm.x - 400, f[0].pose.palm.y - 300), 50);
  // Two hands: left then right.
  cv::Mat two = drawn_hand({640, 480}, {160, 300}, 30, 1);
  cv::bitwise_or(two, drawn_hand({640, 480}, {480, 300}, 30, 4), two);
  p.hands = 2;
  auto both = select_hands(two, {}, p, nullptr, why);
  ASSERT_EQ(both.size(), 2u);
  EXPECT_EQ(both[0].pose.side, "left");
  EXPECT_EQ(both[0].pose.fingers, 1);
  EXPECT_EQ(both[1].pose.side, "right");
  EXPECT_EQ(both[1].pose.fingers, 4);
  p.hands = 1;
  p.pick = "right";
  auto right = select_hands(two, {}, p, nullptr, why);
  ASSERT_EQ(right.size(), 1u);
  EXPECT_NEAR(right[0].pose.palm.x, 480, 8);
  // Rejections.
  EXPECT_TRUE(select_hands(cv::Mat::zeros(240, 320, CV_8UC1), {}, HandSelectParams{}, nullptr, why).empty());
  EXPECT_EQ(why, "no_skin");
  cv::Mat tiny = cv::Mat::zeros(240, 320, CV_8UC1);
  cv::circle(tiny, {50, 50}, 3, cv::Scalar(255), cv::FILLED);
  EXPECT_TRUE(select_hands(tiny, {}, HandSelectParams{}, nullptr, why).empty());
  EXPECT_EQ(why, "too_small");
}

// A hand in front of a wall of its own colour (a dark hand on a beige wall, the same chrominance): one colour
// hypothesis holds the hand and a band of wall across the view, another the hand alone (SkinAdaptive judges them by
// this score). The band meets the left and right borders after the wrist cut, which a hand entering from below does
// not (`aside`, in palm radii), so the hand alone scores higher; without that term the bigger joined region did.
TEST(HandSelect, AHandJoinedToAWallThatMeetsOtherBordersLosesToTheHandAlone) {
  const cv::Mat alone = drawn_hand({640, 480}, {320, 280}, 30, 3);
  cv::Mat joined = alone.clone();
  cv::rectangle(joined, cv::Rect(0, 290, 640, 32), cv::Scalar(255), cv::FILLED);  // the wall band, border to border
  HandPose pose;
  cv::Mat a = joined.clone();
  ASSERT_TRUE(analyse_region(a, {0, 0}, a.size(), GeometryParams{}, pose));
  EXPECT_GT(pose.arm_dir.y, 0.9) << pose.arm_dir;  // the forearm's border, the bottom, is the arm's
  EXPECT_GT(pose.aside, 1.5);                       // 32 px on each side border (the scene: 2.1-2.3)
  cv::Mat b = alone.clone();
  ASSERT_TRUE(analyse_region(b, {0, 0}, b.size(), GeometryParams{}, pose));
  EXPECT_EQ(pose.aside, 0);
  std::string why;
  const auto j = select_hands(joined, {}, HandSelectParams{}, nullptr, why);
  const auto h = select_hands(alone, {}, HandSelectParams{}, nullptr, why);
  ASSERT_EQ(j.size(), 1u);
  ASSERT_EQ(h.size(), 1u);
  EXPECT_GT(j[0].area, h[0].area);
  EXPECT_GT(h[0].pose.score, j[0].pose.score);
}

// A hand whose forearm runs into a desk of its colour along the bottom border (a synthetic "all extras" scene: that
// colour group's mask was chosen, the palm found on the arm). The desk is below the wrist, so the cut takes it off
// and after the cut the two regions look alike; before the cut the desk meets the border over many palm radii, the
// forearm alone over its width. With max_contact 4 (SkinAdaptive's, judging its colour groups) the hand alone scores
// higher; without it (0, HandSelect's default: a hand merged with a desk in the only mask there is must still win over
// a blob, TheHandWinsOverABiggerBlobADeskAndAFace), not.
TEST(HandSelect, AHandRunningIntoADeskAlongTheBorderLosesToTheHandAlone) {
  const cv::Mat alone = drawn_hand({640, 480}, {320, 250}, 30, 3);
  cv::Mat joined = alone.clone();
  cv::rectangle(joined, cv::Rect(0, 420, 340, 60), cv::Scalar(255), cv::FILLED);  // the desk, to the left border
  HandPose pa, pj;
  cv::Mat a = alone.clone(), j = joined.clone();
  ASSERT_TRUE(analyse_region(a, {0, 0}, a.size(), GeometryParams{}, pa));
  ASSERT_TRUE(analyse_region(j, {0, 0}, j.size(), GeometryParams{}, pj));
  EXPECT_LT(pa.contact, 2.5) << pa.contact;  // the forearm, 1.6 palm radii wide
  EXPECT_GT(pj.contact, 10) << pj.contact;   // the forearm and 340 px of desk
  EXPECT_EQ(pj.aside, 0);                    // after the cut nothing of the desk is left to see
  std::string why;
  HandSelectParams p;
  EXPECT_EQ(p.max_contact, 0);
  p.max_contact = 4;
  auto ca = select_hands(alone, {}, p, nullptr, why), cj = select_hands(joined, {}, p, nullptr, why);
  ASSERT_EQ(ca.size(), 1u);
  ASSERT_EQ(cj.size(), 1u);
  EXPECT_GT(ca[0].pose.score, 2 * cj[0].pose.score) << ca[0].pose.score << " " << cj[0].pose.score;  // 0.375, 0.148
  p.max_contact = 0;
  ca = select_hands(alone, {}, p, nullptr, why), cj = select_hands(joined, {}, p, nullptr, why);
  EXPECT_GT(cj[0].pose.score, ca[0].pose.score) << ca[0].pose.score << " " << cj[0].pose.score;  // 0.375, 0.453
}

// A caller's kept SelectScratch (HandSelect, SkinAdaptive's hand score): over rendered masks of every size and
// setting, with the buffers dirty from the frames before, the candidates are a fresh call's exactly (crops, boxes,
// poses), and once warm the scratch stops growing. The crops are views of the scratch's buffers: the palm's border
// must not be read from a neighbouring crop (a first version did: copyMakeBorder without BORDER_ISOLATED).
TEST(HandSelect, AKeptScratchGivesWhatAFreshCallGives) {
  synth::Renderer r(23);
  synth::Options o;
  o.difficulty = synth::Difficulty::Medium;
  o.extras = synth::parse_extras({"face", "thumb", "desk"});
  std::vector<synth::Person> persons;
  for (int i = 0; i < 4; ++i) persons.push_back(r.sample_person(o));
  std::vector<cv::Mat> masks;
  for (int i = 0; i < 24; ++i) {
    o.width = i % 3 == 0 ? 320 : 640;
    o.height = i % 3 == 0 ? 240 : 480;
    const synth::Rendered sc = r.render(r.sample_scene(persons[static_cast<std::size_t>(i) % 4], i % 6, o));
    cv::Mat m;
    cv::threshold(sc.mask, m, 0, 255, cv::THRESH_BINARY);
    // The truth mask with a desk-coloured slab and speckle: several candidates, cut and uncut.
    cv::rectangle(m, cv::Rect(0, m.rows * 7 / 8, m.cols / 2, m.rows / 8), cv::Scalar(255), cv::FILLED);
    cv::RNG rng(static_cast<std::uint64_t>(i) + 1);
    for (int k = 0; k < 12; ++k)
      cv::circle(m, {rng.uniform(0, m.cols), rng.uniform(0, m.rows)}, rng.uniform(4, 30), cv::Scalar(255), cv::FILLED);
    masks.push_back(m);
  }
  std::vector<HandSelectParams> settings(4);
  settings[1].work_width = 0;
  settings[2].hands = 2;
  settings[3].work_width = 160;
  settings[3].pick = "left";
  std::size_t compared = 0;
  for (std::size_t s = 0; s < settings.size(); ++s) {
    SelectScratch kept;
    std::size_t bytes_after_warm = 0;
    for (std::size_t i = 0; i < masks.size(); ++i) {
      SCOPED_TRACE(::testing::Message() << "setting " << s << " mask " << i);
      const std::vector<cv::Rect> faces = i % 4 == 1 ? std::vector<cv::Rect>{cv::Rect(40, 30, 60, 60)} : std::vector<cv::Rect>{};
      std::string why_kept, why_fresh;
      const auto a = select_hands(masks[i], faces, settings[s], nullptr, why_kept, &kept);
      const auto b = select_hands(masks[i], faces, settings[s], nullptr, why_fresh);
      ASSERT_EQ(a.size(), b.size());
      EXPECT_EQ(why_kept, why_fresh);
      for (std::size_t k = 0; k < a.size(); ++k) {
        EXPECT_EQ(a[k].box, b[k].box);
        EXPECT_EQ(a[k].area, b[k].area);
        ASSERT_EQ(a[k].crop.size(), b[k].crop.size());
        EXPECT_EQ(cv::countNonZero(a[k].crop != b[k].crop), 0);
        EXPECT_EQ(a[k].pose.palm, b[k].pose.palm);
        EXPECT_EQ(a[k].pose.radius, b[k].pose.radius);
        EXPECT_EQ(a[k].pose.score, b[k].pose.score);
        EXPECT_EQ(a[k].pose.fingers, b[k].pose.fingers);
        EXPECT_EQ(a[k].pose.cut, b[k].pose.cut);
        ++compared;
      }
      // The scratch's own buffers: their total size settles (no buffer per frame).
      std::size_t bytes = 0;
      for (const cv::Mat* m : {&kept.small, &kept.skin, &kept.up, &kept.skin_on, &kept.geometry.padded,
                               &kept.geometry.dt, &kept.geometry.labels, &kept.geometry.keep})
        bytes += m->total() * m->elemSize();
      bytes += kept.runs.runs.capacity() * sizeof(RunComponents::Run) +
               kept.runs.comps.capacity() * sizeof(RunComponents::Component) + kept.runs.parent.capacity() * sizeof(int) +
               kept.first_block.capacity() * sizeof(std::uint64_t);
      for (const auto* v : {&kept.crops, &kept.big})
        for (const cv::Mat& m : *v) bytes += m.total() * m.elemSize();
      if (i == masks.size() / 2) bytes_after_warm = bytes;
      if (i > masks.size() / 2) {
        EXPECT_LE(bytes, bytes_after_warm * 3 / 2 + 1);
      }
    }
  }
  EXPECT_GT(compared, 60u);
}

TEST(HandShapeFeatures, UnchangedByPositionScaleAndRotationOfTheHand) {
  // The same rendered hand moved, scaled and turned: its features nearer its own than another count's (what a
  // nearest-neighbour or RBF classifier needs).
  synth::Renderer r(5);
  synth::Options o;
  o.difficulty = synth::Difficulty::Easy;
  const synth::Person person = r.sample_person(o);
  synth::Scene base = r.sample_scene(person, 2, o);
  base.rotation_deg = 0;
  auto features_of = [&](const synth::Scene& s) {
    const synth::Rendered img = r.render(s);
    cv::Mat mask = img.mask.clone();
    std::string why;
    auto c = select_hands(mask, {}, HandSelectParams{}, nullptr, why);
    EXPECT_EQ(c.size(), 1u) << why;
    cv::Mat hand = cv::Mat::zeros(mask.size(), CV_8UC1);
    c[0].crop.copyTo(hand(c[0].box));
    return hand_shape_features(hand, c[0].pose, HandShapeParams{}).values;
  };
  const auto f0 = features_of(base);
  synth::Scene moved = base;
  moved.cx += 60;
  moved.cy -= 20;
  moved.palm_px *= 0.8;
  moved.rotation_deg = 25;
  const auto f1 = features_of(moved);
  synth::Scene other = base;
  other.fingers = 5;
  other.raised = synth::pose_fingers(5, 0);
  const auto f2 = features_of(other);
  ASSERT_EQ(f0.size(), f1.size());
  EXPECT_EQ(f0.size(), 324u + 4 + 24 + 4);
  auto dist = [](const std::vector<double>& a, const std::vector<double>& b) {
    double s = 0;
    for (std::size_t i = 0; i < a.size(); ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
    return std::sqrt(s);
  };
  EXPECT_LT(dist(f0, f1), dist(f0, f2)) << dist(f0, f1) << " vs " << dist(f0, f2);
}

TEST(GestureSmoother, OneCleanChangeInsteadOfFlicker) {
  test::load_plugins();
  NodeRunner r("GestureSmoother", "{window: 5, enter: 3, keep: 2}");
  ASSERT_TRUE(r.ok()) << r.error();
  // 2 2 1 2 2 2 | 3 2 3 3 3 3 : the stray 1 and the stray 2 do not show; one change 2 -> 3.
  const std::vector<std::string> in{"2", "2", "1", "2", "2", "2", "3", "2", "3", "3", "3", "3"};
  std::vector<std::string> out;
  for (auto& l : in) {
    Gesture g;
    g.label = l;
    g.score = 0.9;
    r.push("GESTURE", g);
    ASSERT_TRUE(r.run().is_ok());
    const Gesture& o = r.last<Gesture>("GESTURE");
    out.push_back(o.rejected ? "-" : o.label);
  }
  EXPECT_EQ(out, (std::vector<std::string>{"-", "-", "-", "2", "2", "2", "2", "2", "2", "3", "3", "3"}));
  NodeRunner bad("GestureSmoother", "{window: 5, enter: 6}");
  EXPECT_NE(bad.error().find("'enter' (6) exceeds 'window' (5)"), std::string::npos) << bad.error();
  NodeRunner flat("GestureSmoother", "{window: 5, enter: 2, keep: 3}");
  EXPECT_NE(flat.error().find("no hysteresis"), std::string::npos) << flat.error();
}

TEST(FaceDetect, DebiansCascadeLoadsAndFindsNoFaceInAHandScene) {
  test::load_plugins();
  if (!have_cascade()) GTEST_SKIP() << "opencv-data is not installed (apt-get install opencv-data): FaceDetect test skipped";
  NodeRunner r("FaceDetect");
  ASSERT_TRUE(r.ok()) << r.error();
  synth::Renderer rr(2);
  synth::Options o;
  o.difficulty = synth::Difficulty::Easy;
  Frame f;
  f.bgr = rr.render(rr.sample_scene(rr.sample_person(o), 5, o)).bgr;
  r.push("FRAME", f);
  ASSERT_TRUE(r.run().is_ok());
  EXPECT_TRUE(r.last<Faces>("FACES").boxes.empty());
  NodeRunner missing("FaceDetect", "{cascade: /nonexistent/cascade.xml}");
  EXPECT_NE(missing.error().find("param 'cascade': /nonexistent/cascade.xml is not an OpenCV cascade file"), std::string::npos)
      << missing.error();
}

namespace {
// A histogram learned from labeled pixels (here: rendered easy scenes' pixel-exact masks, of other persons than the
// tests'), written to `path`.
void write_rendered_histogram(const std::string& path) {
  synth::Options o;
  o.difficulty = synth::Difficulty::Easy;
  synth::Renderer train(31);
  std::vector<cv::Vec3b> skin, other;
  for (int p = 0; p < 6; ++p) {
    const synth::Person person = train.sample_person(o);
    for (int i = 0; i < 2; ++i) {
      const synth::Rendered img = train.render(train.sample_scene(person, (p + i) % 6, o));
      for (int y = 0; y < img.bgr.rows; y += 3)
        for (int x = 0; x < img.bgr.cols; x += 3)
          (img.mask.at<uchar>(y, x) ? skin : other).push_back(img.bgr.at<cv::Vec3b>(y, x));
    }
  }
  write_histogram(path, fit_histogram(skin, other), YAML::Node());
}
}  // namespace

TEST(SkinAdaptive, MaskOfRenderedHandsAgainstTheirTruth) {
  test::load_plugins();
  synth::Options o;
  o.difficulty = synth::Difficulty::Easy;
  synth::Renderer rr(9);
  test::TempDir dir("robust_skin");
  write_rendered_histogram(dir.str("skin.model"));
  NodeRunner r("SkinAdaptive", "{model: '" + dir.str("skin.model") + "'}");
  ASSERT_TRUE(r.ok()) << r.error();
  double iou_sum = 0;
  const int n = 12;
  for (int i = 0; i < n; ++i) {
    const synth::Person person = rr.sample_person(o);
    const synth::Rendered img = rr.render(rr.sample_scene(person, i % 6, o));
    Frame f;
    f.bgr = img.bgr;
    f.source = "scene" + std::to_string(i);
    r.push("FRAME", f);
    ASSERT_TRUE(r.run().is_ok());
    const cv::Mat& m = r.last<Mask>("MASK").mask;
    ASSERT_EQ(m.size(), img.mask.size());
    iou_sum += score_mask(m, img.mask).iou;
  }
  EXPECT_GT(iou_sum / n, 0.85);
  NodeRunner bad("SkinAdaptive", "{low: 2, high: 1}");
  EXPECT_NE(bad.error().find("param 'low' (2.000000) must not exceed 'high' (1.000000)"), std::string::npos) << bad.error();
  NodeRunner nomodel("SkinAdaptive", "{model: /nonexistent/skin.model}");
  EXPECT_NE(nomodel.error().find("param 'model': /nonexistent/skin.model"), std::string::npos) << nomodel.error();
  EXPECT_NE(nomodel.error().find("gestureflow fit-skin-hist"), std::string::npos) << nomodel.error();
}

TEST(SkinAdaptive, AHandTheCastTookOutOfThePriorsSkinIsFoundUnderThePriorMovedByTheCast) {
  test::load_plugins();
  // Plain-wall scenes under a strong green light (blue x1.0, green x1.18, red x0.82, on the renderer's own cast
  // step): the light hands leave the prior's skin, so no colour group starts from them; the cast hypothesis (the
  // prior moved by the grey-world cast of the wall) finds them.
  synth::Options o;
  o.difficulty = synth::Difficulty::Easy;
  synth::Renderer rr(9);
  test::TempDir dir("robust_cast");
  write_rendered_histogram(dir.str("skin.model"));
  const std::string model = "model: '" + dir.str("skin.model") + "'";
  NodeRunner with("SkinAdaptive", "{" + model + "}"), without("SkinAdaptive", "{" + model + ", cast_hypothesis: 0}");
  ASSERT_TRUE(with.ok()) << with.error();
  ASSERT_TRUE(without.ok()) << without.error();
  double iou_with = 0, iou_without = 0, iou_plain = 0;
  const int n = 10;
  for (int i = 0; i < n; ++i) {
    const synth::Person person = rr.sample_person(o);
    synth::Scene scene = rr.sample_scene(person, i % 6, o);
    const synth::Rendered plain = rr.render(scene);
    scene.cast = cv::Vec3d(1.0, 1.18, 0.82);
    const synth::Rendered img = rr.render(scene);
    ASSERT_EQ(cv::countNonZero(img.mask != plain.mask), 0);
    double iou[3];
    int k = 0;
    for (auto [runner, bgr] : {std::pair<NodeRunner*, cv::Mat>{&with, img.bgr}, {&without, img.bgr}, {&with, plain.bgr}}) {
      Frame f;
      f.bgr = bgr;
      f.source = "scene" + std::to_string(i) + "_" + std::to_string(k);
      runner->push("FRAME", f);
      ASSERT_TRUE(runner->run().is_ok());
      iou[k++] = score_mask(runner->last<Mask>("MASK").mask, img.mask).iou;
    }
    iou_with += iou[0] / n, iou_without += iou[1] / n, iou_plain += iou[2] / n;
  }
  EXPECT_LT(iou_without, 0.5) << "the unmoved prior should lose these hands";
  EXPECT_GT(iou_with, 0.8);
  EXPECT_GT(iou_with, iou_without + 0.3) << iou_with << " " << iou_without << " " << iou_plain;
  EXPECT_GT(iou_plain, 0.85) << "the same scenes without the light";
}

TEST(SynthExtras, MasksStayPixelExactAndScenesWithoutExtrasAreUnchanged) {
  synth::Options plain, extra;
  plain.difficulty = extra.difficulty = synth::Difficulty::Medium;
  extra.extras = synth::parse_extras({"all"});
  synth::Renderer a(4), b(4);
  int desks = 0, faces = 0, backlit = 0, sideways = 0;
  for (int i = 0; i < 24; ++i) {
    const synth::Person pa = a.sample_person(plain), pb = b.sample_person(extra);
    const synth::Scene sa = a.sample_scene(pa, i % 6, plain), sb = b.sample_scene(pb, i % 6, extra);
    // Same stream: the extras come from their own generator.
    EXPECT_EQ(sa.cx, sb.cx);
    EXPECT_EQ(sa.detail_seed, sb.detail_seed);
    desks += sb.desk;
    faces += sb.own_face;
    backlit += sb.backlight;
    sideways += sb.thumb_angle_deg != 0;
    // The mask is the hand only: rendering the same scene without the extras gives the same mask.
    synth::Scene bare = sb;
    bare.desk = bare.own_face = bare.backlight = false;
    bare.cast = sa.cast;
    const synth::Rendered with = b.render(sb), without = b.render(bare);
    EXPECT_EQ(cv::countNonZero(with.mask != without.mask), 0) << i;
    if (sb.own_face) {
      // The face is in the person's own skin, beside the hand, and not in the mask.
      const cv::Point c(static_cast<int>(sb.face_x), static_cast<int>(sb.face_y));
      EXPECT_EQ(with.mask.at<uchar>(c), 0);
      const cv::Vec3b px = with.bgr.at<cv::Vec3b>(c);
      EXPECT_GT(px[2], px[0]);  // skin: red over blue
    }
  }
  EXPECT_GT(desks, 0);
  EXPECT_GT(faces, 0);
  EXPECT_GT(backlit, 0);
  EXPECT_GT(sideways, 0);
  EXPECT_THROW(synth::parse_extras({"desk", "sofa"}), std::invalid_argument);
  try {
    synth::parse_extras({"sofa"});
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "extra 'sofa' is not one of desk, face, backlight, warm, thumb, all");
  }
}

TEST(FaceDetect, FindsThePersonsOwnShadedFaceAndNothingElse) {
  // `synth --extras face` draws the person's face shaded like a photo; Debian's cascade finds some of them (the
  // others are small, dark or low in contrast) and never a hand, a wall or clutter.
  test::load_plugins();
  if (!have_cascade()) GTEST_SKIP() << "opencv-data is not installed (apt-get install opencv-data): FaceDetect test skipped";
  NodeRunner r("FaceDetect");
  ASSERT_TRUE(r.ok()) << r.error();
  synth::Renderer rr(3);
  synth::Options o;
  o.difficulty = synth::Difficulty::Easy;
  o.extras = synth::parse_extras({"face"});
  int faces = 0, found = 0, on_face = 0;
  for (int i = 0; i < 40; ++i) {
    const synth::Person p = rr.sample_person(o);
    const synth::Scene s = rr.sample_scene(p, i % 6, o);
    Frame f;
    f.bgr = rr.render(s).bgr;
    r.push("FRAME", f);
    ASSERT_TRUE(r.run().is_ok());
    const auto& boxes = r.last<Faces>("FACES").boxes;
    faces += s.own_face;
    found += static_cast<int>(boxes.size());
    for (auto& b : boxes) on_face += s.own_face && b.contains(cv::Point(static_cast<int>(s.face_x), static_cast<int>(s.face_y)));
  }
  std::cout << "scenes with a face " << faces << ", boxes " << found << ", on the face " << on_face << "\n";
  EXPECT_EQ(faces, 15);
  EXPECT_EQ(found, on_face);  // no false face
  EXPECT_GE(on_face, 5);
}

// The robust nodes in steady state, as the paper pipelines' are (SteadyState.PaperNodes…): once warm (a first pass
// over the scenes), a frame allocates no image-sized matrix (a quarter of the frame's pixels in bytes, as the bench counts) in FaceDetect,
// SkinAdaptive (three of its adaptations), HandSelect or HandShapeFeatures, on 640 x 480 scenes with a face, a thumb
// and a desk; HandSelect and HandShapeFeatures, warm and dirty, emit what fresh nodes give on the same input.
TEST(SteadyState, RobustNodesAllocateNoImagesOnceWarmAndEmitWhatFreshOnesGive) {
  test::load_plugins();
  if (!have_cascade()) GTEST_SKIP() << "opencv-data is not installed (apt-get install opencv-data): FaceDetect test skipped";
  synth::Renderer r(5);
  synth::Options o;
  o.difficulty = synth::Difficulty::Medium;
  o.extras = synth::parse_extras({"face", "thumb", "desk"});
  std::vector<synth::Person> persons;
  for (int i = 0; i < 4; ++i) persons.push_back(r.sample_person(o));
  std::vector<cv::Mat> frames;
  for (int i = 0; i < 30; ++i) frames.push_back(r.render(r.sample_scene(persons[static_cast<std::size_t>(i) % 4], i % 6, o)).bgr);
  gf::testing::ImageCounter images(frames[0].total() / 4);
  int compared = 0, hands = 0;
  for (const char* adapt : {"{}", "{adapt: skin}", "{adapt: hand}"}) {
    SCOPED_TRACE(adapt);
    NodeRunner faces("FaceDetect"), skin("SkinAdaptive", adapt), hand("HandSelect", "{track: false}"), shape("HandShapeFeatures");
    for (auto* n : {&faces, &skin, &hand, &shape}) ASSERT_TRUE(n->ok()) << n->error();
    std::map<std::string, int> allocations;
    // Twice over the scenes: the buffers that only grow have met the largest crops of these scenes in the first pass.
    for (std::size_t i = 0; i < 2 * frames.size(); ++i) {
      SCOPED_TRACE(i);
      const bool warm = i >= frames.size();
      auto step = [&](NodeRunner& n, const char* name) {
        gf::testing::InstalledAllocator hook(&images);
        const int before = images.count.load();
        ASSERT_TRUE(n.run().is_ok());
        if (warm) allocations[name] += images.count.load() - before;
      };
      Frame f;
      f.bgr = frames[i % frames.size()];
      f.source = "scenes";
      faces.push("FRAME", f);
      step(faces, "FaceDetect");
      const Faces fc = faces.last<Faces>("FACES");
      skin.push("FRAME", f);
      skin.push("FACES", fc);
      step(skin, "SkinAdaptive");
      const Mask sm = skin.last<Mask>("MASK");
      hand.push("MASK", sm);
      hand.push("FACES", fc);
      step(hand, "HandSelect");
      const Mask hm = hand.last<Mask>("MASK");
      const HandRegions hr = hand.last<HandRegions>("REGIONS");
      const HandPoses hp = hand.last<HandPoses>("POSES");
      shape.push("REGIONS", hr);
      shape.push("POSES", hp);
      shape.push("MASK", hm);
      shape.push("FRAME", f);
      step(shape, "HandShapeFeatures");
      const Features feat = shape.last<Features>("FEATURES");
      for (auto* n : {&faces, &skin, &hand, &shape}) n->clear_outputs();

      if (!warm) continue;
      NodeRunner fresh_hand("HandSelect", "{track: false}"), fresh_shape("HandShapeFeatures");
      fresh_hand.push("MASK", sm);
      fresh_hand.push("FACES", fc);
      ASSERT_TRUE(fresh_hand.run().is_ok());
      const HandRegions fr = fresh_hand.last<HandRegions>("REGIONS");
      EXPECT_EQ(cv::countNonZero(fresh_hand.last<Mask>("MASK").mask != hm.mask), 0);
      ASSERT_EQ(fr.regions.size(), hr.regions.size());
      for (std::size_t k = 0; k < fr.regions.size(); ++k) {
        EXPECT_EQ(fr.regions[k].contour, hr.regions[k].contour);
        EXPECT_EQ(fr.regions[k].box, hr.regions[k].box);
      }
      EXPECT_EQ(fr.reject_reason, hr.reject_reason);
      fresh_shape.push("REGIONS", hr);
      fresh_shape.push("POSES", hp);
      fresh_shape.push("MASK", hm);
      fresh_shape.push("FRAME", f);
      ASSERT_TRUE(fresh_shape.run().is_ok());
      const Features ff = fresh_shape.last<Features>("FEATURES");
      EXPECT_EQ(ff.values, feat.values);
      EXPECT_EQ(ff.reject_reason, feat.reject_reason);
      ++compared;
      hands += hr.regions.empty() ? 0 : 1;
    }
    for (const char* name : {"FaceDetect", "SkinAdaptive", "HandSelect", "HandShapeFeatures"}) {
      std::printf("%-18s %-16s %d image allocations in %zu frames\n", name, adapt, allocations[name], frames.size());
      // (In a ThreadSanitizer build the pools hand out a new buffer every time: gf::ImagePool::reuses().)
      if (gf::ImagePool::reuses()) {
        EXPECT_EQ(allocations[name], 0) << name;
      }
    }
  }
  EXPECT_EQ(compared, 90);
  EXPECT_GT(hands, 60);  // most frames have a hand, so the contours and the palm's distances ran
}
