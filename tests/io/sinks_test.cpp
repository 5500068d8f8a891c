// Results file, overlays and the live window.
#include <gtest/gtest.h>

#include <algorithm>
#include <iterator>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <thread>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "gf/results.hpp"
#include "io_env.hpp"
#include "node_runner.hpp"
#include "overlay_draw.hpp"

namespace fs = std::filesystem;
using namespace gf;
using gf::test::TempDir;

TEST(MaskScores, HandComputed) {
  cv::Mat t = cv::Mat::zeros(10, 10, CV_8UC1), p = cv::Mat::zeros(10, 10, CV_8UC1);
  t(cv::Rect(0, 0, 4, 5)).setTo(255);  // 20 px
  p(cv::Rect(2, 0, 4, 5)).setTo(255);  // 20 px, 10 shared
  MaskScores s = score_mask(p, t);
  EXPECT_DOUBLE_EQ(s.iou, 10.0 / 30.0);
  EXPECT_DOUBLE_EQ(s.precision, 0.5);
  EXPECT_DOUBLE_EQ(s.recall, 0.5);
  EXPECT_DOUBLE_EQ(score_mask(t, t).iou, 1.0);
}

TEST(ResultsWriter, OneRecordPerFrameWithEveryField) {
  test::load_plugins();
  TempDir d("results");
  const std::string path = d.str("sub/r.jsonl");
  {
    gf::testing::NodeRunner r("ResultsWriter", "{path: '" + path + "', pipeline: p9}");
    ASSERT_TRUE(r.ok()) << r.error();
    Frame f;
    f.bgr = cv::Mat(10, 10, CV_8UC3);
    f.source = "img_3.png";
    f.label = "3";
    f.truth_mask = cv::Mat::zeros(10, 10, CV_8UC1);
    f.truth_mask(cv::Rect(0, 0, 5, 10)).setTo(255);
    Mask m;
    m.mask = f.truth_mask.clone();
    r.push_packet("FRAME", Packet::make(f, 4, 0.5));
    r.push_packet("GESTURE", Packet::make(Gesture{"2", 0.75, false, ""}, 4, 0.5));
    r.push_packet("MASK", Packet::make(m, 4, 0.5));
    ASSERT_TRUE(r.run().is_ok());
    r.push_packet("GESTURE", Packet::make(Gesture{"", 0.1, true, "too_small"}, 5, 0.6));
    ASSERT_TRUE(r.run().is_ok());
    ASSERT_TRUE(r.close().is_ok());
  }
  ResultsFile rf = read_results(path);
  ASSERT_EQ(rf.records.size(), 2u);
  EXPECT_TRUE(rf.warnings.empty());
  const ResultRecord& a = rf.records[0];
  EXPECT_EQ(a.frame, 4u);
  EXPECT_EQ(a.pipeline, "p9");
  EXPECT_EQ(a.source, "img_3.png");
  EXPECT_EQ(a.truth, "3");
  EXPECT_EQ(a.gesture, "2");
  EXPECT_DOUBLE_EQ(a.score, 0.75);
  ASSERT_TRUE(a.iou.has_value());
  EXPECT_DOUBLE_EQ(*a.iou, 1.0);
  const ResultRecord& b = rf.records[1];
  EXPECT_TRUE(b.rejected);
  EXPECT_EQ(b.reason, "too_small");
  EXPECT_FALSE(b.gesture.has_value());
  EXPECT_FALSE(b.truth.has_value());
}

TEST(ResultsWriter, RecordsCarryLatencyOfEveryNodeOnThePath) {
  TempDir d("latency");
  RunResult r = test::run_yaml("threads: 2\nnodes:\n"
                               "  - {id: cam, type: SynthSource, params: {count: 6, width: 96, height: 72}, outputs: {FRAME: f}}\n"
                               "  - {id: slow, type: Identity, params: {sleep_ms: 3}, inputs: {IN: f}, outputs: {OUT: g}}\n"
                               "  - {id: out, type: ResultsWriter, params: {path: '" + d.str("r.jsonl") +
                               "'}, inputs: {FRAME: g}}\n");
  ASSERT_TRUE(r.ok) << r.stop_reason;
  ResultsFile rf = read_results(d.str("r.jsonl"));
  ASSERT_EQ(rf.records.size(), 6u);
  for (auto& rec : rf.records) {
    EXPECT_EQ(rec.pipeline, "out");
    EXPECT_GE(rec.node_ms.at("slow"), 3.0);
    EXPECT_GT(rec.node_ms.at("cam"), 0.0);
    EXPECT_GE(rec.e2e_ms, 3.0) << "from the frame entering the graph to its record";
  }
}

