// The source nodes on fixtures the tests make themselves, and on the real dataset where ../shared has it.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <set>
#include <thread>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "gf/dataset.hpp"
#include "io_env.hpp"

namespace fs = std::filesystem;
using namespace gf;
using gf::test::TempDir;

namespace {

cv::Mat solid(int w, int h, int v) { return cv::Mat(h, w, CV_8UC3, cv::Scalar(v, v / 2, 255 - v)); }

// DIR/<label>/IMG_<n>.png: 3 labels, 4 images each (image numbers as in the sign-language set: 10 per person),
// one large image, one mask, one corrupt file.
void make_folder(const fs::path& root) {
  int n = 1000;
  for (std::string label : {"0", "1", "2"}) {
    fs::create_directories(root / label);
    for (int i = 0; i < 4; ++i, n += 3) {
      const std::string name = "IMG_" + std::to_string(n);
      cv::imwrite((root / label / (name + ".png")).string(), solid(label == "2" && i == 0 ? 900 : 40, 30, 10 * i));
    }
  }
  cv::Mat mask = cv::Mat::zeros(30, 40, CV_8UC1);
  cv::rectangle(mask, cv::Rect(5, 5, 10, 10), cv::Scalar(255), cv::FILLED);
  cv::imwrite((root / "1" / "IMG_1012.mask.png").string(), mask);
  gf::test::write_bytes((root / "1" / "IMG_9999.png").string(), "not a png at all");
  gf::test::write_bytes((root / "notes.txt").string(), "ignored");
}

std::string folder_graph(const std::string& path, const std::string& extra = "") {
  return "threads: 0\nnodes:\n  - id: data\n    type: ImageFolderSource\n    params: {path: '" + path + "'" + extra +
         "}\n    outputs: {FRAME: frames}\n  - {id: sink, type: FrameCounter, inputs: {FRAME: frames}}\n";
}

struct Seen {
  std::vector<std::uint64_t> seq;
  std::vector<std::string> labels, sources;
  std::vector<cv::Size> sizes;
  std::vector<std::uint64_t> sums;  // a checksum of each frame's pixels
  int masks = 0;
};

Seen run_folder(const std::string& yaml, RunResult* result = nullptr) {
  Seen s;
  RunResult r = gf::test::run_yaml(yaml, nullptr, {{"frames", [&](const Packet& p) {
                                                      const Frame& f = p.get<Frame>();
                                                      s.seq.push_back(p.seq());
                                                      s.labels.push_back(f.label.value_or("?"));
                                                      s.sources.push_back(f.source);
                                                      s.sizes.push_back(f.bgr.size());
                                                      s.masks += !f.truth_mask.empty();
                                                      s.sums.push_back(static_cast<std::uint64_t>(cv::sum(f.bgr)[0] + 7 * cv::sum(f.bgr)[2]));
                                                    }}});
  EXPECT_TRUE(r.ok) << r.stop_reason;
  if (result) *result = r;
  return s;
}

}  // namespace

TEST(ImageFolderSource, ReadsEveryImageWithLabelsMasksAndSkipsCorruptFiles) {
  TempDir d("folder");
  make_folder(d.path);
  Seen s = run_folder(folder_graph(d.str()));
  ASSERT_EQ(s.seq.size(), 12u) << "13 image files, one corrupt";
  EXPECT_EQ(std::count(s.labels.begin(), s.labels.end(), "1"), 4);
  EXPECT_EQ(s.masks, 1);
  EXPECT_EQ(std::count(s.sizes.begin(), s.sizes.end(), cv::Size(900, 30)), 1) << "any size is read as it is";
  // The corrupt file keeps its place in the sequence: a gap, not a renumbering.
  std::set<std::uint64_t> seqs(s.seq.begin(), s.seq.end());
  EXPECT_EQ(seqs.size(), 12u);
  EXPECT_EQ(*seqs.rbegin(), 12u);
}

