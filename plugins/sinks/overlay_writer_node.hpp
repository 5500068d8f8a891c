#pragma once
// OverlayWriter — writes the annotated frames (overlay_draw.hpp: mask outline, contour, hull, fingertips, box,
// gesture and score, truth, command, fps) to a video (.avi as MJPG, .mp4, .mkv) or, for any other path, to a
// folder of PNGs named frame_<seq>.png.
//
// Inputs:  FRAME (Frame); MASK, REGIONS, FEATURES, GESTURE, COMMAND, SIDE (all optional)
// Params:  path string (required), fps double [0, 1000] = 0 (0 = from the frame timestamps),
//          show_truth bool = true, annotate bool = true (false: write FRAME as it comes, e.g. a Mosaic),
//          show bool = false (also show the frames live in a window: `gestureflow run --show`)
//
//   - id: overlay
//     type: OverlayWriter
//     params: {path: out/overlay.avi}
//     inputs: {FRAME: frames, MASK: mask, GESTURE: gesture}
#include <memory>

#include "gf/media.hpp"

#include "gf/param_schema.hpp"
#include "overlay_draw.hpp"

namespace gf {

struct OverlayWriterParams {
  std::string path;
  double fps = 0;
  bool show_truth = true;
  bool annotate = true;
  bool show = false;
  static const ParamSchema<OverlayWriterParams>& schema();
};

class OverlayWriterNode : public Node {
 public:
  static NodeSpec spec();
  Status open(const Params& p) override;
  Status process(ProcessContext& ctx) override;
  Status close() override;

 private:
  std::string path_;
  bool video_ = false, show_truth_ = true, annotate_ = true, show_ = false;
  std::string title_;
  double fps_ = 0, first_ts_ = -1;
  std::unique_ptr<media::VideoWriter> writer_;
  cv::Size frame_size_;
  FpsMeter meter_;
  std::uint64_t written_ = 0;
};

}  // namespace gf
