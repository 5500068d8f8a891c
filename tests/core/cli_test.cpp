// The `gestureflow` command, run as a user runs it: golden validation errors, exit codes, plugins, inspect,
// rejected plugins, the demo, and docs/nodes.md kept in step with the node specs.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "gf/files.hpp"
#include "test_env.hpp"

namespace fs = std::filesystem;
using gf::test::read_file;
using gf::test::shell;

namespace {
const std::string kCli = GF_CLI;
const std::string kInvalid = std::string(GF_SOURCE_DIR) + "/tests/data/invalid";
// The CLI with the test-only node types, and no plugin path inherited from the user's environment.
std::string cli() { return "env -u GESTUREFLOW_PLUGIN_PATH " + kCli + " --plugin-dir " + GF_TEST_PLUGIN_DIR + " "; }
std::string trim(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}
}  // namespace

TEST(CliGolden, EveryInvalidPipelinePrintsExactlyItsErrorsAndExits2) {
  std::vector<fs::path> files;
  for (auto& e : fs::directory_iterator(kInvalid))
    if (e.path().extension() == ".yaml") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  ASSERT_GE(files.size(), 20u);
  const bool update = std::getenv("GF_UPDATE_GOLDEN") != nullptr;
  for (auto& f : files) {
    SCOPED_TRACE(f.filename().string());
    fs::path args = f;
    args.replace_extension(".args");
    std::string extra = fs::exists(args) ? trim(read_file(args.string())) : "";
    std::string out;
    int rc = shell("cd " + kInvalid + " && " + cli() + "validate " + f.filename().string() + " " + extra +
                       " 2>&1 >/dev/null",
                   out);
    EXPECT_EQ(rc, 2);
    fs::path expected = f;
    expected.replace_extension(".expected");
    if (update) std::ofstream(expected) << out;
    ASSERT_TRUE(fs::exists(expected)) << "no golden file " << expected;
    EXPECT_EQ(out, read_file(expected.string()));
  }
}

TEST(Cli, ValidateAcceptsTheShippedPipelines) {
  std::string out;
  for (auto& e : fs::directory_iterator(std::string(GF_SOURCE_DIR) + "/pipelines")) {
    if (e.path().extension() != ".yaml") continue;
    int rc = shell(cli() + "validate " + e.path().string() + " 2>&1", out);
    EXPECT_EQ(rc, 0) << e.path() << "\n" << out;
  }
}

TEST(Cli, RunsTheDemoAndPrintsStats) {
  std::string out;
  int rc = shell(cli() + "run " + GF_SOURCE_DIR + "/pipelines/demo_core.yaml --set camera.count=40 --stats 2>&1", out);
  ASSERT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("count: 40 frames, seq 0..39, 0 skipped"), std::string::npos) << out;
  EXPECT_NE(out.find("median_us"), std::string::npos);
  EXPECT_NE(out.find("frames -> mix"), std::string::npos);
}

TEST(Cli, InFlightBoundsTheFramesTheGraphHoldsAtOnce) {
  // P2 with its overlay video on 2 threads (the writer is the slow node): with --in-flight N no stream ever holds
  // more than N packets, and every frame still reaches the results.
  const std::string dir = std::filesystem::temp_directory_path().string() + "/gf_cli_in_flight_" + std::to_string(::getpid());
  for (int n : {1, 2}) {
    SCOPED_TRACE(n);
    std::string out;
    ASSERT_EQ(shell(cli() + "run " + GF_SOURCE_DIR + "/pipelines/p2_rules.yaml --set camera.count=30 --set overlay.path=" + dir +
                        "/o.avi --set results.path=" + dir + "/r.jsonl --threads 2 --stats --in-flight " + std::to_string(n) +
                        " 2>&1",
                    out),
              0)
        << out;
    std::istringstream lines(out.substr(out.find("stream -> consumer")));
    std::string line;
    std::getline(lines, line);
    int streams = 0;
    while (std::getline(lines, line) && line.find(" -> ") != std::string::npos) {
      const int depth = std::stoi(line.substr(line.find_last_of(' ') + 1));
      EXPECT_LE(depth, n) << line;
      ++streams;
    }
    EXPECT_GE(streams, 10) << out;
    std::ifstream results(dir + "/r.jsonl");
    int records = 0;
    for (std::string r; std::getline(results, r);) records += r.find("\"frame\":") != std::string::npos;
    EXPECT_EQ(records, 30);
  }
  std::string out;
  EXPECT_EQ(shell(cli() + "run " + GF_SOURCE_DIR + "/pipelines/p2_rules.yaml --in-flight -1 2>&1", out), 2) << out;
  EXPECT_NE(out.find("--in-flight"), std::string::npos) << out;
  std::filesystem::remove_all(dir);
}

