#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "test_env.hpp"

using namespace gf;
namespace fs = std::filesystem;

namespace {
const char* kChain = R"(
name: chain
threads: 0
streams:
  a: {policy: drop_oldest, capacity: 3}
nodes:
  - id: src
    type: SyntheticSource
    params: {count: 5, width: 32, height: 24}
    outputs: {FRAME: a}
  - id: p2
    type: Identity
    inputs: {IN: b}
    outputs: {OUT: c}
  - id: p1
    type: Identity
    params: {sleep_ms: 0.5}
    inputs: {IN: a}
    outputs: {OUT: b}
)";

std::string errors_of(const std::string& yaml) {
  test::load_plugins();
  Diagnostics d;
  GraphConfig cfg = parse_graph_string(yaml, "t.yaml", d);
  if (d.empty()) validate_graph(cfg, Registry::global(), d);
  return d.str();
}
}  // namespace

TEST(GraphConfig, ParsesNodesStreamsAndSettings) {
  GraphConfig cfg = test::config(kChain);
  EXPECT_EQ(cfg.name, "chain");
  EXPECT_EQ(cfg.threads, 0);
  ASSERT_EQ(cfg.nodes.size(), 3u);
  EXPECT_EQ(cfg.nodes[2].id, "p1");
  EXPECT_EQ(cfg.nodes[2].loc.line, 15);
  EXPECT_EQ(cfg.nodes[2].loc.col, 5);
  EXPECT_EQ(cfg.nodes[2].params.at("sleep_ms").value.as<double>(), 0.5);
  ASSERT_NE(cfg.find_stream("a"), nullptr);
  EXPECT_EQ(*cfg.find_stream("a")->policy, QueuePolicy::DropOldest);
  EXPECT_EQ(*cfg.find_stream("a")->capacity, 3);
}

TEST(GraphConfig, TopologicalOrderFollowsStreamsNotFileOrder) {
  GraphConfig cfg = test::config(kChain);
  EXPECT_EQ(topological_order(cfg), (std::vector<int>{0, 2, 1}));
}

TEST(GraphConfig, ResolvedParamsFillDefaults) {
  GraphConfig cfg = test::config(kChain);
  Params p = resolve_params(cfg.nodes[2], Registry::global().find("Identity")->spec);
  EXPECT_DOUBLE_EQ(p.get<double>("sleep_ms"), 0.5);
  EXPECT_EQ(p.get<long long>("fail_every"), 0);
  EXPECT_FALSE(p.get<bool>("throw"));
}

TEST(GraphConfig, OverridesSetParamsAndAreValidated) {
  test::load_plugins();
  Diagnostics d;
  GraphConfig cfg = parse_graph_string(kChain, "t.yaml", d);
  apply_overrides(cfg, {"src.count=12", "p1.sleep_ms=-3", "px.sleep_ms=1", "nonsense"}, d);
  validate_graph(cfg, Registry::global(), d);
  EXPECT_EQ(d.str(),
            "--set p1.sleep_ms=-3: node 'p1' (Identity): param 'sleep_ms': -3 is outside [0, 600000]\n"
            "--set px.sleep_ms=1: no node 'px' in the pipeline; did you mean 'p2'?\n"
            "--set nonsense: expected node.param=value\n");
  EXPECT_EQ(cfg.nodes[0].params.at("count").value.as<int>(), 12);
}

TEST(GraphConfig, IncludeResolvesRelativeToTheIncludingFile) {
  fs::path dir = fs::temp_directory_path() / ("gf_inc_" + std::to_string(getpid()));
  fs::create_directories(dir / "sub");
  std::ofstream(dir / "sub" / "branch.yaml") << "threads: 3\nnodes:\n  - id: pass\n    type: Identity\n"
                                                "    inputs: {IN: frames}\n    outputs: {OUT: out}\n";
  std::ofstream(dir / "top.yaml") << "threads: 0\ninclude: [sub/branch.yaml]\nnodes:\n  - id: src\n"
                                     "    type: SyntheticSource\n    outputs: {FRAME: frames}\n";
  test::load_plugins();
  Diagnostics d;
  GraphConfig cfg = parse_graph_file((dir / "top.yaml").string(), d);
  validate_graph(cfg, Registry::global(), d);
  EXPECT_TRUE(d.empty()) << d.str();
  ASSERT_EQ(cfg.nodes.size(), 2u);
  EXPECT_EQ(cfg.threads, 0) << "the top-level file's settings win";
  EXPECT_EQ(cfg.nodes[0].id, "pass");
  EXPECT_EQ(cfg.nodes[0].loc.file, (dir / "sub" / "branch.yaml").lexically_normal().string());
  fs::remove_all(dir);
}

