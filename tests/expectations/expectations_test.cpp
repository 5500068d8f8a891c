// Stored expectations: every shipped recognition pipeline gives exactly the per-frame results (gesture, score,
// rejection and its reason, command) that were stored in tests/data/expectations/ before a refactor — on a fixed
// synthetic set the test renders itself, and on the sign-language digits where ../shared is present.
//
// Regenerate (only when a change of results is intended, and say so in the commit):
//   GF_UPDATE_EXPECTATIONS=1 build/bin/expectations_tests
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "io_env.hpp"

namespace gf::test {
namespace {

namespace fs = std::filesystem;

struct Case {
  std::string pipeline;              ///< under pipelines/
  std::vector<std::string> writers;  ///< its ResultsWriter node ids
  std::string trained;               ///< the node to train first ("" = none)
  std::vector<std::string> sets;     ///< extra --set
};

// Pipelines that read a source swapped for the synthetic set (run --source dataset:DIR). p2_ros needs a ROS master
// (its recognition is p2_core, covered here by p2_rules and p2_turtlebot); demo_core is not a recognition pipeline.
const std::vector<Case> kSynthCases = {
    {"demo.yaml", {"p2_results", "p1t_results"}, "", {}},
    {"p2_rules.yaml", {"results"}, "", {}},
    {"p2_rules_digits.yaml", {"results"}, "", {}},
    {"p1_tips_rule_digits.yaml", {"results"}, "", {}},
    {"mix_ycbcr_transitions.yaml", {"results"}, "", {}},
    {"p2_turtlebot.yaml", {"results"}, "", {}},
    {"p1_svm.yaml", {"results"}, "svm", {}},
    {"p1_template.yaml", {"results"}, "template", {}},
    {"mix_rgbhsv_svm.yaml", {"results"}, "svm", {}},
};

// The digits pipelines on their own source (data.path set to ../shared's copy).
const std::vector<Case> kDigitsCases = {
    {"p2_rules_digits.yaml", {"results"}, "", {}},
    {"p1_tips_rule_digits.yaml", {"results"}, "", {}},
    {"mix_ycbcr_transitions.yaml", {"results"}, "", {}},
    {"p1_svm.yaml", {"results"}, "svm", {}},
    {"p1_template.yaml", {"results"}, "template", {}},
    {"mix_rgbhsv_svm.yaml", {"results"}, "svm", {}},
};

std::string expectations_dir() { return std::string(GF_SOURCE_DIR) + "/tests/data/expectations"; }
bool updating() { return std::getenv("GF_UPDATE_EXPECTATIONS") != nullptr; }

std::string q(const std::string& s) { return "'" + s + "'"; }

// One line per record: frame, source (relative to `root`), gesture, score (6 decimals), rejected, reason, command.
std::string digest(const std::string& results, const std::string& root) {
  std::ifstream in(results);
  std::ostringstream o;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    auto j = nlohmann::json::parse(line);
    auto str = [&](const char* k, const char* none) {
      return j.contains(k) && j[k].is_string() ? j[k].get<std::string>() : std::string(none);
    };
    std::string src = str("source", "");
    if (!root.empty() && src.rfind(root, 0) == 0) src = src.substr(root.size());
    char score[32];
    std::snprintf(score, sizeof score, "%.6f", j.contains("score") && j["score"].is_number() ? j["score"].get<double>() : 0.0);
    o << j["frame"].get<unsigned long long>() << '\t' << src << '\t' << str("gesture", "-") << '\t' << score << '\t'
      << (j.contains("rejected") && j["rejected"].is_boolean() && j["rejected"].get<bool>() ? "rejected" : "accepted") << '\t' << str("reason", "") << '\t'
      << str("command", "-") << '\n';
  }
  return o.str();
}

// Trains (if asked) and runs one case in `work`; compares (or stores) every writer's digest under `set_name`.
void check_case(const Case& c, const std::string& set_name, const std::string& source_flag, const std::string& data_root,
                const std::vector<std::string>& common_sets, const TempDir& work) {
  SCOPED_TRACE(c.pipeline + " on " + set_name);
  const std::string pipe = std::string(GF_SOURCE_DIR) + "/pipelines/" + c.pipeline;
  const std::string stem = fs::path(c.pipeline).stem().string();
  std::string sets;
  for (auto& s : common_sets) sets += " --set " + q(s);
  for (auto& s : c.sets) sets += " --set " + q(s);
  std::string out;
  const std::string cd = "cd " + q(work.str()) + " && ";
  if (!c.trained.empty()) {
    const std::string model = work.str(stem + ".model");
    const std::string train_source = source_flag.empty() ? "" : " --dataset " + q(source_flag.substr(source_flag.find(':') + 1));
    int rc = shell(cd + GF_CLI + " train " + q(pipe) + train_source + " --split person --grid coarse --out " + q(model) +
                       " --no-evaluate" + sets + " 2>&1",
                   out);
    ASSERT_EQ(rc, 0) << out;
    sets += " --set " + q(c.trained + ".model=" + model);
  }
  for (auto& w : c.writers) sets += " --set " + q(w + ".path=" + work.str(stem + "." + w + ".jsonl"));
  const std::string src = source_flag.empty() ? "" : " --source " + q(source_flag);
  int rc = shell(cd + GF_CLI + " run " + q(pipe) + src + " --threads 0" + sets + " 2>&1", out);
  ASSERT_EQ(rc, 0) << out;
  for (auto& w : c.writers) {
    const std::string got = digest(work.str(stem + "." + w + ".jsonl"), data_root);
    ASSERT_FALSE(got.empty()) << "no records from " << w;
    const std::string file = expectations_dir() + "/" + set_name + "/" + stem + "." + w + ".tsv";
    if (updating()) {
      fs::create_directories(fs::path(file).parent_path());
      std::ofstream(file) << got;
      continue;
    }
    ASSERT_TRUE(fs::exists(file)) << file << " is missing; GF_UPDATE_EXPECTATIONS=1 writes it";
    const std::string want = read_file(file);
    if (got == want) continue;
    std::istringstream gs(got), ws(want);
    std::string gl, wl;
    int line = 0, shown = 0;
    std::string diff;
    while ((std::getline(gs, gl), true) && (std::getline(ws, wl), true) && (gs || ws)) {
      ++line;
      if (gl != wl && shown++ < 10) diff += "  line " + std::to_string(line) + ": want [" + wl + "]\n            got  [" + gl + "]\n";
      if (!gs && !ws) break;
      if (!gs) gl.clear();
      if (!ws) wl.clear();
    }
    ADD_FAILURE() << file << ": results differ from the stored expectations\n" << diff;
  }
}

TEST(Expectations, ShippedPipelinesOnTheFixedSyntheticSet) {
  TempDir work("gf_expect_synth");
  std::string out;
  // 6 classes x 5 scenes x 2 difficulties, 4 persons: fixed by the seed.
  for (const char* d : {"easy", "medium"}) {
    const std::string dir = work.str(std::string("data_") + d);
    ASSERT_EQ(shell(std::string(GF_CLI) + " synth --out " + q(dir) + " --per-class 5 --persons 4 --seed 11 --difficulty " +
                        d + " --width 320 --height 240 2>&1",
                    out),
              0)
        << out;
  }
  for (const char* d : {"easy", "medium"}) {
    const std::string dir = work.str(std::string("data_") + d);
    for (auto& c : kSynthCases)
      check_case(c, std::string("synth_") + d, "dataset:" + dir + "/manifest.csv", dir + "/", {}, work);
  }
}

TEST(Expectations, DigitsPipelinesOnTheSignLanguageDigits) {
  const std::string shared = shared_data();
  if (shared.empty()) GTEST_SKIP() << "../shared/data is absent: the digits expectations are not checked";
  const std::string root = shared + "/sign-language-digits/Dataset";
  TempDir work("gf_expect_digits");
  for (auto& c : kDigitsCases) check_case(c, "digits", "", root + "/", {"data.path=" + root}, work);
}

}  // namespace
}  // namespace gf::test
