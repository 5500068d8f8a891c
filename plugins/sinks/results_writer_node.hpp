#pragma once
// ResultsWriter — the results file: JSON Lines, one record per frame (docs/results.md): frame number, timestamp,
// source, ground-truth label, gesture (label, score, rejected and why), command, end-to-end latency and the
// process() time of every node on the frame's path, and — when MASK is connected and the frame has a truth mask —
// the mask's IoU, pixel precision and recall. Each record is flushed as it is written, so a run that is killed
// leaves a file that parses up to the last complete record. Classifiers emit rejected gestures rather than
// nothing, so a rejected frame still gets its record.
//
// Inputs:  FRAME (Frame, optional), GESTURE (Gesture, optional), COMMAND (Command, optional), MASK (Mask, optional)
// Params:  path string (required), pipeline string = "" (default: this node's id), append bool = false
//
//   - id: results
//     type: ResultsWriter
//     params: {path: out/results.jsonl, pipeline: p2}
//     inputs: {FRAME: frames, GESTURE: gesture}
#include <cstdio>

#include "gf/param_schema.hpp"

namespace gf {

struct ResultsWriterParams {
  std::string path, pipeline;
  bool append = false;
  static const ParamSchema<ResultsWriterParams>& schema();
};

class ResultsWriterNode : public Node {
 public:
  static constexpr In<Frame> kFrame = optional_in<Frame>("FRAME", "the frame (source, truth label and mask)");
  static constexpr In<Gesture> kGesture = optional_in<Gesture>("GESTURE", "the recognized gesture");
  static constexpr In<Command> kCommand = optional_in<Command>("COMMAND", "the robot command");
  static constexpr In<Mask> kMask = optional_in<Mask>("MASK", "a skin mask to score against the truth mask");
  static NodeSpec spec();
  Status open(const Params& p) override;
  Status process(ProcessContext& ctx) override;
  Status close() override;

 private:
  std::FILE* f_ = nullptr;
  std::string path_, pipeline_;
  std::uint64_t written_ = 0;
};

}  // namespace gf
