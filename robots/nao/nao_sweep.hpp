#pragma once
// Random command sequences for the NAO (the robustness sweep): each sequence is `commands` random motions
// requested at random moments, most of them while the previous motion still runs (preemption mid-motion); with
// `perturb`, every link's mass is scaled by a factor in [0.9, 1.1] and the ground friction drawn from [0.6, 1.2].
// Deterministic for a seed.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "nao_motion.hpp"

namespace gf::robots::nao {

struct SweepOptions {
  int sequences = 100, commands = 10;
  bool perturb = false;
  std::uint64_t seed = 1;
  double max_gap = 6.0;  ///< s between requests, drawn from [0.3, max_gap]
};

struct SequenceResult {
  int index = 0;
  std::uint64_t seed = 0;
  double friction = 1, mass_min = 1, mass_max = 1;
  std::vector<std::string> requested;  ///< "walk_forward(7)@3.2"
  int accepted = 0, refused = 0, preempted = 0, steps = 0;
  bool fell = false;
  std::string fall_reason, fall_during;
  double simulated = 0;
};

struct SweepReport {
  std::vector<SequenceResult> runs;
  int falls() const;
  double simulated() const;
  double wall = 0;
};

/// Runs the sweep; `progress(done, total)` after every sequence.
SweepReport run_sweep(const Model& model, const SweepOptions& o,
                      const std::function<void(int, int, const SequenceResult&)>& progress = {});

}  // namespace gf::robots::nao