TEST(ImageFolderSource, ParallelDecodingGivesTheSameFramesInTheSameOrder) {
  // 60 images of varied size (small and large ones finish out of order on the decode threads), a corrupt one in
  // the middle and a mask: every decode_threads value emits exactly what one at a time does.
  TempDir d("folder_par");
  make_folder(d.path);
  for (int i = 0; i < 48; ++i)
    cv::imwrite((d.path / "2" / ("IMG_2" + std::to_string(100 + i) + ".png")).string(),
                solid(i % 5 == 0 ? 1200 : 20 + i, 30 + (i % 7) * 40, 5 * i));
  std::vector<Seen> runs;
  for (const char* threads : {"1", "3", "0"})
    runs.push_back(run_folder(folder_graph(d.str(), std::string(", decode_threads: ") + threads)));
  ASSERT_EQ(runs[0].seq.size(), 60u) << "61 image files, one corrupt";
  for (std::size_t k = 1; k < runs.size(); ++k) {
    SCOPED_TRACE(k);
    EXPECT_EQ(runs[k].seq, runs[0].seq);
    EXPECT_EQ(runs[k].sources, runs[0].sources);
    EXPECT_EQ(runs[k].labels, runs[0].labels);
    EXPECT_EQ(runs[k].sizes, runs[0].sizes);
    EXPECT_EQ(runs[k].masks, runs[0].masks);
    EXPECT_EQ(runs[k].sums, runs[0].sums);
  }
  // A limit stops the decoding ahead too: exactly that many frames.
  Seen lim = run_folder(folder_graph(d.str(), ", decode_threads: 4, limit: 7"));
  EXPECT_EQ(lim.seq.size(), 7u);
}

TEST(ImageFolderSource, ClassesAliasesAndMaxSide) {
  TempDir d("folder2");
  make_folder(d.path);
  Seen s = run_folder(folder_graph(d.str(), ", classes: ['2', '0'], aliases: ['0=fist', '2=two'], max_side: 100"));
  ASSERT_EQ(s.seq.size(), 8u);
  EXPECT_EQ(std::count(s.labels.begin(), s.labels.end(), "fist"), 4);
  EXPECT_EQ(std::count(s.labels.begin(), s.labels.end(), "two"), 4);
  for (auto& z : s.sizes) EXPECT_LE(std::max(z.width, z.height), 100);
}

// mirror: true (train/compare --augment mirror) emits each image, then the same image mirrored left to right with its
// label and its mirrored mask, as the next sequence number; a corrupt file leaves a gap of two. The same with the
// decoding ahead on threads.
TEST(ImageFolderSource, MirrorEmitsEveryImageThenItsMirrorWithTheMirroredMask) {
  TempDir d("folder_mirror");
  int n = 1000;
  for (std::string label : {"0", "1"}) {
    fs::create_directories(d.path / label);
    for (int i = 0; i < 3; ++i, ++n) {
      cv::Mat img(24, 40, CV_8UC3);
      for (int x = 0; x < img.cols; ++x) img.col(x).setTo(cv::Scalar(6 * x, 100 + i, 250 - 6 * x));  // not symmetric
      const std::string name = "IMG_" + std::to_string(n);
      cv::imwrite((d.path / label / (name + ".png")).string(), img);
      cv::Mat mask = cv::Mat::zeros(img.size(), CV_8UC1);
      cv::rectangle(mask, cv::Rect(2, 3, 8 + i, 6), cv::Scalar(255), cv::FILLED);  // on the left
      cv::imwrite((d.path / label / (name + ".mask.png")).string(), mask);
    }
  }
  gf::test::write_bytes((d.path / "1" / "IMG_1001b.png").string(), "not a png at all");  // first in label 1's order
  for (const char* threads : {"1", "3"}) {
    SCOPED_TRACE(threads);
    std::vector<std::uint64_t> seq;
    std::vector<Frame> frames;
    RunResult r = gf::test::run_yaml(folder_graph(d.str(), std::string(", mirror: true, decode_threads: ") + threads), nullptr,
                                     {{"frames", [&](const Packet& p) {
                                         const Frame& f = p.get<Frame>();
                                         seq.push_back(p.seq());
                                         frames.push_back(Frame{f.bgr.clone(), f.source, f.label, f.truth_mask.clone()});
                                       }}});
    ASSERT_TRUE(r.ok) << r.stop_reason;
    ASSERT_EQ(frames.size(), 12u) << "6 images, each twice; the corrupt file skipped";
    for (std::size_t k = 0; k < frames.size(); k += 2) {
      SCOPED_TRACE(frames[k].source);
      const Frame &a = frames[k], &m = frames[k + 1];
      EXPECT_EQ(seq[k + 1], seq[k] + 1);
      EXPECT_EQ(seq[k] % 2, 0u);
      EXPECT_EQ(m.source, a.source + "#mirror");
      EXPECT_EQ(m.label, a.label);
      cv::Mat flipped;
      cv::flip(a.bgr, flipped, 1);
      EXPECT_EQ(cv::norm(m.bgr, flipped, cv::NORM_INF), 0);
      EXPECT_GT(cv::norm(a.bgr, m.bgr, cv::NORM_INF), 0);  // the original is not flipped too
      ASSERT_FALSE(m.truth_mask.empty());
      cv::flip(a.truth_mask, flipped, 1);
      EXPECT_EQ(cv::norm(m.truth_mask, flipped, cv::NORM_INF), 0);
      EXPECT_GT(cv::countNonZero(m.truth_mask.colRange(20, 40)), 0);  // now on the right
    }
    EXPECT_EQ(seq.back(), 13u) << "7 files: the corrupt one's two numbers are a gap";
  }
}