TEST(GraphConfig, IncludeCycleIsAnError) {
  fs::path dir = fs::temp_directory_path() / ("gf_cyc_" + std::to_string(getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "a.yaml") << "include: b.yaml\n";
  std::ofstream(dir / "b.yaml") << "include: a.yaml\n";
  Diagnostics d;
  parse_graph_file((dir / "a.yaml").string(), d);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d.items()[0].message, "include cycle: '" + (dir / "a.yaml").string() + "' is already being included");
  EXPECT_EQ(d.items()[0].loc.line, 1);
  fs::remove_all(dir);
}

TEST(GraphConfig, CollectsEveryErrorInOnePass) {
  std::string e = errors_of(R"(nodes:
  - id: src
    type: SyntheticSource
    params: {count: -1, colour: red}
    outputs: {FRAME: frames}
  - id: src
    type: Idenity
    inputs: {IN: frames}
)");
  EXPECT_EQ(e,
            "t.yaml:4:21: node 'src' (SyntheticSource): param 'count': -1 is outside [0, 1000000000]\n"
            "t.yaml:4:25: node 'src' (SyntheticSource): unknown param 'colour'; expected one of 'count', 'width', "
            "'height', 'fps', 'pattern', 'seed', 'live', 'share'\n"
            "t.yaml:6:9: duplicate node id 'src' (first defined at t.yaml:2:9)\n"
            "t.yaml:7:11: node 'src': unknown node type 'Idenity'; did you mean 'Identity'?\n");
}

TEST(ParamChecks, EveryParamType) {
  test::load_plugins();
  const NodeSpec& spec = Registry::global().find("TestSpec")->spec;
  auto check = [&](const std::string& yaml) {
    NodeConfig n;
    n.id = "s";
    n.type = "TestSpec";
    YAML::Node p = YAML::Load(yaml);
    for (auto it = p.begin(); it != p.end(); ++it) n.params[it->first.Scalar()] = ParamValue{it->second, {}, {}};
    Diagnostics d;
    check_node_params(n, spec, d);
    std::string s;
    for (auto& x : d.items()) s += x.message + "\n";
    return s;
  };
  EXPECT_EQ(check("{model: m}"), "");
  EXPECT_EQ(check("{}"), "node 's' (TestSpec): missing required param 'model' (string)\n");
  EXPECT_EQ(check("{model: m, mean: [1, 2, 3]}"), "node 's' (TestSpec): param 'mean': expected 2 numbers, got 3\n");
  EXPECT_EQ(check("{model: m, mean: [1, 300]}"),
            "node 's' (TestSpec): param 'mean': element 1: 300 is outside [0, 255]\n");
  EXPECT_EQ(check("{model: m, mean: 4}"), "node 's' (TestSpec): param 'mean': expected list of double, got '4'\n");
  EXPECT_EQ(check("{model: m, labels: [a, [b]]}"),
            "node 's' (TestSpec): param 'labels': element 1: expected string, got a list\n");
  EXPECT_EQ(check("{model: m, mapping: [1]}"), "node 's' (TestSpec): param 'mapping': expected map, got a list\n");
  EXPECT_EQ(check("{model: m, sigma: 0}"), "node 's' (TestSpec): param 'sigma': 0 is outside (0, 50]\n");
  EXPECT_EQ(check("{model: m, sigma: 50}"), "");
  EXPECT_EQ(check("{model: m, sigma: 1e9}"), "node 's' (TestSpec): param 'sigma': 1e9 is outside (0, 50]\n");
  EXPECT_EQ(check("{model: m, fail_open: maybe}"),
            "node 's' (TestSpec): param 'fail_open': expected bool, got 'maybe'\n");
  EXPECT_EQ(check("{model: [m]}"), "node 's' (TestSpec): param 'model': expected string, got a list\n");
}

TEST(DidYouMean, PicksTheClosestWithinReach) {
  EXPECT_EQ(did_you_mean("Idnetity", {"Identity", "Blend"}), "; did you mean 'Identity'?");
  EXPECT_EQ(did_you_mean("xyz", {"Identity", "Blend"}), "");
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
}