TEST(Cli, GlobalOptionsWorkAfterTheSubcommandAndLogLevelsComeFromFlagsOrTheEnvironment) {
  const std::string run = "run " + std::string(GF_SOURCE_DIR) + "/pipelines/demo_core.yaml --set camera.count=5";
  std::string out;
  // The default shows info lines; --log-level after the subcommand, -q, and SPDLOG_LEVEL all silence them.
  ASSERT_EQ(shell(cli() + run + " 2>&1", out), 0) << out;
  EXPECT_NE(out.find("[info] done in"), std::string::npos) << out;
  for (const std::string& how : {cli() + run + " --log-level warn", cli() + run + " -q", cli() + "-q " + run,
                                "SPDLOG_LEVEL=warn " + cli() + run, "SPDLOG_LEVEL=other=info,gestureflow=warn " + cli() + run}) {
    ASSERT_EQ(shell(how + " 2>&1", out), 0) << how << "\n" << out;
    EXPECT_EQ(out.find("[info]"), std::string::npos) << how << "\n" << out;
  }
  // -v shows debug lines; --log-level wins over SPDLOG_LEVEL; a bad level names where it came from.
  ASSERT_EQ(shell("SPDLOG_LEVEL=warn " + cli() + run + " --log-level info 2>&1", out), 0) << out;
  EXPECT_NE(out.find("[info] done in"), std::string::npos) << out;
  EXPECT_EQ(shell("SPDLOG_LEVEL=loud " + cli() + run + " 2>&1", out), 2);
  EXPECT_NE(out.find("error: SPDLOG_LEVEL: unknown level 'loud'"), std::string::npos) << out;
  // --log-file gets the same lines.
  const std::string log = std::filesystem::temp_directory_path().string() + "/gf_cli_log_" + std::to_string(::getpid()) + "/run.log";
  ASSERT_EQ(shell(cli() + run + " --log-file " + log + " 2>&1", out), 0) << out;
  std::ifstream in(log);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("[info] done in"), std::string::npos) << text;
  std::filesystem::remove_all(std::filesystem::path(log).parent_path());
}

TEST(Cli, ShowWithoutADisplaySaysSoAndStillWrites) {
  const std::string dir = std::filesystem::temp_directory_path().string() + "/gf_cli_show_" + std::to_string(::getpid());
  std::string out;
  ASSERT_EQ(shell("env -u DISPLAY -u WAYLAND_DISPLAY " + cli() + "run " + GF_SOURCE_DIR +
                      "/pipelines/p2_rules.yaml --set camera.count=3 --set overlay.path=" + dir + "/o.avi --set results.path=" + dir +
                      "/r.jsonl --show 2>&1",
                  out),
            0)
      << out;
  EXPECT_NE(out.find("--show: no display (DISPLAY and WAYLAND_DISPLAY are unset), so no window; " + dir + "/o.avi is still written"),
            std::string::npos)
      << out;
  EXPECT_TRUE(std::filesystem::exists(dir + "/o.avi"));
  // The end of the run: the files, P2's accuracy on the labeled scenes, a summary beside them.
  EXPECT_NE(out.find("outputs of "), std::string::npos) << out;
  EXPECT_NE(out.find("accuracy on labeled frames"), std::string::npos) << out;
  EXPECT_NE(out.find("summary: " + dir + "/summary.md"), std::string::npos) << out;
  EXPECT_TRUE(std::filesystem::exists(dir + "/summary.md"));
  // A pipeline with nothing to show is refused before anything runs.
  EXPECT_EQ(shell(cli() + "run " + GF_SOURCE_DIR + "/pipelines/demo_core.yaml --show 2>&1", out), 2);
  EXPECT_NE(out.find("error: --show: no node in "), std::string::npos) << out;
  std::filesystem::remove_all(dir);
}