TEST(Dataset, SplitsAreDeterministicDisjointAndKeepPersonsTogether) {
  TempDir d("split");
  make_folder(d.path);
  DatasetOptions o;
  o.group_regex = "IMG_(\\d+)";
  o.group_size = 10;
  o.group_origin = 1000;
  o.split_by = "group";
  o.test_fraction = 0.5;
  o.seed = 3;
  o.split = "train";
  Dataset train = load_dataset(d.str(), o);
  o.split = "test";
  Dataset test = load_dataset(d.str(), o);
  o.split = "all";
  Dataset all = load_dataset(d.str(), o);
  EXPECT_EQ(train.items.size() + test.items.size(), all.items.size());
  std::set<std::string> train_groups, test_groups;
  for (auto& it : train.items) train_groups.insert(it.group);
  for (auto& it : test.items) test_groups.insert(it.group);
  for (auto& g : train_groups) EXPECT_EQ(test_groups.count(g), 0u) << "person " << g << " on both sides";
  EXPECT_EQ(all.groups, 5u) << "IMG_1000..1033 in persons of 10, and the corrupt IMG_9999";
  o.split = "train";
  EXPECT_EQ(load_dataset(d.str(), o).items.size(), train.items.size()) << "same seed, same split";
  o.split_by = "seed";
  o.seed = 11;
  Dataset by_hash = load_dataset(d.str(), o);
  EXPECT_GT(by_hash.items.size(), 0u);
}

TEST(Dataset, ManifestsCsvAndYaml) {
  TempDir d("manifest");
  make_folder(d.path);
  std::ofstream(d.path / "m.csv") << "path,label,mask,person\n"
                                     "1/IMG_1012.png,one,1/IMG_1012.mask.png,p1\n"
                                     "\"0/IMG_1000.png\",zero,,p2\n"
                                     "missing.png,zero,,p3\n";
  Seen s = run_folder(folder_graph(d.str("m.csv")));
  ASSERT_EQ(s.seq.size(), 2u) << "the missing file is reported and skipped";
  EXPECT_EQ(s.masks, 1);
  std::ofstream(d.path / "m.yaml") << "items:\n  - {path: 0/IMG_1000.png, label: zero, group: a}\n"
                                      "  - {path: 2/IMG_1024.png, label: two, session: b}\n";
  Dataset ds = load_dataset(d.str("m.yaml"), {});
  ASSERT_EQ(ds.items.size(), 2u);
  EXPECT_EQ(ds.items[1].group, "b");
  EXPECT_EQ(ds.labels, (std::vector<std::string>{"zero", "two"}));
}

