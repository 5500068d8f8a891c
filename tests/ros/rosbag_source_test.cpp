// RosbagSource against a bag this test writes with the ROS C++ API (C++17: ROS 1 message headers need it).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <opencv2/imgcodecs.hpp>
#include <rosbag/bag.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>

#include "gf/graph.hpp"
#include "gf/log.hpp"
#include "gf/plugin.hpp"

namespace fs = std::filesystem;

namespace {

sensor_msgs::Image raw(const std::string& enc, int channels, std::uint8_t a, std::uint8_t b, std::uint8_t c, double t) {
  sensor_msgs::Image m;
  m.header.stamp = ros::Time(t);
  m.width = 8;
  m.height = 6;
  m.encoding = enc;
  m.step = 8 * channels;
  for (int i = 0; i < 8 * 6; ++i) {
    m.data.push_back(a);
    if (channels > 1) m.data.push_back(b);
    if (channels > 2) m.data.push_back(c);
  }
  return m;
}

struct Env {
  Env() {
    gf::load_plugins(gf::Registry::global(), {GF_PLUGIN_DIR});
    gf::set_log_level("warn");
  }
};

gf::RunResult run(const std::string& yaml, std::vector<gf::Packet>& out, std::string* err = nullptr) {
  static Env env;
  gf::Diagnostics d;
  gf::GraphConfig cfg = gf::parse_graph_string(yaml, "t.yaml", d);
  gf::validate_graph(cfg, gf::Registry::global(), d);
  EXPECT_TRUE(d.empty()) << d.str();
  auto g = gf::Graph::create(cfg, gf::Registry::global(), d);
  if (!g) {
    if (err) *err = d.str();
    gf::RunResult r;
    r.ok = false;
    return r;
  }
  g->observe("f", [&](const gf::Packet& p) { out.push_back(p); });
  return g->run();
}

}  // namespace

