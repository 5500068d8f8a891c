#include "overlay_window_node.hpp"

#include "gf/log.hpp"

namespace gf {

const ParamSchema<OverlayWindowParams>& OverlayWindowParams::schema() {
  static const auto s = ParamSchema<OverlayWindowParams>::build([](auto& d) {
    d.field(&OverlayWindowParams::title, "title", "window title");
    d.field(&OverlayWindowParams::show_truth, "show_truth", "draw the ground-truth mask outline and label");
  });
  return s;
}

NodeSpec OverlayWindowNode::spec() {
  NodeSpec s;
  s.type = "OverlayWindow";
  s.summary = "Live window with the overlay; q quits; skipped with a message when there is no display";
  s.doc = "cv::imshow of the same overlay OverlayWriter writes. q or Esc stops the graph (like Ctrl-C).";
  s.blocking_io = true;  // GUI calls stay on one thread
  add_overlay_ports(s);
  s.params_from(OverlayWindowParams::schema());
  s.example = "- id: window\n  type: OverlayWindow\n  inputs: {FRAME: frames, GESTURE: gesture}";
  return s;
}

Status OverlayWindowNode::open(const Params& p) {
  const OverlayWindowParams cfg = OverlayWindowParams::schema().read(p);
  title_ = cfg.title;
  show_truth_ = cfg.show_truth;
  enabled_ = display_available();
  if (!enabled_) log().warn("OverlayWindow: no display (DISPLAY and WAYLAND_DISPLAY are unset): the window is skipped");
  return Status::ok();
}

Status OverlayWindowNode::process(ProcessContext& ctx) {
  if (!enabled_) return Status::ok();
  OverlayInputs in = overlay_inputs(ctx);
  in.fps = meter_.tick(ctx.timestamp());
  in.show_truth = show_truth_;
  try {
    if (show_in_window(title_, draw_overlay(in))) ctx.request_stop();
  } catch (const std::exception& e) {  // cv::Exception, or media::MediaUnavailable
    log().warn("OverlayWindow: cannot open a window ({}); the window is skipped", e.what());
    enabled_ = false;
  }
  return Status::ok();
}

Status OverlayWindowNode::close() {
  // Nothing GUI-related here: close() runs on the caller's thread, not the I/O thread that owns the window, and
  // with OpenCV's Qt backend cv::waitKey after cv::destroyWindow from another thread never returns. The window
  // goes with the process.
  return Status::ok();
}

}  // namespace gf
