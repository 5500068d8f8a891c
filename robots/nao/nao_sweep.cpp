#include "nao_sweep.hpp"

#include <chrono>
#include <random>

#include <opencv2/core.hpp>

namespace gf::robots::nao {

int SweepReport::falls() const {
  int n = 0;
  for (const auto& r : runs) n += r.fell ? 1 : 0;
  return n;
}

double SweepReport::simulated() const {
  double s = 0;
  for (const auto& r : runs) s += r.simulated;
  return s;
}

SweepReport run_sweep(const Model& model, const SweepOptions& o,
                      const std::function<void(int, int, const SequenceResult&)>& progress) {
  SweepReport rep;
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < o.sequences; ++k) {
    SequenceResult res;
    res.index = k;
    res.seed = o.seed * 1000003u + static_cast<std::uint64_t>(k);
    std::mt19937_64 rng(res.seed);
    auto uniform = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
    SimParams sp;
    if (o.perturb) {
      sp.friction = uniform(0.6, 1.2);
      res.mass_min = 1e9;
      res.mass_max = 0;
      for (std::size_t i = 0; i < model.links.size(); ++i) {
        sp.mass_scale.push_back(uniform(0.9, 1.1));
        res.mass_min = std::min(res.mass_min, sp.mass_scale.back());
        res.mass_max = std::max(res.mass_max, sp.mass_scale.back());
      }
    }
    res.friction = sp.friction;
    NaoRobot robot(model, sp);
    robot.advance_to(0.5);
    bool sitting = false;
    for (int c = 0; c < o.commands && !robot.status().fallen; ++c) {
      // Mostly motions that are valid where the robot is (sitting: stand_up), sometimes any motion at all.
      static const char* const kAll[] = {"walk_forward", "walk_backward", "turn_left", "turn_right", "turn_back",
                                         "sit_down", "stand_up", "stand"};
      std::string m;
      if (sitting && uniform(0, 1) < 0.8) {
        m = "stand_up";
      } else {
        static const char* const kStanding[] = {"walk_forward", "walk_forward", "walk_backward", "turn_left",
                                                "turn_right", "turn_back", "sit_down", "stand"};
        m = uniform(0, 1) < 0.9 ? kStanding[static_cast<int>(uniform(0, 8)) % 8] : kAll[static_cast<int>(uniform(0, 8)) % 8];
      }
      const int steps = m.rfind("walk", 0) == 0 ? 1 + static_cast<int>(uniform(0, 16)) % 16 : 0;
      const double at = robot.time();
      std::string why;
      const bool ok = robot.request(m, steps, &why);
      res.requested.push_back(m + (steps ? "(" + std::to_string(steps) + ")" : "") + cv::format("@%.2f", at) + (ok ? "" : " refused"));
      if (ok) {
        ++res.accepted;
        if (m == "sit_down") sitting = true;
        if (m == "stand_up") sitting = false;
      } else {
        ++res.refused;
      }
      robot.advance_to(robot.time() + uniform(0.3, o.max_gap));
    }
    robot.settle(40);
    robot.advance_to(robot.time() + 1.0);
    const NaoStatus st = robot.status();
    res.fell = st.fallen;
    res.fall_reason = st.fall_reason;
    for (const auto& r : robot.records()) {
      res.preempted += r.preempted ? 1 : 0;
      if (r.fell) res.fall_during = r.motion;
    }
    res.steps = st.steps;
    res.simulated = robot.time();
    rep.runs.push_back(res);
    if (progress) progress(k + 1, o.sequences, res);
  }
  rep.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return rep;
}

}  // namespace gf::robots::nao
