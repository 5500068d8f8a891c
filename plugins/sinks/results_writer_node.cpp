#include "results_writer_node.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "gf/log.hpp"
#include "gf/results.hpp"

namespace gf {

const ParamSchema<ResultsWriterParams>& ResultsWriterParams::schema() {
  static const auto s = ParamSchema<ResultsWriterParams>::build([](auto& d) {
    d.field(&ResultsWriterParams::path, "path", "JSON Lines file to write").require().output();
    d.field(&ResultsWriterParams::pipeline, "pipeline", "pipeline name in the records (default: this node's id)");
    d.field(&ResultsWriterParams::append, "append", "append to an existing file instead of replacing it");
  });
  return s;
}

NodeSpec ResultsWriterNode::spec() {
  NodeSpec s;
  s.type = "ResultsWriter";
  s.results_sink = true;
  s.summary = "Results file: one JSON line per frame (gesture, truth, latency per node), flushed per record";
  s.doc = "Connect what the pipeline has: FRAME gives the source and ground truth, GESTURE the recognition, "
          "COMMAND the robot command, MASK a segmentation to score against the frame's truth mask. "
          "See docs/results.md for the record format.";
  s.input(kFrame).input(kGesture).input(kCommand).input(kMask).params_from(ResultsWriterParams::schema());
  s.example = "- id: results\n  type: ResultsWriter\n  params: {path: out/results.jsonl, pipeline: p2}\n  inputs: {FRAME: frames, GESTURE: gesture}";
  return s;
}

Status ResultsWriterNode::open(const Params& p) {
  const ResultsWriterParams cfg = ResultsWriterParams::schema().read(p);
  path_ = cfg.path;
  pipeline_ = cfg.pipeline;
  std::error_code ec;
  const auto parent = std::filesystem::path(path_).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent, ec);
  f_ = std::fopen(path_.c_str(), cfg.append ? "a" : "w");
  if (!f_) return Status::error("cannot write results to " + path_ + ": " + std::strerror(errno));
  return Status::ok();
}

Status ResultsWriterNode::process(ProcessContext& ctx) {
  ResultRecord r;
  r.frame = ctx.seq();
  r.t = ctx.timestamp();
  r.pipeline = pipeline_.empty() ? ctx.node_id() : pipeline_;
  double origin = 0;
  for (const Packet& in : ctx.inputs()) {
    if (in.empty()) continue;
    if (in.origin() > 0 && (origin == 0 || in.origin() < origin)) origin = in.origin();
    for (const auto& e : in.trace()) {
      r.node_ms[e.node] = e.process_us / 1000.0;
      if (e.cpu_us >= 0) r.node_cpu_ms[e.node] = e.cpu_us / 1000.0;
    }
  }
  if (origin > 0) r.e2e_ms = (steady_seconds() - origin) * 1000.0;
  if (ctx.has(kFrame)) {
    const Frame& f = ctx.in(kFrame);
    r.source = f.source;
    r.truth = f.label;
    if (ctx.has(kMask) && !f.truth_mask.empty()) {
      const Mask& m = ctx.in(kMask);
      if (m.mask.size() == f.truth_mask.size()) {
        MaskScores s = score_mask(m.mask, f.truth_mask);
        r.iou = s.iou;
        r.pixel_precision = s.precision;
        r.pixel_recall = s.recall;
      }
    }
  }
  if (ctx.has(kGesture)) {
    const Gesture& g = ctx.in(kGesture);
    if (!g.label.empty()) r.gesture = g.label;
    r.score = g.score;
    r.rejected = g.rejected;
    r.reason = g.reason;
  }
  if (ctx.has(kCommand)) r.command = ctx.in(kCommand).action;
  const std::string line = to_json_line(r) + "\n";
  if (std::fputs(line.c_str(), f_) < 0 || std::fflush(f_) != 0)
    return Status::error("cannot write to " + path_ + ": " + std::strerror(errno));
  ++written_;
  return Status::ok();
}

Status ResultsWriterNode::close() {
  if (f_) {
    std::fclose(f_);
    f_ = nullptr;
    log().info("results: {} records in {}", written_, path_);
  }
  return Status::ok();
}

}  // namespace gf
