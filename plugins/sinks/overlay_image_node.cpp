#include "overlay_image_node.hpp"

#include <algorithm>

#include <opencv2/imgproc.hpp>

namespace gf {

const ParamSchema<OverlayImageParams>& OverlayImageParams::schema() {
  static const auto s = ParamSchema<OverlayImageParams>::build([](auto& d) {
    d.field(&OverlayImageParams::title, "title", "a title bar above the image (empty: none)");
    d.field(&OverlayImageParams::show_truth, "show_truth", "draw the ground-truth mask outline and label");
  });
  return s;
}

NodeSpec OverlayImageNode::spec() {
  NodeSpec s;
  s.type = "OverlayImage";
  s.summary = "The annotated frame (as OverlayWriter draws it, SIDE beside it, a title above) as an image output";
  s.doc = "For tiling several overlays into one video: OverlayImage -> Mosaic -> OverlayWriter (annotate: false).";
  add_overlay_ports(s);
  s.output(kOut).params_from(OverlayImageParams::schema());
  s.example = "- id: p2_view\n  type: OverlayImage\n  params: {title: \"P2 -> TurtleBot\"}\n"
              "  inputs: {FRAME: frames, MASK: p2.hand, GESTURE: p2.gesture, SIDE: tb_view}\n  outputs: {FRAME: p2_image}";
  return s;
}

Status OverlayImageNode::open(const Params& p) {
  cfg_ = OverlayImageParams::schema().read(p);
  return Status::ok();
}

Status OverlayImageNode::process(ProcessContext& ctx) {
  OverlayInputs in = overlay_inputs(ctx);
  in.fps = meter_.tick(ctx.timestamp());
  in.show_truth = cfg_.show_truth;
  cv::Mat img = draw_overlay(in);
  if (!cfg_.title.empty()) {
    const double s = std::max(0.5, img.rows / 480.0);
    const int bar = static_cast<int>(std::lround(40 * s));
    cv::Mat out(img.rows + bar, img.cols, CV_8UC3, cv::Scalar(40, 40, 40));
    img.copyTo(out(cv::Rect(0, bar, img.cols, img.rows)));
    cv::putText(out, cfg_.title, {static_cast<int>(10 * s), static_cast<int>(28 * s)}, cv::FONT_HERSHEY_SIMPLEX, 0.8 * s,
                cv::Scalar(255, 255, 255), std::max(1, static_cast<int>(std::lround(2 * s))), cv::LINE_AA);
    img = out;
  }
  Frame f;
  f.bgr = img;
  f.source = in.frame->source;
  f.label = in.frame->label;
  ctx.emit(kOut, std::move(f));
  return Status::ok();
}

const ParamSchema<MosaicParams>& MosaicParams::schema() {
  static const auto s = ParamSchema<MosaicParams>::build([](auto& d) {
    d.field(&MosaicParams::columns, "columns", "tiles per row (1 = stacked)").range(1, 4);
    d.field(&MosaicParams::width, "width", "width of the result in pixels (0 = the tiles' natural width)").range(0, 8192);
  });
  return s;
}

NodeSpec MosaicNode::spec() {
  NodeSpec s;
  s.type = "Mosaic";
  s.summary = "Tiles up to four images into one (columns per row, same width each), e.g. two pipelines' overlays";
  s.doc = "Each tile is scaled to the widest tile's width; a row is as tall as its tallest tile. An unconnected "
          "optional input leaves no gap.";
  s.input(kA).input(kB).input(kC).input(kD).output(kOut).params_from(MosaicParams::schema());
  s.example = "- id: mosaic\n  type: Mosaic\n  params: {columns: 1, width: 1280}\n  inputs: {A: p2_image, B: p1_image}\n"
              "  outputs: {FRAME: both}";
  return s;
}

Status MosaicNode::open(const Params& p) {
  cfg_ = MosaicParams::schema().read(p);
  return Status::ok();
}

cv::Mat tile_images(const std::vector<cv::Mat>& tiles_in, int columns, int width) {
  std::vector<cv::Mat> tiles;
  for (const auto& t : tiles_in)
    if (!t.empty() && t.type() == CV_8UC3) tiles.push_back(t);
  if (tiles.empty()) return {};
  int tw = 0;
  for (const auto& t : tiles) tw = std::max(tw, t.cols);
  columns = std::clamp(columns, 1, static_cast<int>(tiles.size()));
  std::vector<cv::Mat> rows;
  for (std::size_t i = 0; i < tiles.size(); i += static_cast<std::size_t>(columns)) {
    std::vector<cv::Mat> row;
    int rh = 0;
    for (std::size_t j = i; j < std::min(tiles.size(), i + static_cast<std::size_t>(columns)); ++j) {
      cv::Mat t = tiles[j];
      if (t.cols != tw) {
        const int h = std::max(1, static_cast<int>(std::lround(t.rows * static_cast<double>(tw) / t.cols)));
        cv::resize(t, t, {tw, h}, 0, 0, t.cols > tw ? cv::INTER_AREA : cv::INTER_LINEAR);
      }
      rh = std::max(rh, t.rows);
      row.push_back(t);
    }
    while (static_cast<int>(row.size()) < columns) row.push_back(cv::Mat(rh, tw, CV_8UC3, cv::Scalar(0, 0, 0)));
    for (auto& t : row)
      if (t.rows < rh) cv::copyMakeBorder(t, t, 0, rh - t.rows, 0, 0, cv::BORDER_CONSTANT, cv::Scalar(0, 0, 0));
    cv::Mat r;
    cv::hconcat(row, r);
    rows.push_back(r);
  }
  cv::Mat out;
  cv::vconcat(rows, out);
  if (width > 0 && out.cols != width) {
    const int h = std::max(1, static_cast<int>(std::lround(out.rows * static_cast<double>(width) / out.cols)));
    cv::resize(out, out, {width, h & ~1}, 0, 0, out.cols > width ? cv::INTER_AREA : cv::INTER_LINEAR);
  }
  return out;
}

Status MosaicNode::process(ProcessContext& ctx) {
  const Frame& a = ctx.in(kA);
  std::vector<cv::Mat> tiles{a.bgr};
  for (const auto* port : {&kB, &kC, &kD})
    if (ctx.has(*port)) tiles.push_back(ctx.in(*port).bgr);
  Frame f;
  f.bgr = tile_images(tiles, cfg_.columns, cfg_.width);
  f.source = a.source;
  f.label = a.label;
  if (f.bgr.empty()) return Status::error("Mosaic: no input image to tile (all empty)");
  ctx.emit(kOut, std::move(f));
  return Status::ok();
}

}  // namespace gf
