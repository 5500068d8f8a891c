// The renderer's promises: same seed, same bytes; every scene's finger count is its label; the mask is exactly the
// rendered hand.
#include <gtest/gtest.h>

#include <filesystem>

#include <opencv2/imgproc.hpp>

#include "gf/dataset.hpp"
#include "hand_renderer.hpp"
#include "io_env.hpp"
#include "node_runner.hpp"

namespace fs = std::filesystem;
using namespace gf;
using namespace gf::synth;

namespace {
bool same(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0;
}
}  // namespace

TEST(Synth, SameSeedSameBytesOtherSeedOtherBytes) {
  for (auto d : {Difficulty::Easy, Difficulty::Medium, Difficulty::Hard}) {
    Options o;
    o.difficulty = d;
    Renderer a(42), b(42), c(43);
    Person pa = a.sample_person(o), pb = b.sample_person(o), pc = c.sample_person(o);
    for (int i = 0; i < 12; ++i) {
      Rendered ra = a.render(a.sample_scene(pa, i % 6, o));
      Rendered rb = b.render(b.sample_scene(pb, i % 6, o));
      Rendered rc = c.render(c.sample_scene(pc, i % 6, o));
      ASSERT_TRUE(same(ra.bgr, rb.bgr)) << difficulty_name(d) << " scene " << i;
      ASSERT_TRUE(same(ra.mask, rb.mask));
      EXPECT_FALSE(same(ra.bgr, rc.bgr));
    }
  }
}

TEST(Synth, EveryRaisedFingerIsVisibleAndCountsMatchLabels) {
  int scenes = 0;
  for (auto d : {Difficulty::Easy, Difficulty::Medium, Difficulty::Hard}) {
    Options o;
    o.difficulty = d;
    Renderer r(7);
    std::vector<Person> persons;
    for (int i = 0; i < 5; ++i) persons.push_back(r.sample_person(o));
    for (int i = 0; i < 120; ++i) {
      const int k = i % 6;
      Scene s = r.sample_scene(persons[static_cast<std::size_t>(i) % persons.size()], k, o);
      ASSERT_EQ(std::count(s.raised.begin(), s.raised.end(), true), k);
      ASSERT_EQ(s.fingers, k);
      Rendered img = r.render(s);
      Scene fist = s;
      fist.raised = {};
      Rendered closed = r.render(fist);
      // Each raised fingertip lies on the hand, and off the closed hand: a visible, separate protrusion.
      auto tips = fingertips(s);
      ASSERT_EQ(static_cast<int>(tips.size()), k);
      for (auto& t : tips) {
        cv::Point p(static_cast<int>(std::lround(t.x)), static_cast<int>(std::lround(t.y)));
        ASSERT_TRUE(cv::Rect(0, 0, s.width, s.height).contains(p)) << "tip outside the image";
        // Look a little inside the tip (the tip point is the centre of the rounded end).
        EXPECT_EQ(img.mask.at<uchar>(p), 255) << difficulty_name(d) << " scene " << i;
        EXPECT_EQ(closed.mask.at<uchar>(p), 0) << difficulty_name(d) << " scene " << i;
      }
      for (std::size_t a = 0; a < tips.size(); ++a)
        for (std::size_t b = a + 1; b < tips.size(); ++b)
          EXPECT_GT(cv::norm(tips[a] - tips[b]), 0.1 * s.palm_px) << "tips too close to tell apart";
      ++scenes;
    }
  }
  EXPECT_EQ(scenes, 360);
}

