// SkinYCbCrOtsu against a direct evaluation of the Gaussian and cv::threshold(OTSU); fit-skin on a table with a
// known answer, on bad tables, and on the real UCI table where ../shared has it.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include <opencv2/imgproc.hpp>

#include "io_env.hpp"
#include "node_runner.hpp"
#include "skin_model.hpp"

using namespace gf;

TEST(SkinYCbCrOtsu, SimilarityMapIsTheGaussianAndTheMaskIsOtsu) {
  test::load_plugins();
  cv::Mat img(120, 160, CV_8UC3);
  cv::RNG rng(5);
  rng.fill(img, cv::RNG::UNIFORM, 0, 256);
  img(cv::Rect(40, 30, 60, 50)).setTo(cv::Scalar(120, 150, 210));  // a skin-coloured patch
  const SkinGaussian g;
  cv::Mat sim;
  similarity_map(img, similarity_lut(g), sim);
  // Direct: Cb, Cr from OpenCV's conversion, the Gaussian evaluated per pixel with exp.
  cv::Mat ycrcb;
  cv::cvtColor(img, ycrcb, cv::COLOR_BGR2YCrCb);
  const cv::Matx22d C(g.cov[0], g.cov[1], g.cov[2], g.cov[3]);
  const cv::Matx22d Ci = C.inv();
  cv::Mat want(img.size(), CV_8UC1);
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const cv::Vec3b v = ycrcb.at<cv::Vec3b>(y, x);
      const cv::Vec2d d(v[2] - g.mean[0], v[1] - g.mean[1]);
      const double q = (d.t() * Ci * d)(0);
      want.at<uchar>(y, x) = cv::saturate_cast<uchar>(255.0 * std::exp(-0.5 * q));
    }
  EXPECT_LE(cv::norm(sim, want, cv::NORM_INF), 1) << "table vs direct exp, within rounding";
  gf::testing::NodeRunner r("SkinYCbCrOtsu");
  ASSERT_TRUE(r.ok()) << r.error();
  r.push("FRAME", Frame{img, "t", std::nullopt, {}});
  ASSERT_TRUE(r.run().is_ok());
  cv::Mat otsu;
  cv::threshold(sim, otsu, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);
  EXPECT_EQ(cv::countNonZero(r.last<Mask>("MASK").mask != otsu), 0);
  EXPECT_EQ(r.last<Mask>("MASK").mask.at<uchar>(50, 70), 255) << "the skin patch";
  gf::testing::NodeRunner bad("SkinYCbCrOtsu", "{cov: [1, 2, 3, 4]}");
  EXPECT_EQ(bad.error(), "open failed: cov must be symmetric (cov[1] == cov[2])");
  gf::testing::NodeRunner neg("SkinYCbCrOtsu", "{cov: [1, 2, 2, 1]}");
  EXPECT_EQ(neg.error(), "open failed: cov must be positive definite");
}

