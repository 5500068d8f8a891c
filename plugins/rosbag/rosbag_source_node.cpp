#include "rosbag_source_node.hpp"

#include <filesystem>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>

#include "gf/label_track.hpp"
#include "gf/log.hpp"
#include "gf/param_schema.hpp"

namespace gf {

namespace {
struct RosbagSourceParams {
  std::string path, topic, labels;
  long long limit = 0;
  static const ParamSchema<RosbagSourceParams>& schema() {
    static const auto s = ParamSchema<RosbagSourceParams>::build([](auto& d) {
      using P = RosbagSourceParams;
      d.field(&P::path, "path", "ROS 1 bag file").require();
      d.field(&P::topic, "topic", "image topic (empty = the first sensor_msgs/Image or CompressedImage topic)");
      d.field(&P::labels, "labels", "label track CSV 'frame,label'; empty = <path>.labels.csv if it exists; 'none'");
      d.field(&P::limit, "limit", "read at most this many frames (0 = all)").range(0, 1e12);
    });
    return s;
  }
};
constexpr Out<Frame> kFrame{"FRAME", "decoded image"};
}  // namespace

struct RosbagSourceNode::State {
  rosbag::Bag bag;
  std::unique_ptr<rosbag::View> view;
  rosbag::View::iterator it;
  std::string path, topic;
  LabelTrack labels;
  long long index = 0, limit = 0, skipped = 0;
  double t0 = -1;
};

RosbagSourceNode::RosbagSourceNode() : st_(std::make_unique<State>()) {}
RosbagSourceNode::~RosbagSourceNode() = default;

NodeSpec RosbagSourceNode::spec() {
  NodeSpec s;
  s.type = "RosbagSource";
  s.summary = "Frames from a ROS 1 bag (sensor_msgs/Image or CompressedImage)";
  s.doc = "Reads one image topic (default: the first in the bag). Undecodable messages are reported and skipped.";
  s.blocking_io = true;
  gf::SourceUriSpec uri;
  uri.schemes = {"bag"};
  uri.extensions = {".bag"};
  s.opens(uri);
  s.output(kFrame).params_from(RosbagSourceParams::schema());
  s.example = "- id: bag\n  type: RosbagSource\n  params: {path: session.bag, topic: /camera/image_raw}\n  outputs: {FRAME: frames}";
  return s;
}

static bool is_image_type(const std::string& t) {
  return t == "sensor_msgs/Image" || t == "sensor_msgs/CompressedImage";
}

Status RosbagSourceNode::open(const Params& p) {
  State& S = *st_;
  const RosbagSourceParams cfg = RosbagSourceParams::schema().read(p);
  S.path = cfg.path;
  S.topic = cfg.topic;
  S.limit = cfg.limit;
  if (!std::filesystem::exists(S.path)) return Status::error(S.path + ": no such bag file");
  try {
    S.bag.open(S.path, rosbag::bagmode::Read);
  } catch (const std::exception& e) {
    return Status::error(S.path + ": cannot read the bag: " + e.what());
  }
  std::string topics;
  {
    rosbag::View all(S.bag);
    for (const rosbag::ConnectionInfo* c : all.getConnections()) {
      topics += (topics.empty() ? "" : ", ") + c->topic + " (" + c->datatype + ")";
      if (S.topic.empty() && is_image_type(c->datatype)) S.topic = c->topic;
    }
  }
  if (S.topic.empty()) return Status::error(S.path + ": no image topic in the bag (it has: " + (topics.empty() ? "none" : topics) + ")");
  S.view = std::make_unique<rosbag::View>(S.bag, rosbag::TopicQuery(S.topic));
  if (S.view->size() == 0)
    return Status::error(S.path + ": topic '" + S.topic + "' has no messages (the bag has: " + topics + ")");
  S.it = S.view->begin();
  std::string lp = cfg.labels;
  if (lp.empty() && std::filesystem::exists(S.path + ".labels.csv")) lp = S.path + ".labels.csv";
  if (!lp.empty() && lp != "none") {
    try {
      S.labels = LabelTrack::load(lp);
    } catch (const std::exception& e) {
      return Status::error(e.what());
    }
  }
  log().info("bag {}: topic {} ({} messages)", S.path, S.topic, S.view->size());
  return Status::ok();
}

// Converts a raw image message to BGR; empty with `why` set when it cannot.
static cv::Mat to_bgr(const sensor_msgs::Image& m, std::string& why) {
  const std::string& e = m.encoding;
  int type = -1;
  if (e == "bgr8" || e == "rgb8") type = CV_8UC3;
  else if (e == "bgra8" || e == "rgba8") type = CV_8UC4;
  else if (e == "mono8" || e == "8UC1") type = CV_8UC1;
  else if (e == "mono16" || e == "16UC1") type = CV_16UC1;
  if (type < 0) {
    why = "unsupported encoding '" + e + "'";
    return {};
  }
  const std::size_t row = static_cast<std::size_t>(m.width) * CV_ELEM_SIZE(type);
  if (m.height == 0 || m.width == 0 || m.step < row || m.data.size() < static_cast<std::size_t>(m.step) * m.height) {
    why = "image data is shorter than width x height";
    return {};
  }
  cv::Mat view(static_cast<int>(m.height), static_cast<int>(m.width), type, const_cast<std::uint8_t*>(m.data.data()),
                m.step);
  cv::Mat out;
  if (e == "bgr8") out = view.clone();
  else if (e == "rgb8") cv::cvtColor(view, out, cv::COLOR_RGB2BGR);
  else if (e == "bgra8") cv::cvtColor(view, out, cv::COLOR_BGRA2BGR);
  else if (e == "rgba8") cv::cvtColor(view, out, cv::COLOR_RGBA2BGR);
  else if (type == CV_8UC1) cv::cvtColor(view, out, cv::COLOR_GRAY2BGR);
  else {
    cv::Mat g;
    view.convertTo(g, CV_8U, 1.0 / 256);
    cv::cvtColor(g, out, cv::COLOR_GRAY2BGR);
  }
  return out;
}

Status RosbagSourceNode::process(ProcessContext& ctx) {
  State& S = *st_;
  while (S.it != S.view->end()) {
    if (S.limit > 0 && S.index >= S.limit) return Status::end_of_stream();
    const rosbag::MessageInstance& mi = *S.it;
    const long long index = S.index++;
    cv::Mat img;
    std::string why;
    double stamp = mi.getTime().toSec();
    try {
      if (auto m = mi.instantiate<sensor_msgs::Image>()) {
        img = to_bgr(*m, why);
        if (!m->header.stamp.isZero()) stamp = m->header.stamp.toSec();
      } else if (auto c = mi.instantiate<sensor_msgs::CompressedImage>()) {
        if (!c->data.empty()) img = cv::imdecode(c->data, cv::IMREAD_COLOR);
        if (img.empty()) why = "compressed image ('" + c->format + "') does not decode";
        if (!c->header.stamp.isZero()) stamp = c->header.stamp.toSec();
      } else {
        why = "message is a " + mi.getDataType() + ", not an image";
      }
    } catch (const std::exception& e) {
      why = std::string("message does not deserialize: ") + e.what();
    }
    ++S.it;
    if (img.empty()) {
      log().warn("{}: {} message {} on {}: {}; skipped", ctx.node_id(), S.path, index, S.topic, why);
      ++S.skipped;
      continue;
    }
    if (S.t0 < 0) S.t0 = stamp;
    Frame f;
    f.bgr = std::move(img);
    f.source = S.path;
    f.label = S.labels.at(index);
    ctx.set_clock(static_cast<std::uint64_t>(index), stamp - S.t0);
    ctx.emit(kFrame, std::move(f));
    return Status::ok();
  }
  return Status::end_of_stream();
}

Status RosbagSourceNode::close() {
  if (st_->skipped) log().warn("bag {}: {} undecodable messages skipped", st_->path, st_->skipped);
  st_->view.reset();
  try {
    st_->bag.close();
  } catch (...) {
  }
  return Status::ok();
}

}  // namespace gf