TEST(Synth, MaskIsExactlyTheRenderedHand) {
  Options o;
  o.difficulty = Difficulty::Easy;
  Renderer r(5);
  Person p = r.sample_person(o);
  for (int k = 0; k <= 5; ++k) {
    Scene s = r.sample_scene(p, k, o);
    s.background = "plain";
    s.wall = cv::Vec3b(200, 40, 10);  // far from any skin tone
    s.person.sleeve = false;
    s.clutter = 0;
    s.face = false;
    s.distractors = 0;
    s.light_strength = 0;
    s.cast = {1, 1, 1};
    s.blur_sigma = 0;
    s.noise_sigma = 0;
    Rendered img = r.render(s);
    cv::Mat diff;
    cv::absdiff(img.bgr, cv::Scalar(200, 40, 10), diff);
    cv::Mat changed;
    cv::cvtColor(diff, changed, cv::COLOR_BGR2GRAY);
    changed = changed > 0;
    EXPECT_EQ(cv::countNonZero(changed != img.mask), 0) << "scene with " << k << " fingers";
    EXPECT_GT(cv::countNonZero(img.mask), 0.02 * s.width * s.height);
  }
}

TEST(Synth, SequencesFollowTheirScript) {
  EXPECT_EQ(parse_sequence("5:2, 0:1.5").size(), 2u);
  EXPECT_THROW(parse_sequence("6:1"), std::invalid_argument);
  EXPECT_THROW(parse_sequence("5-2"), std::invalid_argument);
  EXPECT_THROW(parse_sequence(""), std::invalid_argument);
  SequenceGenerator g(3, Options{}, parse_sequence("5:1,0:0.5,2:1"), 10);
  ASSERT_EQ(g.total_frames(), 25);
  std::vector<int> labels;
  for (long long n = 0; n < g.total_frames(); ++n) {
    int f = -1;
    Scene s;
    g.frame(n, f, &s);
    EXPECT_EQ(std::count(s.raised.begin(), s.raised.end(), true), f);
    labels.push_back(f);
  }
  EXPECT_EQ(labels[9], 5);
  EXPECT_EQ(labels[10], 0);
  EXPECT_EQ(labels[14], 0);
  EXPECT_EQ(labels[15], 2);
}

TEST(Synth, PaperConditionsShowTheCanonicalPoseOnAPlainWallInASleeve) {
  // Index first, the thumb only in the open hand.
  EXPECT_EQ(paper_fingers(0), (std::array<bool, 5>{false, false, false, false, false}));
  EXPECT_EQ(paper_fingers(1), (std::array<bool, 5>{false, true, false, false, false}));
  EXPECT_EQ(paper_fingers(3), (std::array<bool, 5>{false, true, true, true, false}));
  EXPECT_EQ(paper_fingers(4), (std::array<bool, 5>{false, true, true, true, true}));
  EXPECT_EQ(paper_fingers(5), (std::array<bool, 5>{true, true, true, true, true}));
  EXPECT_THROW(paper_fingers(6), std::invalid_argument);
  Options paper;
  paper.difficulty = Difficulty::Medium;
  paper.paper = true;
  for (int seed = 1; seed <= 20; ++seed) {
    Renderer r(static_cast<std::uint64_t>(seed));
    const Person p = r.sample_person(paper);
    for (int c = 0; c <= 5; ++c) {
      const Scene s = r.sample_scene(p, c, paper);
      EXPECT_EQ(s.raised, paper_fingers(c)) << seed << " " << c;
      EXPECT_EQ(s.background, "plain");
      EXPECT_TRUE(s.person.sleeve);
      EXPECT_LE(std::abs(s.rotation_deg), 5.0);
      EXPECT_EQ(s.face, false);
      EXPECT_EQ(s.distractors, 0);
      // Every raised fingertip is in the image.
      for (auto& t : fingertips(s)) EXPECT_TRUE(t.x > 0 && t.y > 0 && t.x < s.width && t.y < s.height) << seed << " " << c;
    }
  }
  // Without it, the same seed draws the same scene as before (the option only overrides traits afterwards).
  Renderer a(4), b(4);
  Options any, pap;
  pap.paper = true;
  const Person pa = a.sample_person(any), pb = b.sample_person(pap);
  EXPECT_EQ(pa.skin, pb.skin);
  const Scene sa = a.sample_scene(pa, 2, any), sb = b.sample_scene(pb, 2, pap);
  EXPECT_EQ(sa.noise_seed, sb.noise_seed);
  EXPECT_EQ(sa.detail_seed, sb.detail_seed);
  // In a sequence, each segment gets its own canonical pose (the thumb's too).
  SequenceGenerator g(5, pap, parse_sequence("1:0.2,5:0.2,0:0.2"), 10);
  for (long long n = 0; n < g.total_frames(); ++n) {
    int f = -1;
    Scene s;
    g.frame(n, f, &s);
    EXPECT_EQ(s.raised, paper_fingers(f));
    EXPECT_EQ(s.thumb_angle_deg != 0, f == 5);
  }
}

