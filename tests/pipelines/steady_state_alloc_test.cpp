// The paper pipelines' nodes in steady state: once their pools and scratch buffers are warm, a frame allocates no
// image (counted by an OpenCV allocator hook, as `gestureflow bench` counts), and what they emit from reused,
// dirty buffers is what a fresh call gives.
#include <gtest/gtest.h>

#include <atomic>

#include <opencv2/core.hpp>

#include "contour_hu_fingertips_node.hpp"
#include "node_runner.hpp"
#include "hand_renderer.hpp"
#include "image_counter.hpp"
#include "region_gate_p1_node.hpp"
#include "region_gate_p2_node.hpp"
#include "skin_rgb_hsv_node.hpp"
#include "test_env.hpp"

using namespace gf;

namespace {

using gf::testing::ImageCounter;
using Installed = gf::testing::InstalledAllocator;

std::vector<cv::Mat> scenes(int n, unsigned seed) {
  synth::Renderer r(seed);
  synth::Options o;
  o.difficulty = synth::Difficulty::Medium;
  std::vector<synth::Person> persons;
  for (int i = 0; i < 4; ++i) persons.push_back(r.sample_person(o));
  std::vector<cv::Mat> v;
  for (int i = 0; i < n; ++i) v.push_back(r.render(r.sample_scene(persons[static_cast<std::size_t>(i) % 4], i % 6, o)).bgr);
  return v;
}

bool same(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::countNonZero(a != b) == 0;
}

}  // namespace

TEST(SteadyState, PaperNodesAllocateNoImagesOnceWarmAndEmitWhatAFreshCallGives) {
  test::load_plugins();
  const std::vector<cv::Mat> frames = scenes(40, 17);
  const std::size_t image_bytes = frames[0].total() / 4;  // a quarter of a frame's pixels, as the bench counts
  gf::testing::NodeRunner skin1("SkinYCbCrOtsu"), skin2("SkinRgbHsv", "{h_min: 2, h_max: 28, s_min: 50, s_max: 200}");
  gf::testing::NodeRunner gate1("RegionGateP1", "{border: keep}");
  gf::testing::NodeRunner gate2("RegionGateP2", "{median: 5, min_area_ratio: 0.06, morph_kernel: 5, morph_iterations: 1, margin: 5}");
  gf::testing::NodeRunner tips("ContourHuFingertips"), trans("PixelTransitionCount", "{band: 0.2916667, five_distance: 16}");
  for (auto* r : {&skin1, &skin2, &gate1, &gate2, &tips, &trans}) ASSERT_TRUE(r->ok()) << r->error();
  GateP1Params p1;
  p1.border = "keep";
  GateP2Params p2;
  p2.median = 5;
  p2.min_area_ratio = 0.06;
  p2.morph_kernel = 5;
  p2.morph_iterations = 1;
  p2.margin = 5;

  ImageCounter counter(image_bytes);
  std::map<std::string, int> allocations;  // per node, after the warm-up
  int accepted1 = 0, accepted2 = 0;
  const int warm = 5;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    SCOPED_TRACE(i);
    auto step = [&](gf::testing::NodeRunner& r, const char* name) {
      Installed hook(&counter);
      const int before = counter.count.load();
      ASSERT_TRUE(r.run().is_ok());
      if (i >= static_cast<std::size_t>(warm)) allocations[name] += counter.count.load() - before;
    };
    Frame frame;
    frame.bgr = frames[i];
    skin1.push("FRAME", frame);
    skin2.push("FRAME", frame);
    step(skin1, "SkinYCbCrOtsu");
    step(skin2, "SkinRgbHsv");
    const Mask m1 = skin1.last<Mask>("MASK"), m2 = skin2.last<Mask>("MASK");
    gate1.push("MASK", m1);
    gate2.push("MASK", m2);
    step(gate1, "RegionGateP1");
    step(gate2, "RegionGateP2");
    const Mask h1 = gate1.last<Mask>("MASK"), h2 = gate2.last<Mask>("MASK");
    const HandRegions r1 = gate1.last<HandRegions>("REGIONS"), r2 = gate2.last<HandRegions>("REGIONS");
    tips.push("REGIONS", r1);
    trans.push("MASK", h2);
    trans.push("REGIONS", r2);
    step(tips, "ContourHuFingertips");
    step(trans, "PixelTransitionCount");
    const Features f1 = tips.last<Features>("FEATURES");

    // What the reused buffers gave is what fresh ones give.
    cv::Mat fresh_hand;
    HandRegions fresh;
    region_gate_p1(m1.mask, p1, fresh_hand, fresh);
    EXPECT_TRUE(same(h1.mask, fresh_hand));
    EXPECT_EQ(r1.reject_reason, fresh.reject_reason);
    if (fresh.reject_reason.empty()) {
      ++accepted1;
      ASSERT_EQ(r1.regions.size(), 1u);
      EXPECT_EQ(r1.regions[0].box, fresh.regions[0].box);
      EXPECT_EQ(r1.regions[0].contour, fresh.regions[0].contour);
      EXPECT_EQ(f1.values, contour_hu_fingertips(fresh, HuTipParams{}).values);
    }
    region_gate_p2(m2.mask, p2, fresh_hand, fresh);
    EXPECT_TRUE(same(h2.mask, fresh_hand));
    EXPECT_EQ(r2.reject_reason, fresh.reject_reason);
    if (fresh.reject_reason.empty()) {
      ++accepted2;
      EXPECT_EQ(r2.regions[0].box, fresh.regions[0].box);
    }
    cv::Mat fresh_skin;
    skin_rgb_hsv(frames[i], fresh_skin, 2, 28, 50, 200);
    EXPECT_TRUE(same(m2.mask, fresh_skin));
    // The consumers are done with this frame: its packets let go, as in a graph.
    for (auto* r : {&skin1, &skin2, &gate1, &gate2, &tips, &trans}) r->clear_outputs();
  }
  EXPECT_GT(accepted1, 20);
  EXPECT_GT(accepted2, 10);
  const int steady = static_cast<int>(frames.size()) - warm;
  for (auto& [name, n] : allocations) std::printf("%-22s %d image allocations in %d frames\n", name.c_str(), n, steady);
  EXPECT_EQ(allocations["SkinYCbCrOtsu"], 0);
  EXPECT_EQ(allocations["SkinRgbHsv"], 0);
  EXPECT_EQ(allocations["RegionGateP2"], 0);
  EXPECT_EQ(allocations["ContourHuFingertips"], 0);
  EXPECT_EQ(allocations["PixelTransitionCount"], 0);
  // RegionGateP1 traces the hand's contour from its first pixel (outer_border), not with cv::findContours and its
  // bordered copy of the box: nothing either.
  EXPECT_EQ(allocations["RegionGateP1"], 0);
}