TEST(FitSkin, RecoversTheStatisticsOfATable) {
  gf::test::TempDir d("fitskin");
  std::ofstream t(d.str("t.txt"));
  t << "B,G,R,S\r\n";
  cv::RNG rng(3);
  std::vector<cv::Vec3b> skin;
  for (int i = 0; i < 2000; ++i) {
    cv::Vec3b p(static_cast<uchar>(rng.uniform(90, 140)), static_cast<uchar>(rng.uniform(120, 170)),
                static_cast<uchar>(rng.uniform(190, 240)));
    skin.push_back(p);
    t << int(p[0]) << "," << int(p[1]) << "," << int(p[2]) << ",1\r\n";
  }
  for (int i = 0; i < 500; ++i) t << rng.uniform(0, 256) << "," << rng.uniform(0, 256) << ",0,2\r\n";
  t.close();
  SkinFit f = fit_skin_table(d.str("t.txt"));
  EXPECT_EQ(f.skin, 2000u);
  EXPECT_EQ(f.non_skin, 500u);
  cv::Mat m(2000, 1, CV_8UC3, skin.data()), y;
  cv::cvtColor(m, y, cv::COLOR_BGR2YCrCb);
  std::vector<cv::Mat> ch;
  cv::split(y, ch);
  EXPECT_NEAR(f.model.mean[0], cv::mean(ch[2])[0], 1e-9);
  EXPECT_NEAR(f.model.mean[1], cv::mean(ch[1])[0], 1e-9);
  cv::Mat samples;
  cv::hconcat(std::vector<cv::Mat>{ch[2], ch[1]}, samples);
  samples.convertTo(samples, CV_64F);
  cv::Mat cov, mean;
  cv::calcCovarMatrix(samples, cov, mean, cv::COVAR_NORMAL | cv::COVAR_ROWS | cv::COVAR_SCALE);
  cov *= 2000.0 / 1999.0;  // calcCovarMatrix scales by 1/n; the fit is the unbiased 1/(n-1)
  EXPECT_NEAR(f.model.cov[0], cov.at<double>(0, 0), 1e-6);
  EXPECT_NEAR(f.model.cov[1], cov.at<double>(0, 1), 1e-6);
  EXPECT_NEAR(f.model.cov[3], cov.at<double>(1, 1), 1e-6);
  EXPECT_GT(f.tpr, 0.3);

  std::ofstream(d.str("bad.txt")) << "B,G,R,S\n1,2,3,1\n1,2,300,1\n";
  try {
    fit_skin_table(d.str("bad.txt"));
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), d.str("bad.txt") + ":3: expected B,G,R in 0..255 and S 1 or 2, got '1,2,300,1'");
  }
  std::string out;
  EXPECT_EQ(test::shell(std::string(GF_CLI) + " fit-skin " + d.str("none.txt") + " 2>&1", out), 2);
  EXPECT_EQ(out, "error: " + d.str("none.txt") + ": cannot open the pixel table\n");

  // The trainer's model file: `fit-skin --out` (= train --type SkinYCbCrOtsu) and the node's `model` param give
  // the same mask as the fitted mean/cov pasted as params.
  ASSERT_EQ(test::shell(std::string(GF_CLI) + " fit-skin " + d.str("t.txt") + " --out " + d.str("skin.model") + " 2>&1", out), 0)
      << out;
  EXPECT_NE(out.find("model: " + d.str("skin.model") + " (skin_gaussian"), std::string::npos) << out;
  ASSERT_EQ(test::shell(std::string(GF_CLI) + " train --type SkinYCbCrOtsu --data " + d.str("t.txt") + " 2>&1", out), 0) << out;
  EXPECT_NE(out.find("params:\n  mean: ["), std::string::npos) << out;
  test::load_plugins();
  char params[256];
  std::snprintf(params, sizeof params, "{mean: [%.17g, %.17g], cov: [%.17g, %.17g, %.17g, %.17g]}", f.model.mean[0],
                f.model.mean[1], f.model.cov[0], f.model.cov[1], f.model.cov[2], f.model.cov[3]);
  gf::testing::NodeRunner by_params("SkinYCbCrOtsu", params), by_file("SkinYCbCrOtsu", "{model: '" + d.str("skin.model") + "'}");
  ASSERT_TRUE(by_params.ok() && by_file.ok()) << by_params.error() << by_file.error();
  cv::Mat img(60, 80, CV_8UC3);
  cv::randu(img, 0, 256);
  by_params.push("FRAME", Frame{img, "t", std::nullopt, {}});
  by_file.push("FRAME", Frame{img, "t", std::nullopt, {}});
  ASSERT_TRUE(by_params.run().is_ok() && by_file.run().is_ok());
  EXPECT_EQ(cv::norm(by_params.last<Mask>("MASK").mask, by_file.last<Mask>("MASK").mask, cv::NORM_INF), 0);
  gf::testing::NodeRunner missing("SkinYCbCrOtsu", "{model: '" + d.str("none.model") + "'}");
  EXPECT_NE(missing.error().find("none.model: not a skin model file"), std::string::npos) << missing.error();
}

TEST(RealData, FitSkinOnTheUciTable) {
  const std::string data = gf::test::shared_data();
  if (data.empty()) GTEST_SKIP() << "../shared/data is absent (a user's clone): real-data test skipped";
  std::string out;
  ASSERT_EQ(test::shell(std::string(GF_CLI) + " fit-skin " + data + "/uci-skin/Skin_NonSkin.txt", out), 0) << out;
  EXPECT_NE(out.find("50858 skin and 194198 non-skin pixels"), std::string::npos) << out;
  EXPECT_NE(out.find("params:\n  mean: [101.9306, 159.3992]\n  cov: [80.4679, -40.7400, -40.7400, 36.3231]\n"),
            std::string::npos)
      << out;
}
