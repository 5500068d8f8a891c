// Plugin API 2 as an outside developer meets it: a trainable classifier and a packet type of a plugin's own
// (tests/plugins/knn_plugin.cpp, core headers only), used by the unchanged `gestureflow` command; the guards that
// keep tools/ free of node type names and plugin code; include namespaces, param overrides and node replacement.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "gf/graph_model.hpp"
#include "gf/plugin.hpp"
#include "io_env.hpp"

namespace gf::test {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

std::string q(const std::string& s) { return "'" + s + "'"; }
const std::string kCli = std::string(GF_CLI) + " --plugin-dir " + GF_SDK_PLUGIN_DIR;

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> v;
  std::stringstream ss(s);
  std::string x;
  while (std::getline(ss, x, sep))
    if (!x.empty()) v.push_back(x);
  return v;
}

// The node types the shipped plugins register.
std::vector<std::string> shipped_types() {
  Registry reg;
  PluginReport rep = load_plugins(reg, {GF_PLUGIN_DIR});
  EXPECT_TRUE(rep.errors.empty());
  return reg.types();
}

TEST(ToolsGuard, NoSourceUnderToolsNamesAShippedNodeType) {
  const auto types = shipped_types();
  ASSERT_GT(types.size(), 15u);
  std::vector<std::string> hits;
  for (auto& e : fs::recursive_directory_iterator(std::string(GF_SOURCE_DIR) + "/tools")) {
    if (!e.is_regular_file()) continue;
    const std::string text = read_file(e.path().string());
    for (auto& t : types)
      if (std::regex_search(text, std::regex("\\b" + t + "\\b"))) hits.push_back(e.path().filename().string() + ": " + t);
  }
  EXPECT_TRUE(hits.empty()) << "the command must name no node type; found:\n  " << [&] {
    std::string s;
    for (auto& h : hits) s += h + "\n  ";
    return s;
  }();
}

TEST(ToolsGuard, TheCommandLinksNoPluginTarget) {
  std::istringstream lists(read_file(GF_LINK_LISTS));
  std::string tools_line, plugins_line;
  std::getline(lists, tools_line);
  std::getline(lists, plugins_line);
  const auto tools = split(tools_line, ',');
  ASSERT_FALSE(tools.empty());
  std::set<std::string> plugin_side;  // every plugin target and what it links, but core and its companions
  for (auto& l : split(plugins_line, ','))
    if (l.rfind("gestureflow_", 0) != 0 && l.find("::") == std::string::npos && l.find('/') == std::string::npos &&
        l.rfind("opencv", 0) != 0 && l != "yaml-cpp")
      plugin_side.insert(l);
  ASSERT_TRUE(plugin_side.count("gf_classifiers"));
  ASSERT_TRUE(plugin_side.count("gf_learn")) << "the classifiers' own static library is on the plugin side";
  for (auto& t : tools) EXPECT_FALSE(plugin_side.count(t)) << "gestureflow links " << t << ", which is plugin code";
}

// A small labeled synthetic set and a P1 pipeline ending in the test plugin's KnnClassifier.
class KnnPlugin : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir("gf_knn");
    std::string out;
    ASSERT_EQ(shell(std::string(GF_CLI) + " synth --out " + q(dir_->str("data")) +
                        " --per-class 12 --persons 6 --seed 5 --difficulty easy --width 320 --height 240 2>&1",
                    out),
              0)
        << out;
    std::ofstream(dir_->str("knn.yaml")) << "name: p1_knn\n"
                                            "include: [" << GF_SOURCE_DIR << "/pipelines/include/p1_core.yaml]\n"
                                            "nodes:\n"
                                            "  - id: data\n"
                                            "    type: ImageFolderSource\n"
                                            "    params: {path: " << dir_->str("data/manifest.csv") << ", split: test, split_by: group}\n"
                                            "    outputs: {FRAME: frames}\n"
                                            "  - id: knn\n"
                                            "    type: KnnClassifier\n"
                                            "    params: {model: " << dir_->str("knn.model") << ", k: 3}\n"
                                            "    inputs: {FEATURES: p1.features}\n"
                                            "    outputs: {GESTURE: knn.gesture, NEIGHBOURS: knn.neighbours}\n"
                                            "  - id: vote\n"
                                            "    type: NeighbourVote\n"
                                            "    inputs: {NEIGHBOURS: knn.neighbours}\n"
                                            "    outputs: {GESTURE: vote.gesture}\n"
                                            "  - id: results\n"
                                            "    type: ResultsWriter\n"
                                            "    params: {path: " << dir_->str("knn.jsonl") << ", pipeline: p1_knn}\n"
                                            "    inputs: {FRAME: frames, GESTURE: knn.gesture}\n";
  }
  static void TearDownTestSuite() { delete dir_; }
  static TempDir* dir_;
};
TempDir* KnnPlugin::dir_ = nullptr;