TEST(RosbagSource, ReadsRawAndCompressedImagesAndSkipsBrokenOnes) {
  const fs::path dir = fs::temp_directory_path() / ("gf_bag_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const std::string bag_path = (dir / "s.bag").string();
  {
    rosbag::Bag bag(bag_path, rosbag::bagmode::Write);
    bag.write("/camera/image", ros::Time(10.0), raw("bgr8", 3, 10, 20, 30, 10.0));
    bag.write("/camera/image", ros::Time(10.1), raw("rgb8", 3, 30, 20, 10, 10.1));   // same colour as frame 0
    bag.write("/camera/image", ros::Time(10.2), raw("mono8", 1, 77, 0, 0, 10.2));
    sensor_msgs::Image short_data = raw("bgr8", 3, 1, 2, 3, 10.3);
    short_data.data.resize(10);
    bag.write("/camera/image", ros::Time(10.3), short_data);
    bag.write("/camera/image", ros::Time(10.4), raw("yuv422", 2, 1, 2, 0, 10.4));
    bag.write("/other", ros::Time(10.45), raw("bgr8", 3, 0, 0, 0, 10.45));
    bag.close();
  }
  {
    rosbag::Bag bag(bag_path + ".c.bag", rosbag::bagmode::Write);
    sensor_msgs::CompressedImage c;
    c.header.stamp = ros::Time(5.0);
    c.format = "jpeg";
    cv::imencode(".jpg", cv::Mat(16, 16, CV_8UC3, cv::Scalar(0, 200, 0)), c.data);
    bag.write("/cam/compressed", ros::Time(5.0), c);
    sensor_msgs::CompressedImage broken = c;
    broken.data.assign(50, 0xAB);
    bag.write("/cam/compressed", ros::Time(5.5), broken);
    bag.close();
  }
  std::vector<gf::Packet> out;
  gf::RunResult r = run("threads: 0\nnodes:\n  - {id: bag, type: RosbagSource, params: {path: '" + bag_path +
                            "', topic: /camera/image}, outputs: {FRAME: f}}\n",
                        out);
  ASSERT_TRUE(r.ok) << r.stop_reason;
  ASSERT_EQ(out.size(), 3u) << "short data and an unsupported encoding are reported and skipped";
  const cv::Mat& a = out[0].get<gf::Frame>().bgr;
  const cv::Mat& b = out[1].get<gf::Frame>().bgr;
  EXPECT_EQ(a.at<cv::Vec3b>(2, 3), cv::Vec3b(10, 20, 30));
  EXPECT_EQ(b.at<cv::Vec3b>(2, 3), cv::Vec3b(10, 20, 30)) << "rgb8 is converted to BGR";
  EXPECT_EQ(out[2].get<gf::Frame>().bgr.at<cv::Vec3b>(0, 0), cv::Vec3b(77, 77, 77));
  EXPECT_NEAR(out[1].timestamp(), 0.1, 1e-6) << "header stamps, relative to the first";
  EXPECT_EQ(out[2].seq(), 2u);

  out.clear();
  r = run("threads: 0\nnodes:\n  - {id: bag, type: RosbagSource, params: {path: '" + bag_path +
              ".c.bag'}, outputs: {FRAME: f}}\n",
          out);
  ASSERT_TRUE(r.ok) << r.stop_reason;
  ASSERT_EQ(out.size(), 1u) << "the first image topic is found by itself; the corrupt JPEG is skipped";
  EXPECT_NEAR(out[0].get<gf::Frame>().bgr.at<cv::Vec3b>(8, 8)[1], 200, 6);

  // Not a bag at all.
  std::ofstream(dir / "junk.bag") << "this is not a bag";
  std::string err;
  r = run("nodes:\n  - {id: bag, type: RosbagSource, params: {path: '" + (dir / "junk.bag").string() +
              "'}, outputs: {FRAME: f}}\n",
          out, &err);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(err.find("junk.bag: cannot read the bag: "), std::string::npos) << err;
  fs::remove_all(dir);
}

// `gestureflow compare --dataset X.bag`: a bag of synthetic hands with its label track, two pipelines.
TEST(RosbagSource, CompareReadsABagWithItsLabelTrack) {
  const fs::path dir = fs::temp_directory_path() / ("gf_bag_cmp_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const std::string cli = GF_CLI;
  ASSERT_EQ(std::system((cli + " synth --out " + (dir / "data").string() +
                         " --per-class 2 --persons 1 --width 320 --height 240 --seed 3 --difficulty easy > /dev/null 2>&1")
                            .c_str()),
            0);
  // The manifest's images, in order, as bgr8 messages; their labels as the bag's label track.
  std::ifstream man(dir / "data" / "manifest.csv");
  std::string line;
  std::getline(man, line);
  const std::string bag_path = (dir / "hands.bag").string();
  std::ofstream labels(bag_path + ".labels.csv");
  labels << "frame,label\n";
  int n = 0;
  {
    rosbag::Bag bag(bag_path, rosbag::bagmode::Write);
    while (std::getline(man, line)) {
      const std::string file = line.substr(0, line.find(','));
      const std::string label = line.substr(line.find(',') + 1, line.find(',', line.find(',') + 1) - line.find(',') - 1);
      const cv::Mat img = cv::imread((dir / "data" / file).string());
      ASSERT_FALSE(img.empty()) << file;
      sensor_msgs::Image m;
      m.header.stamp = ros::Time(1.0 + 0.1 * n);
      m.width = static_cast<std::uint32_t>(img.cols);
      m.height = static_cast<std::uint32_t>(img.rows);
      m.encoding = "bgr8";
      m.step = static_cast<std::uint32_t>(img.cols * 3);
      m.data.assign(img.data, img.data + img.total() * 3);
      bag.write("/camera/image_raw", m.header.stamp, m);
      labels << n << "," << label << "\n";
      ++n;
    }
    bag.close();
  }
  labels.close();
  ASSERT_EQ(n, 12);
  const std::string pipes = std::string(GF_SOURCE_DIR) + "/pipelines/";
  const std::string json = (dir / "r.json").string();
  ASSERT_EQ(std::system((cli + " compare --dataset " + bag_path + " " + pipes + "p2_rules.yaml " + pipes +
                         "p1_tips_rule_digits.yaml --json " + json + " > " + (dir / "out.txt").string() + " 2>&1")
                            .c_str()),
            0);
  std::ifstream in(json);
  const std::string r((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(r.find("\"source\": \"RosbagSource\""), std::string::npos) << r.substr(0, 600);
  EXPECT_NE(r.find("\"frames\": 12"), std::string::npos) << r.substr(0, 600);
  EXPECT_NE(r.find("\"labeled\": 12"), std::string::npos);
  EXPECT_NE(r.find("\"matched_by\": \"source and frame\""), std::string::npos);
  fs::remove_all(dir);
}
