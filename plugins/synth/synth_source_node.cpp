#include "synth_source_node.hpp"


namespace gf {

const ParamSchema<SynthSourceParams>& SynthSourceParams::schema() {
  static const auto s = ParamSchema<SynthSourceParams>::build([](auto& d) {
    using P = SynthSourceParams;
    d.field(&P::count, "count", "scenes in random mode (0 = endless)").range(0, 1e12);
    d.field(&P::sequence, "sequence", "timed gestures 'count:seconds,...' (sequence mode)");
    d.field(&P::seed, "seed", "random seed: same seed, same frames").range(0, 2147483647);
    d.field(&P::width, "width", "frame width").range(64, 8192);
    d.field(&P::height, "height", "frame height").range(64, 8192);
    d.field(&P::fps, "fps", "frame rate of the timestamps (and the sequence)").above(0).at_most(1000);
    d.choice(&P::difficulty, "difficulty", {"easy", "medium", "hard"}, "background clutter, lighting, noise");
    d.field(&P::classes, "classes", "finger counts to show (random mode)");
    d.field(&P::persons, "persons", "simulated persons (random mode)").range(1, 1000);
    d.field(&P::live, "live", "pace frames to the wall clock at fps");
    d.choice(&P::conditions, "conditions", {"any", "paper"},
             "paper: the papers' gestures (1 = index finger, 2 = index + middle, 3 = index to ring, 4 = four fingers, "
             "5 = open hand, 0 = fist) under their stated conditions (plain wall, long sleeves, frontal upright hand)");
    d.field(&P::extras, "extras", "scene extras: desk, face, backlight, warm, thumb, all (as gestureflow synth --extras)");
  });
  return s;
}

NodeSpec SynthSourceNode::spec() {
  NodeSpec s;
  s.type = "SynthSource";
  // `--source synth-sequence` renders the default timed sequence; `--source synth:5:2,0:1` a given one. Both show
  // a person making the papers' gestures under the papers' conditions (the pipelines they stand in for read them).
  SourceUriSpec uri;
  uri.schemes = {"synth", "synth-sequence"};
  uri.arg_param = "sequence";
  uri.bare_defaults = {{"sequence", "5:2,1:2,2:2,3:2,4:2,0:2"}, {"difficulty", "easy"}, {"conditions", "paper"}, {"seed", "5"}};
  s.opens(uri);
  s.summary = "Rendered hand-gesture scenes (finger counts 0-5) with pixel-exact masks, on the fly";
  s.doc = "Random mode: `count` scenes of `persons` simulated persons, cycling through `classes`. Sequence mode "
          "(`sequence` set): one person showing the timed gestures, e.g. \"5:2,0:1\". Labels are finger counts.";
  s.output(kFrame).params_from(SynthSourceParams::schema());
  s.example = "- id: camera\n  type: SynthSource\n  params: {sequence: \"5:2,0:1,2:2,1:2\", difficulty: easy}\n  outputs: {FRAME: frames}";
  return s;
}

Status SynthSourceNode::open(const Params& p) {
  const SynthSourceParams cfg = SynthSourceParams::schema().read(p);
  opts_.width = cfg.width;
  opts_.height = cfg.height;
  opts_.difficulty = synth::parse_difficulty(cfg.difficulty);
  opts_.paper = cfg.conditions == "paper";
  try {
    opts_.extras = synth::parse_extras(cfg.extras);
  } catch (const std::exception& e) {
    return Status::error(std::string("param 'extras': ") + e.what());
  }
  fps_ = cfg.fps;
  live_ = cfg.live;
  count_ = cfg.count;
  const auto seed = static_cast<std::uint64_t>(cfg.seed);
  const std::string& seq = cfg.sequence;
  try {
    if (!seq.empty()) {
      sequence_ = std::make_unique<synth::SequenceGenerator>(seed, opts_, synth::parse_sequence(seq), fps_);
      count_ = sequence_->total_frames();
    } else {
      for (auto& c : cfg.classes) {
        std::size_t used = 0;
        int k = -1;
        try {
          k = std::stoi(c, &used);
        } catch (...) {
        }
        if (used != c.size() || k < 0 || k > 5) return Status::error("classes: '" + c + "' is not a finger count 0..5");
        classes_.push_back(k);
      }
      if (classes_.empty()) return Status::error("classes: give at least one finger count");
      renderer_ = std::make_unique<synth::Renderer>(seed);
      for (long long i = 0; i < cfg.persons; ++i) persons_.push_back(renderer_->sample_person(opts_));
    }
  } catch (const std::invalid_argument& e) {
    return Status::error(e.what());
  }
  t0_ = steady_seconds();
  return Status::ok();
}

Status SynthSourceNode::process(ProcessContext& ctx) {
  if (count_ > 0 && n_ >= count_) return Status::end_of_stream();
  const double ts = static_cast<double>(n_) / fps_;
  if (live_) sleep_until_steady(t0_ + ts);
  int fingers = 0;
  synth::Rendered r;
  if (sequence_) {
    r = sequence_->frame(n_, fingers);
  } else {
    fingers = classes_[static_cast<std::size_t>(n_) % classes_.size()];
    const auto& person = persons_[static_cast<std::size_t>(n_ / static_cast<long long>(classes_.size())) % persons_.size()];
    r = renderer_->render(renderer_->sample_scene(person, fingers, opts_));
  }
  Frame f;
  f.bgr = std::move(r.bgr);
  f.truth_mask = std::move(r.mask);
  f.label = std::to_string(fingers);
  f.source = "synth";
  ctx.set_clock(static_cast<std::uint64_t>(n_), ts);
  ctx.emit(kFrame, std::move(f));
  ++n_;
  return Status::ok();
}

}  // namespace gf