// run --watch, as a user editing the file in another window: a changed param is in the output from the frame the
// swap names on, the results file is not started again, an invalid edit prints its error with the line and the
// old graph runs on.
TEST(Cli, WatchSwapsAValidEditInAndKeepsTheOldGraphOnAnInvalidOne) {
  const fs::path dir = fs::temp_directory_path() / ("gf_cli_watch_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string yaml = (dir / "watch.yaml").string(), results = (dir / "r.jsonl").string();
  auto write = [&](const std::string& labels, int max_count) {
    const std::string tmp = yaml + ".new";
    std::ofstream(tmp) << "name: watch_test\ninclude:\n  - file: " << GF_SOURCE_DIR
                       << "/pipelines/include/p2_core.yaml\n    params: {p2_rule: {labels: " << labels
                       << ", max_count: " << max_count << R"(}}
nodes:
  - id: camera
    type: SynthSource
    params: {sequence: "5:7", difficulty: easy, conditions: paper, seed: 5, live: true}
    outputs: {FRAME: frames}
  - id: results
    type: ResultsWriter
    params: {path: )" << results << R"(, pipeline: p2}
    inputs: {FRAME: frames, GESTURE: p2.gesture}
)";
    fs::rename(tmp, yaml);  // as editors save: a new file in place of the old
  };
  auto records = [&] {
    std::vector<std::pair<std::uint64_t, std::string>> v;  // frame, gesture ("" for a rejection)
    std::ifstream in(results);
    for (std::string line; std::getline(in, line);) {
      if (line.empty() || line.back() != '}') continue;  // a line being written
      const auto j = nlohmann::json::parse(line);
      v.emplace_back(j["frame"].get<std::uint64_t>(), j["gesture"].is_string() ? j["gesture"].get<std::string>() : "");
    }
    return v;
  };
  write("{}", 5);
  std::string out;
  int rc = -1;
  std::thread run([&] { rc = shell(cli() + "run --watch " + yaml + " --threads 2 2>&1", out); });
  auto wait_for = [&](auto pred, double seconds) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < until) {
      if (pred()) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
  };
  ASSERT_TRUE(wait_for([&] { return records().size() >= 30; }, 20)) << "the run did not start";
  write("{1: one, 2: two, 3: three, 4: four, 5: five}", 5);
  auto has_words = [&] {
    for (auto& [f, g] : records())
      if (g == "five") return true;
    return false;
  };
  EXPECT_TRUE(wait_for(has_words, 10)) << "the edit never reached the output";
  const std::size_t before_bad = records().size();
  write("{5: five}", 500);  // max_count out of range: invalid
  ASSERT_TRUE(wait_for([&] { return records().size() >= before_bad + 30; }, 10));
  run.join();
  ASSERT_EQ(rc, 0) << out;
  if (std::getenv("GF_SHOW_OUTPUT")) std::cout << out;
  // The valid edit: a swap line naming the rebuilt node and the first frame of the new graph.
  const std::string tag = "the graph is swapped from frame ";
  const auto at = out.find(tag);
  ASSERT_NE(at, std::string::npos) << out;
  const std::uint64_t from = std::stoull(out.substr(at + tag.size()));
  EXPECT_NE(out.find("(rebuilt p2_rule)"), std::string::npos) << out;
  // The invalid edit: its error with file:line:col, and the old graph going on.
  EXPECT_NE(out.find(yaml + ":4:"), std::string::npos) << out;
  EXPECT_NE(out.find("max_count"), std::string::npos) << out;
  EXPECT_NE(out.find("watch: " + yaml + ": 1 error; the running graph goes on unchanged"), std::string::npos) << out;
  EXPECT_EQ(out.find(tag, at + 1), std::string::npos) << "the invalid edit was swapped in:\n" << out;
  // The results: every frame of the 7 s once, in order (the file was not started again, the source not restarted);
  // digits before the swap's frame, words from it on, the same words after the invalid edit.
  const auto recs = records();
  ASSERT_EQ(recs.size(), 210u);
  std::size_t digits = 0, words = 0;
  for (std::size_t i = 0; i < recs.size(); ++i) {
    ASSERT_EQ(recs[i].first, i);
    const std::string& g = recs[i].second;
    if (g.empty()) continue;
    const bool word = g.find_first_of("0123456789") == std::string::npos;
    EXPECT_EQ(word, recs[i].first >= from) << "frame " << i << ": " << g;
    (word ? words : digits)++;
  }
  EXPECT_GT(digits, 10u);
  EXPECT_GT(words, 100u);
  fs::remove_all(dir);
}