TEST(Dataset, ErrorsNameTheFileAndLine) {
  TempDir d("dserr");
  make_folder(d.path);
  fs::create_directories(d.path / "7");
  auto err = [&](const std::string& path, DatasetOptions o = {}) {
    try {
      load_dataset(path, o);
    } catch (const DatasetError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(err(d.str("nope")), d.str("nope") + ": no such dataset folder or manifest");
  DatasetOptions o;
  o.classes = {"0", "9"};
  EXPECT_EQ(err(d.str(), o), d.str() + ": class '9' is not in the dataset (it has: 0, 1, 2, 7)");
  o.classes = {"7"};
  EXPECT_EQ(err(d.str(), o), d.str() + ": class '7' has no images");
  std::ofstream(d.path / "bad.csv") << "file,label\nx.png,1\n";
  EXPECT_EQ(err(d.str("bad.csv")),
            d.str("bad.csv") + ":1: the header has no 'path' column (expected path,label[,mask][,group])");
  std::ofstream(d.path / "short.csv") << "path,label\nx.png,1\ny.png\n";
  EXPECT_EQ(err(d.str("short.csv")), d.str("short.csv") + ":3: expected 2 fields, got 1");
  o = {};
  o.split = "test";
  o.split_by = "group";
  EXPECT_NE(err(d.str(), o).find("split by group needs a person/session for every image"), std::string::npos);
  EXPECT_EQ(gf::parse_aliases("0=fist, 5 = five").at("5"), "five");
  EXPECT_THROW(gf::parse_aliases("0:fist"), DatasetError);
}

TEST(ImageFolderSource, OpenErrorNamesTheDataset) {
  test::load_plugins();
  GraphConfig cfg = test::config(folder_graph("/nonexistent/dataset"));
  Diagnostics diag;
  EXPECT_EQ(Graph::create(cfg, Registry::global(), diag), nullptr);
  EXPECT_NE(diag.str().find("node 'data' (ImageFolderSource): open failed: /nonexistent/dataset: no such dataset "
                            "folder or manifest"),
            std::string::npos)
      << diag.str();
}

namespace {
// A 40-frame MJPG video; frame i is grey level 5*i; labels change every 10 frames.
std::string make_video(const TempDir& d, int frames = 40) {
  const std::string path = d.str("clip.avi");
  cv::VideoWriter w(path, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 20, cv::Size(64, 48));
  EXPECT_TRUE(w.isOpened());
  for (int i = 0; i < frames; ++i) w.write(cv::Mat(48, 64, CV_8UC3, cv::Scalar::all(5 * i)));
  w.release();
  std::ofstream(path + ".labels.csv") << "frame,label\n0,a\n10,b\n20,\n30,c\n";
  return path;
}
}  // namespace

TEST(VideoFileSource, ReadsEveryFrameWithTimestampsAndLabels) {
  TempDir d("video");
  const std::string path = make_video(d);
  std::vector<double> ts;
  std::vector<std::string> labels;
  std::vector<double> grey;
  RunResult r = test::run_yaml(
      "threads: 0\nnodes:\n  - {id: v, type: VideoFileSource, params: {path: '" + path +
          "'}, outputs: {FRAME: f}}\n  - {id: s, type: FrameCounter, inputs: {FRAME: f}}\n",
      nullptr, {{"f", [&](const Packet& p) {
                   ts.push_back(p.timestamp());
                   labels.push_back(p.get<Frame>().label.value_or("-"));
                   grey.push_back(cv::mean(p.get<Frame>().bgr)[0]);
                 }}});
  ASSERT_TRUE(r.ok) << r.stop_reason;
  ASSERT_EQ(ts.size(), 40u);
  EXPECT_NEAR(ts[20], 1.0, 1e-6) << "timestamps from the file (20 fps)";
  EXPECT_EQ(labels[5], "a");
  EXPECT_EQ(labels[15], "b");
  EXPECT_EQ(labels[25], "-") << "an empty label in the track means unlabeled";
  EXPECT_EQ(labels[39], "c");
  EXPECT_NEAR(grey[30], 150, 4);
}

TEST(VideoFileSource, CorruptAndTruncatedVideos) {
  TempDir d("badvideo");
  gf::test::write_bytes(d.str("garbage.avi"), std::string(5000, 'x'));
  test::load_plugins();
  Diagnostics diag;
  GraphConfig cfg = test::config("nodes:\n  - {id: v, type: VideoFileSource, params: {path: '" + d.str("garbage.avi") +
                                 "'}, outputs: {FRAME: f}}\n");
  EXPECT_EQ(Graph::create(cfg, Registry::global(), diag), nullptr);
  EXPECT_NE(diag.str().find("garbage.avi: cannot open the video"), std::string::npos) << diag.str();
  // A recording cut in half: the frames before the cut are delivered, the run ends normally.
  const std::string path = make_video(d, 60);
  const auto size = fs::file_size(path);
  fs::resize_file(path, size / 2);
  std::size_t n = 0;
  RunResult r = test::run_yaml("threads: 0\nnodes:\n  - {id: v, type: VideoFileSource, params: {path: '" + path +
                                   "', labels: none}, outputs: {FRAME: f}}\n",
                               nullptr, {{"f", [&](const Packet&) { ++n; }}});
  EXPECT_TRUE(r.ok) << r.stop_reason;
  EXPECT_GT(n, 10u);
  EXPECT_LT(n, 60u);
}

TEST(CameraSource, ALostCameraIsRetriedThenReported) {
  TempDir d("camera");
  const std::string path = make_video(d, 15);
  test::load_plugins();
  GraphConfig cfg = test::config("threads: 2\nnodes:\n  - {id: cam, type: CameraSource, params: {device: '" + path +
                                 "', reconnect_timeout: 0.6}, outputs: {FRAME: f}}\n"
                                 "  - {id: s, type: Identity, inputs: {IN: f}, outputs: {OUT: g}}\n");
  Diagnostics diag;
  auto g = Graph::create(cfg, Registry::global(), diag);
  ASSERT_TRUE(g) << diag.str();
  fs::remove(path);  // the device goes away; the open handle still delivers what it has
  std::size_t n = 0;
  g->observe("g", [&](const Packet&) { ++n; });
  auto t0 = std::chrono::steady_clock::now();
  RunResult r = g->run();
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_FALSE(r.ok);
  const GraphStats st = g->stats();
  EXPECT_EQ(st.streams[0].pushed, 15u) << "every frame the device had was read";
  EXPECT_EQ(n + st.streams[0].dropped, 15u) << "latest: delivered or dropped, nothing lost silently";
  EXPECT_NE(r.stop_reason.find("node 'cam' (CameraSource) failed on frame"), std::string::npos) << r.stop_reason;
  // "lost: no frame for 0.6 s after 3 reconnect attempts" (the figures depend on the machine's timing).
  EXPECT_NE(r.stop_reason.find("lost: no frame for "), std::string::npos) << r.stop_reason;
  EXPECT_NE(r.stop_reason.find(" reconnect attempts"), std::string::npos) << r.stop_reason;
  EXPECT_LT(took, 5.0);
  EXPECT_EQ(st.streams[0].policy, QueuePolicy::Latest) << "a camera defaults to latest";
}

namespace {

// A camera on the network: an HTTP server on a free loopback port that serves `frames` JPEGs as an MJPEG stream
// (multipart/x-mixed-replace, as IP cameras do) on its first connection and then goes silent with the connection
// open; every later connection is accepted and never answered (a camera that hangs).
class HangingMjpegServer {
 public:
  explicit HangingMjpegServer(int frames) : frames_(frames) {
    fd_ = socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a);
    socklen_t n = sizeof a;
    getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &n);
    port_ = ntohs(a.sin_port);
    listen(fd_, 8);
    thread_ = std::thread([this] { serve(); });
  }
  ~HangingMjpegServer() {
    quit_ = true;
    shutdown(fd_, SHUT_RDWR);
    thread_.join();
    for (int c : clients_) ::close(c);
    ::close(fd_);
  }
  std::string url() const { return "http://127.0.0.1:" + std::to_string(port_) + "/video.mjpg"; }
  int connections() const { return connections_; }

 private:
  void serve() {
    for (;;) {
      const int c = accept(fd_, nullptr, nullptr);
      if (c < 0 || quit_) {
        if (c >= 0) ::close(c);
        return;
      }
      clients_.push_back(c);
      if (connections_++ > 0 || frames_ == 0) continue;  // accepted, never answered
      char req[4096];
      (void)!recv(c, req, sizeof req, 0);
      send_all(c, "HTTP/1.0 200 OK\r\nContent-Type: multipart/x-mixed-replace;boundary=gfframe\r\n\r\n");
      for (int i = 0; i < frames_; ++i) {
        std::vector<uchar> jpg;
        cv::imencode(".jpg", solid(160, 120, 20 * (i % 10)), jpg);
        send_all(c, "--gfframe\r\nContent-Type: image/jpeg\r\nContent-Length: " + std::to_string(jpg.size()) + "\r\n\r\n");
        send_all(c, std::string(jpg.begin(), jpg.end()) + "\r\n");
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
      // ... and nothing more: the connection stays open, as a camera that froze.
    }
  }
  static void send_all(int c, const std::string& s) {
    for (std::size_t off = 0; off < s.size();) {
      const ssize_t k = ::send(c, s.data() + off, s.size() - off, MSG_NOSIGNAL);
      if (k <= 0) return;
      off += static_cast<std::size_t>(k);
    }
  }
  int frames_, fd_ = -1, port_ = 0;
  std::atomic<int> connections_{0};
  std::atomic<bool> quit_{false};
  std::vector<int> clients_;
  std::thread thread_;
};

}  // namespace

// A URL whose server accepts and never answers: open() gives up after open_timeout with a clear error, instead of
// blocking for good.
TEST(CameraSource, AUrlWhoseServerNeverAnswersFailsAfterOpenTimeout) {
  test::load_plugins();
  HangingMjpegServer server(0);
  GraphConfig cfg = test::config("nodes:\n  - {id: cam, type: CameraSource, params: {device: '" + server.url() +
                                 "', open_timeout: 1}, outputs: {FRAME: f}}\n");
  Diagnostics diag;
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(Graph::create(cfg, Registry::global(), diag), nullptr);
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_GE(server.connections(), 1);
  EXPECT_LT(took, 4.0) << "open_timeout 1 s";
  EXPECT_NE(diag.str().find("cannot open camera '" + server.url() + "': no stream within 1.0 s (open_timeout)"), std::string::npos)
      << diag.str();
}

// A network camera that freezes mid-stream (its connection open, no more bytes): the read gives up after
// read_timeout, the camera is reconnected (the server now never answers) and after reconnect_timeout the node fails;
// every frame it sent was delivered first.
TEST(CameraSource, AStreamThatGoesSilentIsReadTimedOutRetriedThenReported) {
  test::load_plugins();
  HangingMjpegServer server(25);
  GraphConfig cfg = test::config("threads: 2\nnodes:\n  - {id: cam, type: CameraSource, params: {device: '" + server.url() +
                                 "', open_timeout: 1, read_timeout: 1, reconnect_timeout: 2}, outputs: {FRAME: f}}\n"
                                 "  - {id: s, type: Identity, inputs: {IN: f}, outputs: {OUT: g}}\n");
  Diagnostics diag;
  auto g = Graph::create(cfg, Registry::global(), diag);
  ASSERT_TRUE(g) << diag.str();
  const auto t0 = std::chrono::steady_clock::now();
  RunResult r = g->run();
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.stop_reason.find("node 'cam' (CameraSource) failed on frame"), std::string::npos) << r.stop_reason;
  EXPECT_NE(r.stop_reason.find("lost: no frame for "), std::string::npos) << r.stop_reason;
  const GraphStats st = g->stats();
  EXPECT_GE(st.streams[0].pushed, 20u) << "the frames sent before the freeze (the probe may hold back a few)";
  EXPECT_LE(st.streams[0].pushed, 25u);
  EXPECT_GE(server.connections(), 2) << "reconnected";
  EXPECT_LT(took, 8.0) << "1 s read timeout + 2 s reconnect_timeout (+ one 1 s open timeout in flight)";
}

