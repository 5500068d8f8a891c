#pragma once
// VideoFileSource — the frames of any video OpenCV/FFmpeg decodes, losslessly, with timestamps from the file.
// An optional label track (CSV `frame,label`; by default `<video>.labels.csv` when it exists, as written by
// `gestureflow synth --video`) gives each frame its ground-truth label. A frame that fails to decode is reported
// and skipped; a file that cannot be opened is an error at open.
//
// Outputs: FRAME (Frame)
// Params:  path string (required), labels string = "" (auto; "none" = no labels), limit int = 0 (0 = all)
//
//   - id: video
//     type: VideoFileSource
//     params: {path: recording.avi}
//     outputs: {FRAME: frames}
#include <opencv2/videoio.hpp>

#include "gf/param_schema.hpp"
#include "gf/label_track.hpp"

namespace gf {

struct VideoFileSourceParams {
  std::string path;
  std::string labels;
  long long limit = 0;
  static const ParamSchema<VideoFileSourceParams>& schema();
};

class VideoFileSourceNode : public Node {
 public:
  static constexpr Out<Frame> kFrame{"FRAME", "decoded frame with its label"};
  static NodeSpec spec();
  Status open(const Params& p) override;
  Status process(ProcessContext& ctx) override;
  Status close() override;

 private:
  cv::VideoCapture cap_;
  std::string path_;
  LabelTrack labels_;
  long long n_ = 0, expected_ = 0, limit_ = 0, failures_ = 0;
  double fps_ = 30;
  std::string id_;
};

}  // namespace gf