TEST(SynthSource, EmitsLabeledFramesWithMasks) {
  test::load_plugins();
  gf::testing::NodeRunner r("SynthSource", "{count: 7, width: 160, height: 120, classes: ['1', '4'], persons: 2}");
  ASSERT_TRUE(r.ok()) << r.error();
  while (r.run().is_ok()) {
  }
  const auto& out = r.outputs("FRAME");
  ASSERT_EQ(out.size(), 7u);
  EXPECT_EQ(out[0].get<Frame>().label, "1");
  EXPECT_EQ(out[1].get<Frame>().label, "4");
  EXPECT_EQ(out[3].get<Frame>().truth_mask.size(), cv::Size(160, 120));
  gf::testing::NodeRunner bad("SynthSource", "{sequence: '5:x'}");
  EXPECT_FALSE(bad.ok());
  EXPECT_EQ(bad.error(), "open failed: sequence item '5:x' is not count:seconds (e.g. 5:2.5)");
}

TEST(SynthCommand, WritesTheSameDatasetTwiceAndAVideoWithLabels) {
  gf::test::TempDir d("synthcmd");
  std::string out;
  const std::string cli = std::string(GF_CLI) + " synth --per-class 3 --persons 2 --width 160 --height 120 --seed 9 ";
  ASSERT_EQ(test::shell(cli + "--out " + d.str("a"), out), 0) << out;
  ASSERT_EQ(test::shell(cli + "--out " + d.str("b"), out), 0) << out;
  std::size_t files = 0;
  for (auto& e : fs::recursive_directory_iterator(d.path / "a")) {
    if (!e.is_regular_file()) continue;
    ++files;
    const fs::path twin = d.path / "b" / fs::relative(e.path(), d.path / "a");
    ASSERT_EQ(test::read_file(e.path().string()), test::read_file(twin.string())) << e.path();
  }
  EXPECT_EQ(files, 6u * 3u * 3u + 1u) << "image, mask and json per scene, plus the manifest";
  EXPECT_EQ(test::shell(cli + "--out " + d.str("a") + " 2>&1", out), 2) << "a non-empty folder is not overwritten";
  EXPECT_NE(out.find("exists and is not empty"), std::string::npos);
  // The dataset reads back through the dataset loader, masks included.
  Dataset ds = load_dataset(d.str("a/manifest.csv"), {});
  EXPECT_EQ(ds.items.size(), 18u);
  EXPECT_EQ(ds.groups, 2u);
  EXPECT_FALSE(ds.items[0].mask_path.empty());
  ASSERT_EQ(test::shell(std::string(GF_CLI) + " synth --video " + d.str("seq.avi") +
                            " --sequence 3:1,1:0.5 --fps 10 --width 160 --height 120",
                        out),
            0)
      << out;
  EXPECT_EQ(test::read_file(d.str("seq.avi.labels.csv")).substr(0, 16), "frame,label\n0,3\n");
  EXPECT_EQ(test::shell(std::string(GF_CLI) + " synth --video x.avi --sequence 9:1 2>&1", out), 2);
  EXPECT_NE(out.find("the finger count must be 0..5"), std::string::npos) << out;
}