TEST(Cli, NewPluginWritesAScaffoldAndRefusesBadNames) {
  const std::string dir = std::filesystem::temp_directory_path().string() + "/gf_cli_new_" + std::to_string(::getpid());
  std::string out;
  ASSERT_EQ(shell(cli() + "new-plugin hand_count --dir " + dir + " 2>&1", out), 0) << out;
  for (const char* f : {"CMakeLists.txt", "hand_count.hpp", "hand_count.cpp", "hand_count_test.cpp", "README.md"})
    EXPECT_TRUE(std::filesystem::exists(dir + "/hand_count/" + f)) << f;
  std::ifstream src(dir + "/hand_count/hand_count.cpp");
  const std::string text((std::istreambuf_iterator<char>(src)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("s.type = \"HandCount\";"), std::string::npos) << text;
  EXPECT_NE(text.find("GF_PLUGIN(\"hand_count\""), std::string::npos) << text;
  EXPECT_EQ(shell(cli() + "new-plugin hand_count --dir " + dir + " 2>&1", out), 2);
  EXPECT_NE(out.find("exists and is not empty"), std::string::npos) << out;
  EXPECT_EQ(shell(cli() + "new-plugin Hand-Count --dir " + dir + " 2>&1", out), 2);
  EXPECT_NE(out.find("'Hand-Count' is not a plugin name"), std::string::npos) << out;
  std::filesystem::remove_all(dir);
}

// Work cut short by a signal must not look complete: run says so, exits 128 + N, and what it wrote is valid.
TEST(Cli, SigintDuringRunSaysInterruptedExits130AndKeepsValidResults) {
  const fs::path dir = fs::temp_directory_path() / ("gf_cli_sigint_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string res = (dir / "r.jsonl").string();
  std::string out;
  // An endless paced source; SIGINT once the results file has more than 10 records (at most 60 s: a fixed delay
  // was too short under ASan on a loaded machine).
  const int rc = shell("cd " + dir.string() + " && (" + kCli + " run " + GF_SOURCE_DIR +
                           "/pipelines/p2_rules.yaml --set camera.count=0 --set camera.live=true --set results.path=" + res +
                           " --set overlay.path=" + (dir / "o.avi").string() + " 2>&1 & pid=$!; i=0; " +
                           "while [ \"$(cat " + res + " 2>/dev/null | wc -l)\" -le 10 ] && [ $i -lt 600 ] && kill -0 $pid 2>/dev/null; " +
                           "do sleep 0.1; i=$((i + 1)); done; kill -INT $pid; wait $pid)",
                       out);
  EXPECT_EQ(rc, 130) << out;
  EXPECT_NE(out.find("interrupted by SIGINT after "), std::string::npos) << out;
  EXPECT_EQ(out.find("done in"), std::string::npos) << out;
  std::ifstream in(res);
  std::size_t lines = 0;
  for (std::string line; std::getline(in, line); ++lines) EXPECT_TRUE(nlohmann::json::accept(line)) << line;
  EXPECT_GT(lines, 10u);
  fs::remove_all(dir);
}

// Model files are written through a fresh file beside the target: a planted OUT.tmp link is never followed, a
// target that is not a regular file is refused, and a failed write leaves nothing behind.
TEST(Files, AtomicWriteNeitherFollowsAPlantedLinkNorReplacesADevice) {
  const fs::path dir = fs::temp_directory_path() / ("gf_files_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path victim = dir / "victim.txt", out = dir / "model.txt";
  std::ofstream(victim) << "keep me";
  fs::create_symlink(victim, dir / "model.txt.tmp");
  gf::write_file_atomic(out.string(), "model");
  EXPECT_EQ(read_file(victim.string()), "keep me");
  EXPECT_EQ(read_file(out.string()), "model");
  try {
    gf::write_file_atomic("/dev/null", "x");
    ADD_FAILURE() << "wrote over /dev/null";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/null: cannot write (it exists and is not a regular file)"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(gf::write_file_atomic((dir / "victim.txt/x").string(), "x"), std::runtime_error);  // a file as folder
  std::size_t left = 0;
  for (auto& e : fs::directory_iterator(dir)) left += e.path().filename().string().find("XXXXXX") == std::string::npos &&
                                                       e.path().filename().string().rfind(".model.txt.", 0) == 0;
  EXPECT_EQ(left, 0u) << "a temporary file was left behind";
  fs::remove_all(dir);
}

TEST(Cli, RuntimeFailureExits1WithTheNodeAndFrame) {
  std::string out;
  int rc = shell(cli() + "run " + GF_SOURCE_DIR +
                     "/pipelines/demo_core.yaml --threads 0 --set slow_branch.fail_every=1000 "
                     "--set slow_branch.fail_offset=7 --set slow_branch.sleep_ms=0 2>&1",
                 out);
  EXPECT_EQ(rc, 1);
  EXPECT_NE(out.find("error: node 'slow_branch' (Identity) failed on frame 7: planted failure"), std::string::npos)
      << out;
  EXPECT_NE(out.find("count: 7 frames, seq 0..6"), std::string::npos) << "frames before the failure were kept\n" << out;
}

TEST(Cli, InvalidArgumentsExit2) {
  std::string out;
  EXPECT_EQ(shell(cli() + "run 2>&1", out), 2);
  EXPECT_EQ(shell(cli() + "frobnicate 2>&1", out), 2);
  EXPECT_EQ(shell(cli() + "--log-level loud plugins 2>&1", out), 2);
  EXPECT_EQ(trim(out), "error: --log-level: unknown level 'loud' (trace, debug, info, warn, error, critical, off)");
  EXPECT_EQ(shell(cli() + "validate /nonexistent.yaml 2>&1", out), 2);
  EXPECT_EQ(out, "/nonexistent.yaml: cannot open pipeline file\n/nonexistent.yaml: 1 error\n");
  EXPECT_EQ(shell(cli() + "run --help 2>&1", out), 0);
  EXPECT_NE(out.find("--stats"), std::string::npos);
}

TEST(Cli, PluginsListsSearchPathAndTypes) {
  std::string out;
  ASSERT_EQ(shell(cli() + "plugins", out), 0) << out;
  EXPECT_NE(out.find(std::string("plugin search path:\n  ") + GF_TEST_PLUGIN_DIR + "\n"), std::string::npos) << out;
  EXPECT_NE(out.find(std::string(GF_PLUGIN_DIR)), std::string::npos) << out;
  EXPECT_NE(out.find(std::string("basic 0.1.0  ") + GF_PLUGIN_DIR + "/gf_basic.so\n  SyntheticSource - "),
            std::string::npos)
      << out;
}

TEST(Cli, InspectPrintsFromTheSpec) {
  std::string out;
  ASSERT_EQ(shell(cli() + "inspect Blend", out), 0);
  EXPECT_NE(out.find("Blend - Weighted sum of two aligned frames (cv::addWeighted)\n"), std::string::npos) << out;
  EXPECT_NE(out.find("  alpha  double  0.5      [0, 1]  weight of A\n"), std::string::npos) << out;
  EXPECT_NE(out.find("example:\n  - id: mix\n"), std::string::npos) << out;
  ASSERT_EQ(shell(cli() + "inspect TestSpec", out), 0);
  EXPECT_NE(out.find("  model      string              (required)"), std::string::npos) << out;
  EXPECT_NE(out.find("  mean       list of double (2)  [117.4, 156.6]  [0, 255]  a 2-vector"), std::string::npos) << out;
  EXPECT_EQ(shell(cli() + "inspect Blnd 2>&1", out), 2);
  EXPECT_EQ(trim(out), "error: unknown node type 'Blnd'; did you mean 'Blend'? (gestureflow plugins lists them)");
}

// The built-in plugins (lib/gestureflow/plugins/gf_*.so) the dynamic loader reports opening, by file name.
static std::set<std::string> plugins_opened(const std::string& ld_debug_output) {
  std::set<std::string> names;
  std::istringstream in(ld_debug_output);
  const std::string folder = "/lib/gestureflow/plugins/";
  for (std::string line; std::getline(in, line);) {
    const std::size_t f = line.find("file=");
    const std::size_t d = line.find(folder);
    if (f == std::string::npos || d == std::string::npos || line.find("dynamically loaded") == std::string::npos) continue;
    const std::size_t name = d + folder.size();
    names.insert(line.substr(name, line.find(' ', name) - name));
  }
  return names;
}

TEST(Cli, RunAndValidateLoadOnlyThePluginsTheirPipelineNames) {
  const std::string index = (fs::temp_directory_path() / ("gf_cli_plugin_index_" + std::to_string(::getpid()))).string();
  fs::remove(index);
  const std::string env = "GESTUREFLOW_PLUGIN_INDEX=" + index + " LD_DEBUG=files ";
  const std::string p2 = std::string(GF_SOURCE_DIR) + "/pipelines/p2_rules.yaml";
  std::string out;
  ASSERT_EQ(shell(env + cli() + "validate " + p2 + " 2>&1", out), 0) << out;
  const auto first = plugins_opened(out);  // no index yet: every plugin, and the index is written
  EXPECT_TRUE(first.count("gf_turtlebot.so")) << out;
  ASSERT_TRUE(fs::exists(index));
  ASSERT_EQ(shell(env + cli() + "validate " + p2 + " 2>&1", out), 0) << out;
  const std::set<std::string> p2_plugins = {"gf_synth.so", "gf_skin.so",        "gf_gating.so",
                                            "gf_features.so", "gf_classifiers.so", "gf_sinks.so"};
  EXPECT_EQ(plugins_opened(out), p2_plugins) << out;
  ASSERT_EQ(shell(env + cli() + "run " + p2 + " --set camera.count=3 --set results.path=" + index +
                      ".jsonl --set overlay.path=" + index + ".avi 2>&1", out), 0) << out;
  EXPECT_EQ(plugins_opened(out), p2_plugins) << out;
  // A misspelt type loads everything, so the error can suggest the right one.
  const std::string typo = index + ".yaml";
  {
    std::ofstream(typo) << "name: typo\nnodes:\n  - id: a\n    type: TurtlebotBulet\n";
  }
  EXPECT_EQ(shell(env + cli() + "validate " + typo + " 2>&1", out), 2) << out;
  EXPECT_NE(out.find("unknown node type 'TurtlebotBulet'; did you mean 'TurtlebotBullet'?"), std::string::npos) << out;
  // Other commands still load and list every plugin.
  ASSERT_EQ(shell("GESTUREFLOW_PLUGIN_INDEX=" + index + " " + cli() + "plugins 2>&1", out), 0) << out;
  EXPECT_NE(out.find("gf_turtlebot.so"), std::string::npos) << out;
  for (const auto& f : {index, index + ".jsonl", index + ".avi", typo}) fs::remove(f);
}

// The shared objects the dynamic loader reports opening whose name contains `part` (LD_DEBUG=files output).
static std::size_t opened_matching(const std::string& ld_debug_output, const std::string& part) {
  std::size_t n = 0;
  std::istringstream in(ld_debug_output);
  for (std::string line; std::getline(in, line);) {
    const std::size_t f = line.find("file=");
    if (f != std::string::npos && line.find(part, f) != std::string::npos) ++n;
  }
  return n;
}

TEST(Cli, OpenCvsCodecsLoadOnlyWhenAPipelineWritesOrDecodesMedia) {
  // (LD_DEBUG=files lists what the dynamic loader opens.)
  const std::string base = (fs::temp_directory_path() / ("gf_cli_media_" + std::to_string(::getpid()))).string();
  const std::string yaml = base + ".yaml";
  {
    std::ofstream(yaml) << "name: media\ninclude: [" << GF_SOURCE_DIR << "/pipelines/include/p2_core.yaml]\nnodes:\n"
                        << "  - {id: camera, type: SynthSource, params: {count: 2}, outputs: {FRAME: frames}}\n"
                        << "  - {id: results, type: ResultsWriter, params: {path: " << base << ".jsonl},\n"
                        << "     inputs: {FRAME: frames, GESTURE: p2.gesture}}\n";
  }
  // With the plugin index only the plugins the pipeline names are opened (the first run writes the index).
  const std::string env = "GESTUREFLOW_PLUGIN_INDEX=" + base + ".index LD_DEBUG=files ";
  std::string out;
  ASSERT_EQ(shell(env + cli() + "validate " + yaml + " 2>&1", out), 0) << out;
  // Skin, gating, features, a classifier and a results file: no image, video or window module, no OpenCV codec.
  ASSERT_EQ(shell(env + cli() + "run " + yaml + " 2>&1", out), 0) << out;
  for (const char* lib : {"gf_media_", "libopencv_imgcodecs", "libopencv_videoio", "libopencv_highgui"})
    EXPECT_EQ(opened_matching(out, lib), 0u) << lib << "\n" << out;
  EXPECT_GE(opened_matching(out, "libopencv_core"), 1u) << out;  // the check sees what the loader opens
  // An overlay video: the video module (videoio and the codecs under it) loads, the window module does not.
  {
    std::ofstream(yaml, std::ios::app) << "  - {id: overlay, type: OverlayWriter, params: {path: " << base
                                       << ".avi}, inputs: {FRAME: frames, GESTURE: p2.gesture}}\n";
  }
  ASSERT_EQ(shell(env + cli() + "run " + yaml + " 2>&1", out), 0) << out;
  EXPECT_GE(opened_matching(out, "gf_media_video.so"), 1u) << out;
  EXPECT_GE(opened_matching(out, "libopencv_videoio"), 1u) << out;
  EXPECT_EQ(opened_matching(out, "gf_media_window.so"), 0u) << out;
  EXPECT_EQ(opened_matching(out, "libopencv_highgui"), 0u) << out;
  EXPECT_GT(fs::file_size(base + ".avi"), 0u);
  // An image dataset: the image module and imgcodecs, not the video plugin nor videoio.
  ASSERT_EQ(shell(cli() + "synth --force --per-class 1 --classes 1,2 --out " + base + "_ds 2>&1", out), 0) << out;
  ASSERT_EQ(shell(env + cli() + "run " + GF_SOURCE_DIR + "/pipelines/p2_rules_digits.yaml --set data.path=" + base +
                      "_ds --set data.classes=[] --set results.path=" + base + "_ds.jsonl 2>&1", out), 0) << out;
  EXPECT_GE(opened_matching(out, "gf_media_image.so"), 1u) << out;
  EXPECT_GE(opened_matching(out, "libopencv_imgcodecs"), 1u) << out;
  for (const char* lib : {"gf_video.so", "gf_media_video.so", "libopencv_videoio", "libopencv_highgui"})
    EXPECT_EQ(opened_matching(out, lib), 0u) << lib << "\n" << out;
  EXPECT_NE(read_file(base + "_ds.jsonl").find("\"pipeline\":\"p2\""), std::string::npos);
  // --version needs no plugin.
  ASSERT_EQ(shell("LD_DEBUG=files " + cli() + "--version 2>&1", out), 0) << out;
  EXPECT_EQ(plugins_opened(out), std::set<std::string>{}) << out;
  for (const auto& f : {yaml, base + ".jsonl", base + ".avi", base + ".index", base + "_ds.jsonl"}) fs::remove(f);
  fs::remove_all(base + "_ds");
}

// The robot backends write their video and plots through gf/media.hpp too: a TurtleBot driven by P2 with no robot
// video and no plot maps no media module and no OpenCV codec; a robot video loads the video module.
TEST(Cli, RobotBackendsLoadOpenCvsVideoModuleOnlyForARobotVideo) {
  const std::string base = (fs::temp_directory_path() / ("gf_cli_robot_media_" + std::to_string(::getpid()))).string();
  const std::string yaml = base + ".yaml";
  {
    std::ofstream(yaml) << "name: robot_media\ninclude: [" << GF_SOURCE_DIR << "/pipelines/include/p2_core.yaml]\nnodes:\n"
                        << "  - {id: camera, type: SynthSource, params: {count: 3}, outputs: {FRAME: frames}}\n"
                        << "  - {id: policy, type: CommandPolicy, params: {commands: {'1': forward, '5': stop}},\n"
                        << "     inputs: {GESTURE: p2.gesture}, outputs: {COMMAND: command}}\n"
                        << "  - {id: robot, type: TurtlebotBullet, inputs: {COMMAND: command}, outputs: {STATE: state}}\n"
                        << "  - {id: results, type: ResultsWriter, params: {path: " << base << ".jsonl},\n"
                        << "     inputs: {FRAME: frames, GESTURE: p2.gesture, COMMAND: command}}\n";
  }
  const std::string env = "GESTUREFLOW_PLUGIN_INDEX=" + base + ".index LD_DEBUG=files ";
  std::string out;
  ASSERT_EQ(shell(env + cli() + "validate " + yaml + " 2>&1", out), 0) << out;  // writes the index
  ASSERT_EQ(shell(env + cli() + "run " + yaml + " 2>&1", out), 0) << out;
  EXPECT_TRUE(plugins_opened(out).count("gf_turtlebot.so")) << out;
  for (const char* lib : {"gf_media_", "libopencv_imgcodecs", "libopencv_videoio", "libopencv_highgui"})
    EXPECT_EQ(opened_matching(out, lib), 0u) << lib << "\n" << out;
  ASSERT_EQ(shell(env + cli() + "run " + yaml + " --set robot.robot_video=" + base + "_robot.avi 2>&1", out), 0) << out;
  EXPECT_GE(opened_matching(out, "gf_media_video.so"), 1u) << out;
  EXPECT_GE(opened_matching(out, "libopencv_videoio"), 1u) << out;
  EXPECT_EQ(opened_matching(out, "libopencv_highgui"), 0u) << out;
  ASSERT_TRUE(fs::exists(base + "_robot.avi"));
  EXPECT_GT(fs::file_size(base + "_robot.avi"), 0u);
  for (const auto& f : {yaml, base + ".jsonl", base + ".index", base + "_robot.avi"}) fs::remove(f);
}

TEST(Cli, BenchStartupMeasuresEachProcessOnItsOwn) {
  const std::string json = (fs::temp_directory_path() / ("gf_cli_startup_" + std::to_string(::getpid()) + ".json")).string();
  std::string out;
  ASSERT_EQ(shell("cd " + std::string(GF_SOURCE_DIR) + " && " + cli() + "bench --startup --reps 1 --json " + json +
                      " 2>&1", out), 0) << out;
  EXPECT_NE(out.find("run p2_results.yaml, 1 frame"), std::string::npos) << out;
  const auto doc = nlohmann::json::parse(read_file(json));
  ASSERT_EQ(doc["cases"].size(), 5u) << doc.dump(2);
  std::map<std::string, double> mb;
  for (const auto& c : doc["cases"]) mb[c["case"].get<std::string>()] = c["peak_mb"]["median"].get<double>();
  if (doc["peak_is_the_childs_own"].get<bool>()) {
    // Each child's own peak, not the bench's: a bare process is far below the command, and the run that writes a
    // video (the video module and OpenCV's videoio) above the one that does not.
    EXPECT_LT(mb["bare process (/bin/true)"], 0.5 * mb["gestureflow --version"]) << doc.dump(2);
    EXPECT_LT(mb["run p2_results.yaml, 1 frame"], mb["run p2_rules.yaml (+ overlay video), 1 frame"]) << doc.dump(2);
  } else {
    // Under ASan the children's leak check ptraces them itself, so they run untraced (or ptrace is refused here).
    std::cout << "[ SKIPPED part ] the children could not be traced: bench --startup reports upper bounds\n";
  }
  fs::remove(json);
}

TEST(Cli, AMissingMediaModuleIsNamedAndTheResultsBeforeItAreKept) {
  const std::string base = (fs::temp_directory_path() / ("gf_cli_nomedia_" + std::to_string(::getpid()))).string();
  const std::string p2 = std::string(GF_SOURCE_DIR) + "/pipelines/p2_rules.yaml";
  const std::string env = "GESTUREFLOW_MEDIA_DIR=" + base + "_missing ";
  const std::string video = base + "_missing/gf_media_video.so";
  std::string out;
  EXPECT_EQ(shell(env + cli() + "run " + p2 + " --set camera.count=3 --set results.path=" + base +
                      ".jsonl --set overlay.path=" + base + ".avi 2>&1", out), 1) << out;
  EXPECT_NE(out.find("error: node 'overlay' (OverlayWriter) failed on frame 0: exception: cannot load " + video +
                     ", needed for video files (OpenCV videoio): "),
            std::string::npos) << out;
  EXPECT_NE(out.find("(is the install complete?)"), std::string::npos) << out;
  EXPECT_TRUE(fs::exists(base + ".jsonl")) << out;  // the results file is closed as usual
  EXPECT_EQ(shell(env + cli() + "synth --force --per-class 1 --classes 1 --out " + base + "_synth 2>&1", out), 1) << out;
  EXPECT_NE(out.find("error: cannot load " + base + "_missing/gf_media_image.so, needed for image files (OpenCV imgcodecs)"),
            std::string::npos) << out;
  for (const auto& f : {base + ".jsonl", base + ".avi"}) fs::remove(f);
  fs::remove_all(base + "_synth");
}

TEST(Cli, RejectedPluginStopsBeforeAnythingStarts) {
  std::string out;
  std::string env = std::string("GESTUREFLOW_PLUGIN_PATH=") + GF_BROKEN_DIR + "/wrong_abi:" + GF_BROKEN_DIR +
                    "/no_entry ";
  int rc = shell(env + kCli + " run " + GF_SOURCE_DIR + "/pipelines/demo_core.yaml 2>&1", out);
  EXPECT_EQ(rc, 2);
  EXPECT_NE(out.find("error: plugin " + std::string(GF_BROKEN_DIR) +
                     "/wrong_abi/gf_wrong_abi.so has ABI version 999 but this gestureflow expects ABI version 7"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("/no_entry/gf_no_entry.so has no entry point 'gf_plugin_entry'"), std::string::npos) << out;
  EXPECT_NE(out.find("error: plugins were rejected (above); nothing was started"), std::string::npos) << out;
  EXPECT_EQ(out.find("running"), std::string::npos) << out;
  // `plugins` still lists what loaded, and says what was rejected.
  rc = shell(env + kCli + " plugins 2>&1", out);
  EXPECT_EQ(rc, 1);
  EXPECT_NE(out.find("gf_basic.so"), std::string::npos) << out;
}

// Splits the node reference into "## Type" sections.
static std::map<std::string, std::string> sections(const std::string& md) {
  std::map<std::string, std::string> out;
  std::size_t pos = md.find("\n## ");
  while (pos != std::string::npos) {
    std::size_t next = md.find("\n## ", pos + 1);
    std::string sec = md.substr(pos + 1, next == std::string::npos ? std::string::npos : next - pos);
    out[sec.substr(3, sec.find('\n') - 3)] = sec;
    pos = next;
  }
  return out;
}

TEST(Docs, NodeReferenceMatchesTheSpecs) {
  std::string out;
  ASSERT_EQ(shell("env -u GESTUREFLOW_PLUGIN_PATH " + kCli + " inspect --all --markdown", out), 0);
  const std::string doc = read_file(std::string(GF_SOURCE_DIR) + "/docs/nodes.md");
  const std::string fix = "docs/nodes.md is stale: regenerate it with `gestureflow inspect --all --markdown > docs/nodes.md`";
  auto built = sections(out), documented = sections(doc);
  ASSERT_GT(built.size(), 5u);
  for (auto& [type, text] : built) EXPECT_EQ(documented[type], text) << type << ": " << fix;
  // Optional plugins (built only where their packages are) may be documented without being built here.
  const std::set<std::string> optional = {"RosbagSource", "RosTwistPublisher"};
  for (auto& [type, text] : documented)
    EXPECT_TRUE(built.count(type) || optional.count(type)) << type << " is documented but no plugin has it: " << fix;
}
