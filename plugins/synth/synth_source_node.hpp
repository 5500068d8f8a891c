#pragma once
// SynthSource — rendered gesture scenes with pixel-exact ground truth, generated on the fly (nothing stored):
// random scenes of several simulated persons cycling through the classes, or a timed gesture sequence
// (`sequence: "5:2,0:1,2:2"`: five fingers for 2 s, a fist for 1 s, two fingers for 2 s). Each frame carries its
// label (the finger count, "0".."5") and its hand mask. See hand_renderer.hpp for what varies.
//
// Outputs: FRAME (Frame)
// Params:  count int = 120 (random mode; 0 = endless), sequence string = "" (sequence mode), seed int = 1,
//          width int = 640, height int = 480, fps double = 30, difficulty easy|medium|hard = medium,
//          classes list of string = [0..5], persons int [1, 1000] = 6, live bool = false,
//          extras list of string = [] (desk, face, backlight, warm, thumb, all: as gestureflow synth --extras),
//          conditions any|paper = any (paper: the papers' canonical poses on a plain wall, sleeves, frontal hand)
//
//   - id: camera
//     type: SynthSource
//     params: {sequence: "5:2,0:1,2:2,1:2", difficulty: easy}
//     outputs: {FRAME: frames}
#include <memory>

#include "gf/param_schema.hpp"
#include "hand_renderer.hpp"

namespace gf {

struct SynthSourceParams {
  long long count = 120;
  std::string sequence;
  long long seed = 1;
  int width = 640, height = 480;
  double fps = 30;
  std::string difficulty = "medium";
  std::string conditions = "any";
  std::vector<std::string> classes{"0", "1", "2", "3", "4", "5"};
  std::vector<std::string> extras;
  long long persons = 6;
  bool live = false;
  static const ParamSchema<SynthSourceParams>& schema();
};

class SynthSourceNode : public Node {
 public:
  static constexpr Out<Frame> kFrame{"FRAME", "scene with label and truth mask"};
  static NodeSpec spec();
  Status open(const Params& p) override;
  Status process(ProcessContext& ctx) override;

 private:
  std::unique_ptr<synth::Renderer> renderer_;
  std::unique_ptr<synth::SequenceGenerator> sequence_;
  std::vector<synth::Person> persons_;
  std::vector<int> classes_;
  synth::Options opts_;
  long long count_ = 0, n_ = 0;
  double fps_ = 30, t0_ = 0;
  bool live_ = false;
};

}  // namespace gf