TEST_F(KnnPlugin, InspectShowsItsTrainerOptions) {
  std::string out;
  ASSERT_EQ(shell(kCli + " inspect KnnClassifier 2>&1", out), 0) << out;
  EXPECT_NE(out.find("trainer: learns from the FEATURES packets of labeled frames; writes param 'model'"), std::string::npos) << out;
  EXPECT_NE(out.find("trainer options (--opt NAME=VALUE):"), std::string::npos) << out;
  EXPECT_NE(out.find("  standardize    bool"), std::string::npos) << out;
  EXPECT_NE(out.find("max_per_class"), std::string::npos) << out;
  EXPECT_NE(out.find("NEIGHBOURS  Neighbours"), std::string::npos) << "the plugin's own packet type\n" << out;
  ASSERT_EQ(shell(kCli + " plugins 2>&1", out), 0) << out;
  EXPECT_NE(out.find("KnnClassifier - k nearest neighbours on the features (a test plugin) [trainable]"), std::string::npos) << out;
  EXPECT_NE(out.find(" Neighbours"), std::string::npos) << out;
}

TEST_F(KnnPlugin, TrainTrainsItAndEvaluatesTheRealNode) {
  std::string out;
  const std::string rep = dir_->str("train.json");
  ASSERT_EQ(shell(kCli + " train " + q(dir_->str("knn.yaml")) + " --split person --opt max_per_class=1000 --report " + q(rep) +
                      " 2>&1",
                  out),
            0)
      << out;
  EXPECT_NE(out.find("train: " + dir_->str("knn.yaml") + ", node knn (KnnClassifier), FEATURES from 'p1.features'"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("knn: "), std::string::npos) << "the plugin's own report line\n" << out;
  ASSERT_TRUE(fs::exists(dir_->str("knn.model")));
  const json r = json::parse(read_file(rep));
  EXPECT_EQ(r["type"], "KnnClassifier");
  EXPECT_GT(r["knn"]["samples"].get<int>(), 20);
  EXPECT_GT(r["test"]["images"].get<int>(), 10);
  EXPECT_GT(r["test"]["accuracy"].get<double>(), 0.5) << "well above chance (1/6) on easy scenes";
  // A bad option is refused before any work, naming the option.
  ASSERT_EQ(shell(kCli + " train " + q(dir_->str("knn.yaml")) + " --opt max_per_class=-3 2>&1", out), 2) << out;
  EXPECT_NE(out.find("param 'max_per_class': -3 is outside [0, inf)"), std::string::npos) << out;
  ASSERT_EQ(shell(kCli + " train " + q(dir_->str("knn.yaml")) + " --opt colour=red 2>&1", out), 2) << out;
  EXPECT_NE(out.find("unknown param 'colour'"), std::string::npos) << out;
  // Another trainer's legacy flag is ignored with a warning (old scripts pass --grid to every trainer).
  ASSERT_EQ(shell(kCli + " train " + q(dir_->str("knn.yaml")) + " --folds 3 --no-evaluate 2>&1", out), 0) << out;
  EXPECT_NE(out.find("--folds is not an option of KnnClassifier's trainer: ignored"), std::string::npos) << out;
}

// --augment mirror: the train part twice (as read and mirrored), the held-out part once, as without it.
TEST_F(KnnPlugin, TrainAugmentMirrorDoublesTheTrainPartOnly) {
  std::string out;
  const std::string plain = dir_->str("plain.json"), mirrored = dir_->str("mirrored.json");
  ASSERT_EQ(shell(kCli + " train " + q(dir_->str("knn.yaml")) + " --split person --out " + q(dir_->str("plain.model")) +
                      " --report " + q(plain) + " 2>&1",
                  out),
            0)
      << out;
  ASSERT_EQ(shell(kCli + " train " + q(dir_->str("knn.yaml")) + " --split person --augment mirror --out " +
                      q(dir_->str("mirrored.model")) + " --report " + q(mirrored) + " 2>&1",
                  out),
            0)
      << out;
  EXPECT_NE(out.find(", each also mirrored (--augment mirror)"), std::string::npos) << out;
  const json a = json::parse(read_file(plain)), b = json::parse(read_file(mirrored));
  EXPECT_EQ(a["augment"], "none");
  EXPECT_EQ(b["augment"], "mirror");
  EXPECT_EQ(b["knn"]["samples"].get<int>(), 2 * a["knn"]["samples"].get<int>());
  EXPECT_EQ(b["test"]["images"], a["test"]["images"]);
  ASSERT_EQ(shell(kCli + " train " + q(dir_->str("knn.yaml")) + " --augment flip 2>&1", out), 2) << out;
  EXPECT_NE(out.find("--augment"), std::string::npos) << out;
  EXPECT_NE(out.find("mirror"), std::string::npos) << out;
}

TEST_F(KnnPlugin, CompareAutoTrainsItBesideP1sSvm) {
  std::string out;
  const std::string rep = dir_->str("compare.json");
  ASSERT_EQ(shell("cd " + q(dir_->str()) + " && " + kCli + " compare --dataset " + q(dir_->str("data/manifest.csv")) +
                      " --train-split person --retrain --grid coarse --models " + q(dir_->str("models")) + " " +
                      q(std::string(GF_SOURCE_DIR) + "/pipelines/p1_svm.yaml") + " " + q(dir_->str("knn.yaml")) +
                      " --json " + q(rep) + " 2>&1",
                  out),
            0)
      << out;
  EXPECT_NE(out.find("compare: training p1_svm:svm (SvmClassifier)"), std::string::npos) << out;
  EXPECT_NE(out.find("compare: training p1_knn:knn (KnnClassifier)"), std::string::npos) << out;
  const json r = json::parse(read_file(rep));
  std::set<std::string> trained;
  for (auto& [name, p] : r["pipelines"].items())
    for (auto& m : p["models"]) {
      EXPECT_EQ(m["provenance"], "trained") << name;
      trained.insert(m["type"].get<std::string>());
    }
  EXPECT_TRUE(trained.count("KnnClassifier") && trained.count("SvmClassifier")) << r["pipelines"].dump();
}

// Ctrl-C during `train` (TestSlowTrainer and a slow TestIoSource, test plugins): the pass under way stops, a trainer
// that polls TrainContext::stop returns before writing, and the command exits 130 saying what was written.
class TrainInterrupt : public ::testing::Test {
 protected:
  // Runs train in the background on a pipeline whose source reads `count` frames `period_ms` apart, waits for the
  // file `mark` (made by the source at its first frame, or by the trainer when fit() starts) and `after` s more,
  // sends one SIGINT (as Ctrl-C) and waits; returns the exit code and the output, and the seconds from the signal to
  // the exit in `stop_s`.
  int train(const std::string& count, double period_ms, const std::string& options, const std::string& mark, double after,
            std::string& out, double& stop_s) {
    std::ofstream(dir_.str("slow.yaml")) << "nodes:\n"
                                            "  - {id: src, type: TestIoSource, params: {count: " << count << ", period_ms: " << period_ms
                                         << ", label: g" << (mark == "source" ? ", mark: " + this->mark() : std::string())
                                         << "}, outputs: {FRAME: frames}}\n"
                                            "  - {id: slow, type: TestSlowTrainer, params: {model: " << model() << "}, inputs: {FRAME: frames}}\n";
    const std::string opts = options + (mark == "fit" ? " --opt mark=" + this->mark() : std::string());
    const std::string log = dir_.str("train.log");
    const std::string script =
        std::string(GF_CLI) + " --plugin-dir " + GF_TEST_PLUGIN_DIR + " train " + dir_.str("slow.yaml") + " " + opts +
        " --report " + report() + " > " + log + " 2>&1 & pid=$!\n"
        "while [ ! -e " + this->mark() + " ] && kill -0 $pid 2>/dev/null; do sleep 0.02; done\n"
        "sleep " + std::to_string(after) + "\n"
        "t0=$(date +%s%N); kill -INT $pid; wait $pid; rc=$?; t1=$(date +%s%N)\n"
        "echo \"stop_ns=$((t1 - t0))\"; cat " + log + "; exit $rc\n";
    std::ofstream(dir_.str("train.sh")) << script;
    const int rc = shell("sh " + dir_.str("train.sh"), out);
    std::smatch m;
    stop_s = std::regex_search(out, m, std::regex(R"(stop_ns=(\d+))")) ? std::stod(m[1]) / 1e9 : -1;
    return rc;
  }
  std::string model() const { return dir_.str("slow.model"); }
  std::string report() const { return dir_.str("slow.json"); }
  std::string mark() const { return dir_.str("started"); }
  TempDir dir_{"gf_train_int"};
};

TEST_F(TrainInterrupt, DuringTheFeaturePassNoModelIsWritten) {
  std::string out;
  double stop_s = 0;
  const int rc = train("100000", 10, "", "source", 0.3, out, stop_s);
  EXPECT_EQ(rc, 130) << out;
  EXPECT_TRUE(std::regex_search(out, std::regex(R"(error: interrupted by SIGINT while reading FRAME \(\d+ images\): no model written)"))) << out;
  EXPECT_GE(stop_s, 0) << out;
  EXPECT_LT(stop_s, 1.0) << "stopped within 1 s of the signal";
  std::printf("train: Ctrl-C during the feature pass: exit %.2f s after the signal\n", stop_s);
  EXPECT_FALSE(fs::exists(model()));
  EXPECT_FALSE(fs::exists(report()));
}

TEST_F(TrainInterrupt, DuringAFitThatPollsStopNoModelIsWritten) {
  std::string out;
  double stop_s = 0;
  const int rc = train("20", 1, "--opt seconds=30", "fit", 0.3, out, stop_s);
  EXPECT_EQ(rc, 130) << out;
  EXPECT_NE(out.find("error: interrupted by SIGINT during training: no model written"), std::string::npos) << out;
  EXPECT_GE(stop_s, 0) << out;
  EXPECT_LT(stop_s, 1.0) << out;
  std::printf("train: Ctrl-C during fit(): exit %.2f s after the signal\n", stop_s);
  EXPECT_FALSE(fs::exists(model()));
  EXPECT_FALSE(fs::exists(report()));
  for (auto& e : fs::directory_iterator(dir_.path)) EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << e.path();
}

TEST_F(TrainInterrupt, AFitThatDoesNotPollFinishesAndTheCommandSaysSo) {
  std::string out;
  double stop_s = 0;
  const int rc = train("20", 1, "--opt seconds=1.5 --opt poll=false", "fit", 0.3, out, stop_s);
  EXPECT_EQ(rc, 130) << out;
  EXPECT_NE(out.find("error: interrupted by SIGINT at the end of training: the model was written (" + model() +
                     "); no evaluation, no report"),
            std::string::npos)
      << out;
  EXPECT_TRUE(fs::exists(model()));
  EXPECT_FALSE(fs::exists(report()));
}

TEST(SourceUris, RunSourceResolvesThroughWhatSourcesDeclare) {
  TempDir d("gf_uris");
  std::string out;
  ASSERT_EQ(shell(std::string(GF_CLI) + " synth --video " + q(d.str("clip.avi")) + " --sequence 2:1,3:1 --fps 10 2>&1", out), 0) << out;
  const std::string pipe = std::string(GF_SOURCE_DIR) + "/pipelines/p2_rules.yaml";
  const std::string sets = " --set results.path=" + q(d.str("r.jsonl")) + " --set overlay.path=" + q(d.str("o.avi"));
  // A file by its extension (VideoFileSource declares .avi), and the same by its scheme.
  for (const std::string& uri : {d.str("clip.avi"), "video:" + d.str("clip.avi")}) {
    ASSERT_EQ(shell(std::string(GF_CLI) + " run " + q(pipe) + " --source " + q(uri) + sets + " 2>&1", out), 0) << out;
    EXPECT_NE(out.find("node 'camera' is now a VideoFileSource"), std::string::npos) << out;
    std::istringstream lines(read_file(d.str("r.jsonl")));
    std::string line;
    int n = 0;
    while (std::getline(lines, line)) n += !line.empty();
    EXPECT_EQ(n, 20) << "2 s at 10 fps";
  }
  ASSERT_EQ(shell(std::string(GF_CLI) + " run " + q(pipe) + " --source bogus:1 2>&1", out), 2) << out;
  EXPECT_NE(out.find("error: --source: 'bogus:1' is not a scheme a loaded source declares ("), std::string::npos) << out;
  EXPECT_NE(out.find("camera:, dataset:"), std::string::npos) << out;
}

TEST(PacketTypes, APluginTypeIsCheckedAcrossPlugins) {
  Registry reg;
  PluginReport rep = load_plugins(reg, {GF_PLUGIN_DIR, GF_SDK_PLUGIN_DIR});
  ASSERT_TRUE(rep.errors.empty());
  const std::string head =
      "nodes:\n"
      "  - {id: src, type: SynthSource, params: {count: 3}, outputs: {FRAME: frames}}\n"
      "  - {id: skin, type: SkinYCbCrOtsu, inputs: {FRAME: frames}, outputs: {MASK: skin}}\n"
      "  - {id: gate, type: RegionGateP1, inputs: {MASK: skin}, outputs: {MASK: hand, REGIONS: regions}}\n"
      "  - {id: f, type: ContourHuFingertips, inputs: {REGIONS: regions}, outputs: {FEATURES: features}}\n"
      "  - {id: knn, type: KnnClassifier, params: {model: m}, inputs: {FEATURES: features},\n"
      "     outputs: {GESTURE: g, NEIGHBOURS: nb}}\n";
  Diagnostics ok;
  validate_graph(parse_graph_string(head + "  - {id: vote, type: NeighbourVote, inputs: {NEIGHBOURS: nb}, outputs: {GESTURE: v}}\n",
                                    "ok.yaml", ok),
                 reg, ok);
  EXPECT_TRUE(ok.empty()) << ok.str();
  Diagnostics bad;
  validate_graph(parse_graph_string(head + "  - {id: rule, type: FingerCountRule, inputs: {FEATURES: nb}, outputs: {GESTURE: r}}\n",
                                    "bad.yaml", bad),
                 reg, bad);
  EXPECT_NE(bad.str().find("bad.yaml:8:58: node 'rule' (FingerCountRule): input 'FEATURES' expects Features but stream 'nb' "
                           "carries Neighbours from node 'knn' (KnnClassifier) output 'NEIGHBOURS'"),
            std::string::npos)
      << bad.str();
  EXPECT_EQ(register_packet_type("Neighbours"), register_packet_type("Neighbours"));
  // A plugin that registers another struct under "Neighbours" is refused, naming both types; nothing of it loads.
  PluginReport alias = load_plugins(reg, {GF_ALIAS_PLUGIN_DIR});
  ASSERT_EQ(alias.errors.size(), 1u);
  EXPECT_NE(alias.errors[0].find("packet type 'Neighbours' is already registered for C++ type"), std::string::npos)
      << alias.errors[0];
  EXPECT_NE(alias.errors[0].find("would alias two payloads"), std::string::npos) << alias.errors[0];
  EXPECT_EQ(reg.find("AliasSink"), nullptr);
  EXPECT_EQ(register_packet_type("Frame"), PortType::Frame);
  EXPECT_STREQ(port_type_name(register_packet_type("Neighbours")), "Neighbours");
}

// include: {file, as, params, replace}
class IncludeOverrides : public ::testing::Test {
 protected:
  void SetUp() override {
    load_plugins();
    std::ofstream(dir_.str("part.yaml")) << "nodes:\n"
                                            "  - id: a\n"
                                            "    type: Identity\n"
                                            "    params: {sleep_ms: 0}\n"
                                            "    inputs: {IN: frames}\n"
                                            "    outputs: {OUT: mid}\n"
                                            "  - id: b\n"
                                            "    type: Identity\n"
                                            "    inputs: {IN: mid}\n"
                                            "    outputs: {OUT: out}\n";
  }
  GraphConfig parse(const std::string& include, Diagnostics& d) {
    const std::string text = "include:\n" + include +
                             "nodes:\n"
                             "  - {id: src, type: SyntheticSource, params: {count: 2}, outputs: {FRAME: frames}}\n";
    std::ofstream(dir_.str("top.yaml")) << text;
    GraphConfig cfg = parse_graph_file(dir_.str("top.yaml"), d);
    validate_graph(cfg, Registry::global(), d);
    return cfg;
  }
  TempDir dir_{"gf_include"};
};

TEST_F(IncludeOverrides, NamespacePrefixesNodesAndTheStreamsItMakes) {
  Diagnostics d;
  GraphConfig cfg = parse("  - {file: part.yaml, as: left}\n  - {file: part.yaml, as: right}\n", d);
  ASSERT_TRUE(d.empty()) << d.str();
  ASSERT_TRUE(cfg.find_node("left/a") && cfg.find_node("right/b"));
  EXPECT_EQ(cfg.find_node("left/a")->inputs[0].stream, "frames") << "a stream it only reads stays shared";
  EXPECT_EQ(cfg.find_node("right/b")->inputs[0].stream, "right/mid");
  EXPECT_EQ(split_namespace("right/b").first, "right");
  auto g = Graph::create(cfg, Registry::global(), d);
  ASSERT_TRUE(g) << d.str();
  EXPECT_TRUE(g->run().ok);
}

TEST_F(IncludeOverrides, ParamsAndReplaceChangeOneStage) {
  Diagnostics d;
  GraphConfig cfg = parse("  - file: part.yaml\n"
                          "    params: {a: {sleep_ms: 2}}\n"
                          "    replace: {b: {type: Blend, params: {alpha: 0.25}}}\n",
                          d);
  // Blend has inputs A and B: the replaced node keeps b's bindings (IN, OUT), which Blend does not have.
  EXPECT_NE(d.str().find("node 'b' (Blend): unknown input port 'IN'"), std::string::npos) << d.str();
  Diagnostics d2;
  cfg = parse("  - file: part.yaml\n"
              "    params: {a: {sleep_ms: 2}}\n"
              "    replace: {b: {type: Identity, params: {sleep_ms: 1}}}\n",
              d2);
  ASSERT_TRUE(d2.empty()) << d2.str();
  EXPECT_EQ(cfg.find_node("a")->params.at("sleep_ms").value.as<int>(), 2);
  EXPECT_EQ(cfg.find_node("a")->params.at("sleep_ms").loc.line, 3) << "the override's location is the includer's";
  EXPECT_EQ(cfg.find_node("b")->params.at("sleep_ms").value.as<int>(), 1);
}

TEST_F(IncludeOverrides, ErrorsNameTheFileLineAndField) {
  Diagnostics d;
  parse("  - file: part.yaml\n"
        "    as: p/q\n"
        "    params: {c: {sleep_ms: 2}}\n"
        "    replace: {a: {params: {sleep_ms: 1}}}\n"
        "    colour: red\n",
        d);
  const std::string top = dir_.str("top.yaml");
  const std::string s = d.str();
  EXPECT_NE(s.find(top + ":3:9: include: 'as' must be a namespace name without '/', '.' or spaces, got 'p/q'"), std::string::npos) << s;
  EXPECT_NE(s.find(top + ":4:14: include 'part.yaml': no node 'c' in it; did you mean 'a'?"), std::string::npos) << s;
  EXPECT_NE(s.find(top + ":5:18: include 'part.yaml': replacing node 'a' needs {type: T, params: {...}}, got a map"), std::string::npos) << s;
  EXPECT_NE(s.find(top + ":6:5: include: unknown key 'colour'"), std::string::npos) << s;
}

TEST(GraphModelTest, OneStructureForEdgesOrderAndReach) {
  load_plugins();
  GraphConfig cfg = config(
      "nodes:\n"
      "  - {id: src, type: SyntheticSource, params: {count: 1}, outputs: {FRAME: f}}\n"
      "  - {id: x, type: Identity, inputs: {IN: f}, outputs: {OUT: a}}\n"
      "  - {id: y, type: Identity, inputs: {IN: f}, outputs: {OUT: b}}\n"
      "  - {id: mix, type: Blend, inputs: {A: a, B: b}, outputs: {OUT: m}}\n");
  const GraphModel m = GraphModel::build(cfg);
  EXPECT_EQ(m.order, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(m.producer_of("b"), 2);
  EXPECT_EQ(m.upstream(3), (std::set<int>{0, 1, 2, 3}));
  EXPECT_EQ(m.downstream(1), (std::set<int>{1, 3}));
  EXPECT_EQ(m.consumers.at("f").size(), 2u);
  EXPECT_EQ(m.sources(cfg, m.upstream(3)), (std::vector<int>{0}));
  EXPECT_EQ(topological_order(cfg), m.order);
}

}  // namespace
}  // namespace gf::test