TEST(CameraSource, MissingDeviceIsAClearOpenError) {
  test::load_plugins();
  GraphConfig cfg = test::config(
      "nodes:\n  - {id: cam, type: CameraSource, params: {device: /dev/video_nonexistent}, outputs: {FRAME: f}}\n");
  Diagnostics diag;
  EXPECT_EQ(Graph::create(cfg, Registry::global(), diag), nullptr);
  EXPECT_NE(diag.str().find("cannot open camera '/dev/video_nonexistent'"), std::string::npos) << diag.str();
}

TEST(CameraSource, AMissingIndexFailsAtOnceAndListsTheDevicesPresent) {
  test::load_plugins();
  // /dev/video97 is not on this machine (nor on CI): the error comes before OpenCV tries its backends.
  ASSERT_FALSE(std::filesystem::exists("/dev/video97"));
  GraphConfig cfg = test::config("nodes:\n  - {id: cam, type: CameraSource, params: {device: '97'}, outputs: {FRAME: f}}\n");
  Diagnostics diag;
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(Graph::create(cfg, Registry::global(), diag), nullptr);
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(took, 1.0);
  EXPECT_NE(diag.str().find("cannot open camera '97': /dev/video97 does not exist; "), std::string::npos) << diag.str();
  EXPECT_TRUE(diag.str().find("devices present: /dev/video") != std::string::npos ||
              diag.str().find("no camera devices present") != std::string::npos)
      << diag.str();
}

TEST(RealData, SignLanguageDigitsEndToEnd) {
  const std::string data = gf::test::shared_data();
  if (data.empty()) GTEST_SKIP() << "../shared/data is absent (a user's clone): real-data test skipped";
  const std::string ds = data + "/sign-language-digits/Dataset";
  Seen s = run_folder(folder_graph(ds));
  EXPECT_EQ(s.seq.size(), 2062u);
  EXPECT_EQ(std::count(s.sizes.begin(), s.sizes.end(), cv::Size(3024, 3024)), 3);
  EXPECT_EQ(std::count(s.sizes.begin(), s.sizes.end(), cv::Size(100, 100)), 2059);
  std::set<std::string> labels(s.labels.begin(), s.labels.end());
  EXPECT_EQ(labels.size(), 10u);
}
