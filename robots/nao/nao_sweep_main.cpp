// gestureflow-nao-sweep (also `gestureflow nao-sweep`): the NAO robustness sweep. Random sequences of commands with
// preemption mid-motion, on the nominal robot and again with link masses x[0.9, 1.1] and ground friction
// [0.6, 1.2]; counts falls. Exit 0 when no sequence fell, 1 when one did, 2 on bad arguments.
#include <cstdio>
#include <fstream>
#include <iostream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "nao_sweep.hpp"

namespace nao = gf::robots::nao;

int main(int argc, char** argv) {
  CLI::App app{"gestureflow nao-sweep - the NAO robustness sweep: random command sequences with preemption, "
               "nominal and perturbed (masses x[0.9, 1.1], friction [0.6, 1.2]); counts falls.\n"
               "Exit codes: 0 no falls, 1 a sequence fell, 2 bad arguments."};
  int sequences = 100, commands = 10;
  std::uint64_t seed = 1;
  std::string mode = "both", out, model_path;
  bool quiet = false;
  app.add_option("--sequences", sequences, "sequences per mode")->check(CLI::Range(1, 100000))->default_val(100);
  app.add_option("--commands", commands, "commands per sequence")->check(CLI::Range(1, 1000))->default_val(10);
  app.add_option("--seed", seed, "random seed (the same seed gives the same sweep)")->default_val(1);
  app.add_option("--mode", mode, "nominal, perturbed or both")->check(CLI::IsMember({"nominal", "perturbed", "both"}))->default_val("both");
  app.add_option("--model", model_path, "robot description (.yaml); default: the built-in NAO V5");
  app.add_option("--out", out, "write every sequence's commands and outcome here (.json)");
  app.add_flag("-q,--quiet", quiet, "no per-sequence progress");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  nao::Model model;
  try {
    model = nao::load_model(model_path);
  } catch (const nao::ModelError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  }
  nlohmann::json report = nlohmann::json::object();
  int total_falls = 0;
  for (const bool perturb : {false, true}) {
    if ((perturb && mode == "nominal") || (!perturb && mode == "perturbed")) continue;
    nao::SweepOptions o;
    o.sequences = sequences;
    o.commands = commands;
    o.seed = seed + (perturb ? 7919 : 0);
    o.perturb = perturb;
    const char* name = perturb ? "perturbed" : "nominal";
    const auto rep = nao::run_sweep(model, o, [&](int done, int total, const nao::SequenceResult& r) {
      if (r.fell) {
        std::cout << name << " sequence " << r.index << " (seed " << r.seed << ") FELL during " << r.fall_during << ": " << r.fall_reason
                  << "\n  commands:";
        for (const auto& c : r.requested) std::cout << " " << c;
        std::cout << "\n";
      }
      if (!quiet) std::cerr << "\r" << name << ": " << done << "/" << total << " sequences" << std::flush;
    });
    if (!quiet) std::cerr << "\n";
    int preempted = 0, refused = 0, accepted = 0, steps = 0;
    nlohmann::json runs = nlohmann::json::array();
    for (const auto& r : rep.runs) {
      preempted += r.preempted;
      refused += r.refused;
      accepted += r.accepted;
      steps += r.steps;
      runs.push_back({{"index", r.index}, {"seed", r.seed}, {"friction", r.friction}, {"mass_scale", {r.mass_min, r.mass_max}},
                      {"commands", r.requested}, {"fell", r.fell}, {"fall_reason", r.fall_reason}, {"fall_during", r.fall_during},
                      {"steps", r.steps}, {"preempted", r.preempted}, {"simulated_s", r.simulated}});
    }
    std::printf("%s: %d sequences x %d commands: %d falls; %d motions cut short mid-motion, %d requests refused "
                "by the robot's rules (only stand_up while sitting, no stand_up while standing, none once fallen), %d steps; "
                "%.0f s simulated in %.1f s wall (%.1fx real time)\n",
                name, sequences, commands, rep.falls(), preempted, refused, steps, rep.simulated(), rep.wall,
                rep.simulated() / std::max(1e-9, rep.wall));
    report[name] = {{"sequences", sequences}, {"commands", commands}, {"falls", rep.falls()}, {"preempted", preempted},
                    {"refused", refused}, {"accepted", accepted}, {"steps", steps}, {"simulated_s", rep.simulated()},
                    {"wall_s", rep.wall}, {"runs", runs}};
    total_falls += rep.falls();
  }
  if (!out.empty()) {
    std::ofstream f(out);
    f << report.dump(1) << "\n";
    if (!f) {
      std::cerr << "error: cannot write " << out << "\n";
      return 1;
    }
    std::cout << "report: " << out << "\n";
  }
  return total_falls == 0 ? 0 : 1;
}
