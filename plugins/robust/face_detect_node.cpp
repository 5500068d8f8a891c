#include "face_detect_node.hpp"

#include <algorithm>
#include <filesystem>

#include <opencv2/imgproc.hpp>

namespace gf::robust {

const ParamSchema<FaceDetectParams>& FaceDetectParams::schema() {
  static const auto s = ParamSchema<FaceDetectParams>::build([](auto& d) {
    using P = FaceDetectParams;
    d.field(&P::cascade, "cascade", "cascade XML file (empty: Debian opencv-data's lbpcascade_frontalface_improved.xml, else its Haar one)");
    d.field(&P::max_width, "max_width", "detect on the frame scaled down to this width (px)").range(64, 4096);
    d.field(&P::min_size, "min_size", "smallest face, as a share of the image height").range(0.02, 1);
    d.field(&P::every, "every", "detect every n-th frame, keep the boxes in between").range(1, 1000);
    d.field(&P::neighbours, "neighbours", "the cascade's minNeighbors: higher = fewer false faces").range(1, 50);
  });
  return s;
}

NodeSpec FaceDetectNode::spec() {
  NodeSpec s;
  s.type = "FaceDetect";
  s.summary = "faces by OpenCV's cascade detector (Debian opencv-data), on a scaled-down frame";
  s.doc = "Finds frontal faces so that skin stages can learn the person's skin from them and leave them (and the neck "
          "below) out of the hand candidates. The default cascade is Debian's opencv-data "
          "lbpcascade_frontalface_improved.xml (the Haar frontal-face one when that is missing); faces under min_size of the image height are not looked for; `every` trades latency for freshness on video.";
  s.input(kFrame).output(kFaces).params_from(FaceDetectParams::schema());
  s.example = "- id: faces\n  type: FaceDetect\n  inputs: {FRAME: frames}\n  outputs: {FACES: faces}";
  return s;
}

Status FaceDetectNode::open(const Params& params) {
  p_ = FaceDetectParams::schema().read(params);
  std::string path = p_.cascade;
  if (path.empty()) {
    for (auto& c : default_cascade_paths())
      if (std::filesystem::exists(c)) {
        path = c;
        break;
      }
    if (path.empty()) {
      std::string m = "no face cascade: install Debian's opencv-data (apt-get install opencv-data) or set 'cascade'; looked in";
      for (auto& c : default_cascade_paths()) m += " " + c;
      return Status::error(m);
    }
  }
  bool ok = false;
  try {
    ok = cascade_.load(path);
  } catch (const cv::Exception&) {
    ok = false;
  }
  if (!ok || cascade_.empty()) return Status::error("param 'cascade': " + path + " is not an OpenCV cascade file");
  return Status::ok();
}

Status FaceDetectNode::process(ProcessContext& ctx) {
  const cv::Mat& bgr = ctx.in(kFrame).bgr;
  if (n_++ % p_.every == 0) {
    last_.clear();
    const double k = bgr.cols > p_.max_width ? static_cast<double>(p_.max_width) / bgr.cols : 1.0;
    cv::cvtColor(bgr, gray_, cv::COLOR_BGR2GRAY);
    if (k < 1) cv::resize(gray_, small_, cv::Size(), k, k, cv::INTER_AREA);
    cv::Mat& small = k < 1 ? small_ : gray_;
    cv::equalizeHist(small, small);
    const int min_px = std::max(12, static_cast<int>(p_.min_size * small.rows));
    std::vector<cv::Rect> found;
    if (small.rows >= min_px) cascade_.detectMultiScale(small, found, 1.15, p_.neighbours, 0, cv::Size(min_px, min_px));
    for (auto& f : found)
      last_.emplace_back(static_cast<int>(f.x / k), static_cast<int>(f.y / k), static_cast<int>(f.width / k),
                         static_cast<int>(f.height / k));
  }
  Faces out;
  out.boxes = last_;
  ctx.emit(kFaces, std::move(out));
  return Status::ok();
}

}  // namespace gf::robust