TEST(ResultsFile, TruncatedLastRecordIsIgnoredMalformedMiddleLineIsAnError) {
  TempDir d("trunc");
  ResultRecord r;
  r.frame = 1;
  r.gesture = "5";
  const std::string line = to_json_line(r);
  std::ofstream(d.str("a.jsonl")) << line << "\n" << line << "\n" << line.substr(0, line.size() / 2);
  ResultsFile rf = read_results(d.str("a.jsonl"));
  EXPECT_EQ(rf.records.size(), 2u);
  ASSERT_EQ(rf.warnings.size(), 1u);
  EXPECT_EQ(rf.warnings[0], d.str("a.jsonl") + ":3: truncated last record ignored (the run was cut short)");
  std::ofstream(d.str("b.jsonl")) << line << "\n{oops\n" << line << "\n";
  try {
    read_results(d.str("b.jsonl"));
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()).rfind(d.str("b.jsonl") + ":2: not a results record", 0), 0u) << e.what();
  }
  EXPECT_THROW(read_results(d.str("none.jsonl")), std::runtime_error);
}

TEST(ResultsWriter, AKilledRunLeavesAFileThatParsesToItsLastRecord) {
  TempDir d("killed");
  const std::string yaml = d.str("endless.yaml");
  std::ofstream(yaml) << "nodes:\n"
                         "  - {id: cam, type: SynthSource, params: {count: 0, width: 64, height: 64}, outputs: {FRAME: f}}\n"
                         "  - {id: out, type: ResultsWriter, params: {path: '"
                      << d.str("r.jsonl") << "'}, inputs: {FRAME: f}}\n";
  pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    execl(GF_CLI, GF_CLI, "--log-level", "error", "run", yaml.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // Killed once it has written more than 20 records (at most 60 s: a fixed delay is too short on a loaded machine).
  auto lines = [&] {
    std::ifstream in(d.str("r.jsonl"));
    return std::count(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>(), '\n');
  };
  for (int i = 0; i < 600 && lines() <= 20; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  ResultsFile rf = read_results(d.str("r.jsonl"));
  EXPECT_GT(rf.records.size(), 20u);
  for (std::size_t i = 0; i < rf.records.size(); ++i) ASSERT_EQ(rf.records[i].frame, i);
}

TEST(OverlayWriter, WritesPngSequenceAndVideo) {
  TempDir d("overlay");
  RunResult r = test::run_yaml(
      "threads: 0\nnodes:\n"
      "  - {id: cam, type: SynthSource, params: {count: 5, width: 160, height: 120, difficulty: easy}, outputs: {FRAME: f}}\n"
      "  - {id: m, type: Threshold, params: {threshold: 100, invert: true}, inputs: {FRAME: f}, outputs: {MASK: mask}}\n"
      "  - {id: png, type: OverlayWriter, params: {path: '" + d.str("frames") + "'}, inputs: {FRAME: f, MASK: mask}}\n"
      "  - {id: vid, type: OverlayWriter, params: {path: '" + d.str("v/o.avi") + "'}, inputs: {FRAME: f}}\n");
  ASSERT_TRUE(r.ok) << r.stop_reason;
  for (int i = 0; i < 5; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%06d.png", i);
    cv::Mat img = cv::imread(d.str(std::string("frames/") + name));
    ASSERT_FALSE(img.empty()) << name;
    // The mask outline is drawn in pure-ish green somewhere.
    cv::Mat green;
    cv::inRange(img, cv::Scalar(0, 200, 0), cv::Scalar(40, 255, 40), green);
    EXPECT_GT(cv::countNonZero(green), 20) << name;
  }
  std::size_t n = 0;
  RunResult back = test::run_yaml("threads: 0\nnodes:\n  - {id: v, type: VideoFileSource, params: {path: '" +
                                      d.str("v/o.avi") + "'}, outputs: {FRAME: f}}\n",
                                  nullptr, {{"f", [&](const Packet&) { ++n; }}});
  EXPECT_TRUE(back.ok);
  EXPECT_EQ(n, 5u);
}

// The mask outline is a band t pixels wide on the mask's edge: t/2 outside it, the rest inside.
TEST(OverlayDraw, TheMaskOutlineIsABandOnTheEdgeOfTheMask) {
  const cv::Scalar green(0, 220, 0);
  auto painted = [&](const cv::Mat& mask, int t) {
    cv::Mat img(mask.size(), CV_8UC3, cv::Scalar(0, 0, 0)), p;
    mask_outline(img, mask, t, green);
    cv::inRange(img, green, green, p);
    return p;
  };
  // A rectangle, by hand: a pixel is painted when it is outside and at most t/2 away (chessboard distance), or
  // inside and at most t - t/2 from the first pixel outside.
  cv::Mat rect = cv::Mat::zeros(40, 50, CV_8UC1);
  const cv::Rect r(12, 10, 20, 16);
  rect(r).setTo(7);  // any non-zero value is "on"
  for (int t : {1, 2, 3, 4, 5}) {
    const cv::Mat p = painted(rect, t);
    const int out = t / 2, in = t - out;
    int wrong = 0;
    for (int y = 0; y < rect.rows; ++y)
      for (int x = 0; x < rect.cols; ++x) {
        const bool inside = r.contains({x, y});
        const int dout = std::max({r.x - x, x - (r.x + r.width - 1), r.y - y, y - (r.y + r.height - 1)});
        const int din = std::min({x - r.x + 1, r.x + r.width - x, y - r.y + 1, r.y + r.height - y});
        const bool expect = inside ? din <= in : dout <= out;
        wrong += expect != (p.at<uchar>(y, x) != 0);
      }
    EXPECT_EQ(wrong, 0) << "t " << t;
  }
  // A speckled mask at t = 2 is OpenCV's morphological gradient (3x3 dilation minus 3x3 erosion, off beyond the
  // border), and every pixel of every outer contour findContours traces is painted, at the image's edge too (the line
  // drawContours would draw runs along them).
  cv::Mat speckle(120, 160, CV_8UC1);
  cv::RNG rng(5);
  rng.fill(speckle, cv::RNG::UNIFORM, 0, 256);
  speckle = speckle > 150;
  cv::Mat grad;
  cv::morphologyEx(speckle, grad, cv::MORPH_GRADIENT, cv::Mat(), {-1, -1}, 1, cv::BORDER_CONSTANT, cv::Scalar(0));
  EXPECT_EQ(cv::countNonZero(painted(speckle, 2) != grad), 0);
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(speckle.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  ASSERT_GT(contours.size(), 100u);
  for (int t : {1, 2, 3}) {
    const cv::Mat p = painted(speckle, t);
    std::size_t missed = 0;
    for (auto& c : contours)
      for (auto& q : c) missed += p.at<uchar>(q) == 0;
    EXPECT_EQ(missed, 0u) << "t " << t;
  }
  // Pixels away from any edge keep their colour.
  cv::Mat img(rect.size(), CV_8UC3, cv::Scalar(1, 2, 3));
  mask_outline(img, rect, 2);
  EXPECT_EQ(img.at<cv::Vec3b>(0, 0), cv::Vec3b(1, 2, 3));
  EXPECT_EQ(img.at<cv::Vec3b>(r.y + 8, r.x + 10), cv::Vec3b(1, 2, 3));
}

TEST(OverlayDraw, APackedMaskHoldsWhichPixelsAreOnAndDrawsTheSameOverlay) {
  cv::RNG rng(21);
  int checked = 0;
  for (int w : {1, 7, 8, 9, 15, 16, 17, 31, 33, 640, 641})
    for (int density : {0, 3, 50, 97, 100}) {
      cv::Mat m(1 + w % 13, w, CV_8UC1), on;
      for (int y = 0; y < m.rows; ++y)
        for (int x = 0; x < m.cols; ++x)
          m.at<uchar>(y, x) = rng.uniform(0, 100) < density ? static_cast<uchar>(rng.uniform(1, 256)) : 0;
      const PackedMask p = pack_mask(m);
      ASSERT_EQ(p.size, m.size());
      ASSERT_EQ(p.bits.cols, (w + 7) / 8);
      // Pixel 8x + b is bit b of byte x.
      for (int y = 0; y < m.rows; ++y)
        for (int x = 0; x < m.cols; ++x)
          ASSERT_EQ((p.bits.at<uchar>(y, x / 8) >> (x % 8)) & 1, m.at<uchar>(y, x) != 0) << w << " " << x << "," << y;
      const cv::Mat back = unpack_mask(p);
      cv::compare(m, 0, on, cv::CMP_NE);  // 255 where non-zero, as OpenCV writes a comparison
      ASSERT_EQ(back.size(), m.size());
      EXPECT_EQ(cv::norm(back, on, cv::NORM_INF), 0) << w << " " << density;
      ++checked;
    }
  EXPECT_EQ(checked, 55);
  // A ROI (rows with a step wider than the row) packs its own pixels.
  cv::Mat big(50, 90, CV_8UC1);
  rng.fill(big, cv::RNG::UNIFORM, 0, 3);
  const cv::Mat roi = big(cv::Rect(5, 4, 37, 20));
  cv::Mat on_roi;
  cv::compare(roi, 0, on_roi, cv::CMP_NE);
  EXPECT_EQ(cv::norm(unpack_mask(pack_mask(roi)), on_roi, cv::NORM_INF), 0);
  EXPECT_TRUE(unpack_mask(PackedMask{}).empty());
  // compare's gallery draws a held candidate from its packed masks: the same overlay as from the masks themselves,
  // whose on pixels need not be 255.
  cv::Mat img(240, 320, CV_8UC3), truth = cv::Mat::zeros(240, 320, CV_8UC1), skin(240, 320, CV_8UC1);
  rng.fill(img, cv::RNG::UNIFORM, 0, 256);
  cv::ellipse(truth, {160, 120}, {60, 90}, 15, 0, 360, cv::Scalar(1), cv::FILLED);
  rng.fill(skin, cv::RNG::UNIFORM, 0, 256);
  skin.setTo(0, skin < 180);
  const Frame f{img, "f", std::string("3"), truth};
  const Mask sm{skin};
  OverlayInputs a;
  a.frame = &f;
  a.mask = &sm;
  const Frame fp{img, "f", std::string("3"), unpack_mask(pack_mask(truth))};
  const Mask smp{unpack_mask(pack_mask(skin))};
  OverlayInputs b;
  b.frame = &fp;
  b.mask = &smp;
  const cv::Mat da = draw_overlay(a), db = draw_overlay(b);
  EXPECT_GT(cv::norm(da, img, cv::NORM_INF), 0) << "the overlay drew something";
  EXPECT_EQ(cv::norm(da, db, cv::NORM_INF), 0);
}

TEST(OverlayImage, DrawsWhatOverlayWriterDrawsWithATitleBarAbove) {
  test::load_plugins();
  cv::Mat img(120, 160, CV_8UC3, cv::Scalar(90, 90, 90));
  cv::Mat mask = cv::Mat::zeros(120, 160, CV_8UC1);
  cv::rectangle(mask, cv::Rect(40, 30, 50, 60), cv::Scalar(255), cv::FILLED);
  gf::testing::NodeRunner plain("OverlayImage", "{}");
  gf::testing::NodeRunner titled("OverlayImage", "{title: P2}");
  ASSERT_TRUE(plain.ok() && titled.ok()) << plain.error() << titled.error();
  for (auto* r : {&plain, &titled}) {
    r->push("FRAME", Frame{img, "t", std::string("3"), {}});
    r->push("MASK", Mask{mask});
    ASSERT_TRUE(r->run().is_ok());
  }
  const Frame& a = plain.last<Frame>("FRAME");
  const Frame& b = titled.last<Frame>("FRAME");
  EXPECT_EQ(a.bgr.size(), img.size());
  EXPECT_EQ(a.label, "3");
  EXPECT_TRUE(a.truth_mask.empty());
  // The mask outline in green, as OverlayWriter draws it.
  cv::Mat green;
  cv::inRange(a.bgr, cv::Scalar(0, 200, 0), cv::Scalar(40, 255, 40), green);
  EXPECT_GT(cv::countNonZero(green), 100);
  // The title bar sits above the same picture.
  ASSERT_EQ(b.bgr.cols, img.cols);
  const int bar = b.bgr.rows - img.rows;
  EXPECT_GT(bar, 10);
  EXPECT_EQ(cv::norm(b.bgr(cv::Rect(0, bar, img.cols, img.rows)), a.bgr, cv::NORM_INF), 0);
}

TEST(Mosaic, TilesToOneWidthAndStacksRows) {
  test::load_plugins();
  cv::Mat red(100, 200, CV_8UC3, cv::Scalar(0, 0, 255)), blue(50, 100, CV_8UC3, cv::Scalar(255, 0, 0));
  gf::testing::NodeRunner stack("Mosaic", "{columns: 1}");
  ASSERT_TRUE(stack.ok()) << stack.error();
  stack.push("A", Frame{red, "a", std::string("1"), {}});
  stack.push("B", Frame{blue, "b", std::nullopt, {}});
  ASSERT_TRUE(stack.run().is_ok());
  const Frame& s = stack.last<Frame>("FRAME");
  // blue is scaled to red's width (200 x 100), then stacked below it.
  ASSERT_EQ(s.bgr.size(), cv::Size(200, 200));
  EXPECT_EQ(s.bgr.at<cv::Vec3b>(50, 100), cv::Vec3b(0, 0, 255));
  EXPECT_EQ(s.bgr.at<cv::Vec3b>(150, 100), cv::Vec3b(255, 0, 0));
  EXPECT_EQ(s.label, "1");
  EXPECT_EQ(s.source, "a");
  // Two per row, scaled to 200 px wide in all: the same as plain OpenCV resize + hconcat.
  gf::testing::NodeRunner row("Mosaic", "{columns: 2, width: 200}");
  ASSERT_TRUE(row.ok()) << row.error();
  row.push("A", Frame{red, "a", std::nullopt, {}});
  row.push("B", Frame{blue, "b", std::nullopt, {}});
  ASSERT_TRUE(row.run().is_ok());
  cv::Mat b2, both, expect;
  cv::resize(blue, b2, {200, 100});
  cv::hconcat(red, b2, both);
  cv::resize(both, expect, {200, 50}, 0, 0, cv::INTER_AREA);
  EXPECT_EQ(row.last<Frame>("FRAME").bgr.size(), expect.size());
  EXPECT_LE(cv::norm(row.last<Frame>("FRAME").bgr, expect, cv::NORM_INF), 1);
  // An unconnected optional input leaves no gap; bad params are refused.
  gf::testing::NodeRunner one("Mosaic", "{columns: 3}");
  one.push("A", Frame{red, "a", std::nullopt, {}});
  ASSERT_TRUE(one.run().is_ok());
  EXPECT_EQ(one.last<Frame>("FRAME").bgr.size(), red.size());
  gf::testing::NodeRunner bad("Mosaic", "{columns: 5}");
  EXPECT_FALSE(bad.ok());
}

TEST(OverlayWriter, AnnotateFalseWritesTheFramesAsTheyCome) {
  TempDir d("overlay_plain");
  RunResult r = test::run_yaml(
      "threads: 0\nnodes:\n"
      "  - {id: cam, type: SynthSource, params: {count: 2, width: 160, height: 120, difficulty: easy}, outputs: {FRAME: f}}\n"
      "  - {id: png, type: OverlayWriter, params: {path: '" + d.str("frames") + "', annotate: false}, inputs: {FRAME: f}}\n");
  ASSERT_TRUE(r.ok) << r.stop_reason;
  // Nothing drawn: no truth outline (magenta), no label box.
  cv::Mat img = cv::imread(d.str("frames/frame_000000.png"));
  ASSERT_FALSE(img.empty());
  cv::Mat magenta;
  cv::inRange(img, cv::Scalar(250, 0, 250), cv::Scalar(255, 5, 255), magenta);
  EXPECT_EQ(cv::countNonZero(magenta), 0);
}

TEST(OverlayWindow, WithoutADisplayTheFramesStillFlow) {
  std::string out;
  TempDir d("window");
  std::ofstream(d.str("w.yaml")) << "nodes:\n"
                                    "  - {id: cam, type: SynthSource, params: {count: 4, width: 96, height: 72}, outputs: {FRAME: f}}\n"
                                    "  - {id: win, type: OverlayWindow, inputs: {FRAME: f}}\n"
                                    "  - {id: count, type: FrameCounter, inputs: {FRAME: f}}\n";
  int rc = test::shell("env -u DISPLAY -u WAYLAND_DISPLAY " + std::string(GF_CLI) + " run " + d.str("w.yaml") + " 2>&1", out);
  EXPECT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("OverlayWindow: no display (DISPLAY and WAYLAND_DISPLAY are unset): the window is skipped"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("count: 4 frames"), std::string::npos) << out;
}

TEST(OverlayWindow, ShowsFramesUnderXvfb) {
  std::string out;
  if (test::shell("command -v xvfb-run", out) != 0) GTEST_SKIP() << "xvfb-run is not installed: window test skipped";
  TempDir d("xwindow");
  std::ofstream(d.str("w.yaml")) << "nodes:\n"
                                    "  - {id: cam, type: SynthSource, params: {count: 10, width: 96, height: 72}, outputs: {FRAME: f}}\n"
                                    "  - {id: win, type: OverlayWindow, inputs: {FRAME: f}}\n";
  // timeout: a GUI backend that blocks must fail this test, not hang the suite.
  int rc = test::shell("timeout 60 xvfb-run -a " + std::string(GF_CLI) + " run " + d.str("w.yaml") + " 2>&1", out);
  EXPECT_EQ(rc, 0) << out;
  EXPECT_EQ(out.find("window is skipped"), std::string::npos) << out;
}
