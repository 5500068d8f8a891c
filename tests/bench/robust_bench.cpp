// The robust pipeline per frame (640x480, one thread) beside P1's and P2's graphs on the same frames, and the
// robust stages one by one in a straight-line loop (the same functions, no runtime), so a slow stage shows.
// Frames are synthetic scenes rendered once and replayed (decoding is not measured): medium difficulty, and the
// same with the extras the papers exclude (face, desk, warm cast, sideways thumb).
//   robust_bench            5 repetitions x 300 frames;   robust_bench --quick   what CI runs
// Target (issue 17): robust <= 8 ms per 640x480 frame on one core. The heap is tuned as the command tunes it.
#include <benchmark/benchmark.h>

#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <map>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "bench_replay.hpp"
#include "bench_util.hpp"
#include "gf/graph.hpp"
#include "gf/log.hpp"
#include "gf/plugin.hpp"
#include "hand_renderer.hpp"
#include "hand_select.hpp"
#include "hand_shape_features_node.hpp"
#include "malloc_tuning.hpp"
#include "skin_bayes.hpp"
#include "svm_model.hpp"

namespace {

std::vector<cv::Mat>& g_frames = gf::bench::replay_frames();
int g_count = 300;
std::map<std::string, std::vector<double>> g_ms;
std::map<std::string, std::vector<double>> g_stage_ms;
std::string g_label;  // the scene set being measured

const char* kRobust = R"(
threads: 0
nodes:
  - {id: src, type: BenchReplaySource, outputs: {FRAME: frames}}
  - {id: faces, type: FaceDetect, inputs: {FRAME: frames}, outputs: {FACES: faces}}
  - {id: skin, type: SkinAdaptive, inputs: {FRAME: frames, FACES: faces}, outputs: {MASK: skin}}
  - {id: hand, type: HandSelect, params: {track: false}, inputs: {MASK: skin, FACES: faces}, outputs: {MASK: hand, REGIONS: regions, POSES: poses}}
  - {id: shape, type: HandShapeFeatures, inputs: {REGIONS: regions, POSES: poses, MASK: hand, FRAME: frames}, outputs: {FEATURES: features}}
  - {id: svm, type: SvmClassifier, params: {model: MODEL}, inputs: {FEATURES: features}, outputs: {GESTURE: gesture}}
)";
std::string g_robust;  // kRobust with the model path
const char* kP1 = R"(
threads: 0
nodes:
  - {id: src, type: BenchReplaySource, outputs: {FRAME: frames}}
  - {id: skin, type: SkinYCbCrOtsu, inputs: {FRAME: frames}, outputs: {MASK: skin}}
  - {id: gate, type: RegionGateP1, params: {border: keep}, inputs: {MASK: skin}, outputs: {MASK: hand, REGIONS: regions}}
  - {id: features, type: ContourHuFingertips, inputs: {REGIONS: regions}, outputs: {FEATURES: features}}
  - {id: rule, type: FingerCountRule, params: {feature: fingertips, min_count: 0, max_count: 5}, inputs: {FEATURES: features}, outputs: {GESTURE: gesture}}
)";
const char* kP2 = R"(
threads: 0
nodes:
  - {id: src, type: BenchReplaySource, outputs: {FRAME: frames}}
  - {id: skin, type: SkinRgbHsv, inputs: {FRAME: frames}, outputs: {MASK: skin}}
  - {id: gate, type: RegionGateP2, inputs: {MASK: skin}, outputs: {MASK: hand, REGIONS: regions}}
  - {id: count, type: PixelTransitionCount, inputs: {MASK: hand, REGIONS: regions}, outputs: {FEATURES: features}}
  - {id: rule, type: FingerCountRule, inputs: {FEATURES: features}, outputs: {GESTURE: gesture}}
)";

std::map<std::string, std::map<std::string, std::vector<double>>> g_node_ms;  // graph -> node -> medians

void BM_Graph(benchmark::State& state, const std::string& name, const char* yaml) {
  const double ms = gf::bench::replay_graph_ms(state, yaml, name + ".yaml", g_count, &g_node_ms[name]);
  if (ms >= 0) g_ms[name].push_back(ms);
}

// The robust stages' own functions in a loop (SkinAdaptive's prior-only pass: the adaptive search is what the graph
// adds on top), timed one by one.
void BM_Stages(benchmark::State& state) {
  const gf::robust::SkinPrior prior = gf::robust::SkinPrior::classic();
  const gf::robust::AdaptParams ap;
  std::map<std::string, double> secs;
  int sum = 0;
  for (auto _ : state) {
    for (int i = 0; i < g_count; ++i) {
      const cv::Mat& img = g_frames[static_cast<std::size_t>(i) % g_frames.size()];
      auto t0 = std::chrono::steady_clock::now();
      cv::Mat small, ycrcb, score, mask;
      cv::resize(img, small, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
      cv::cvtColor(small, ycrcb, cv::COLOR_BGR2YCrCb);
      gf::robust::score_map(ycrcb, prior, nullptr, ap, 30, score);
      gf::robust::hysteresis_mask(score, gf::robust::score_byte(-0.5), gf::robust::score_byte(1.5), mask);
      cv::Mat up;
      cv::resize(mask, up, img.size(), 0, 0, cv::INTER_LINEAR);
      cv::threshold(up, mask, 127, 255, cv::THRESH_BINARY);
      auto t1 = std::chrono::steady_clock::now();
      std::string why;
      auto c = gf::robust::select_hands(mask, {}, gf::robust::HandSelectParams{}, nullptr, why);
      auto t2 = std::chrono::steady_clock::now();
      if (!c.empty()) {
        cv::Mat hand = cv::Mat::zeros(mask.size(), CV_8UC1);
        c[0].crop.copyTo(hand(c[0].box));
        cv::Mat gray;
        cv::cvtColor(img, gray, cv::COLOR_BGR2GRAY);
        sum += static_cast<int>(gf::robust::hand_shape_features(hand, c[0].pose, gf::robust::HandShapeParams{}, gray).values.size());
      }
      auto t3 = std::chrono::steady_clock::now();
      secs["skin (prior only)"] += std::chrono::duration<double>(t1 - t0).count();
      secs["hand select"] += std::chrono::duration<double>(t2 - t1).count();
      secs["shape features"] += std::chrono::duration<double>(t3 - t2).count();
    }
  }
  benchmark::DoNotOptimize(sum);
  for (auto& [k, v] : secs) g_stage_ms[g_label + "|" + k].push_back(1000 * v / (static_cast<double>(state.iterations()) * g_count));
}

// An SVM on the frames' own features (one grid point: the bench measures prediction, not training).
void train_model(const std::string& path) {
  gf::learn::TrainSet set;
  set.classes = {"0", "1", "2", "3", "4", "5"};
  const gf::robust::SkinPrior prior = gf::robust::SkinPrior::classic();
  for (std::size_t i = 0; i < g_frames.size(); ++i) {
    cv::Mat ycrcb, score, mask, gray;
    cv::cvtColor(g_frames[i], ycrcb, cv::COLOR_BGR2YCrCb);
    gf::robust::score_map(ycrcb, prior, nullptr, gf::robust::AdaptParams{}, 30, score);
    gf::robust::hysteresis_mask(score, gf::robust::score_byte(-0.5), gf::robust::score_byte(1.5), mask);
    std::string why;
    auto c = gf::robust::select_hands(mask, {}, gf::robust::HandSelectParams{}, nullptr, why);
    if (c.empty()) continue;
    cv::Mat hand = cv::Mat::zeros(mask.size(), CV_8UC1);
    c[0].crop.copyTo(hand(c[0].box));
    cv::cvtColor(g_frames[i], gray, cv::COLOR_BGR2GRAY);
    const gf::Features f = gf::robust::hand_shape_features(hand, c[0].pose, gf::robust::HandShapeParams{}, gray);
    set.layout = f.names;
    set.x.push_back(f.values);
    set.y.push_back(static_cast<int>(i % 6));
  }
  gf::learn::SvmTrainOptions opt;
  opt.log2c = {3};
  opt.log2g = {-9};
  opt.folds = 2;
  gf::learn::SvmTrainReport rep;
  gf::learn::SvmModel::train(set, opt, &rep).save(path);
}

void render_frames(unsigned extras) {
  g_frames.clear();
  gf::synth::Renderer r(11);
  gf::synth::Options o;
  o.difficulty = gf::synth::Difficulty::Medium;
  o.extras = extras;
  std::vector<gf::synth::Person> persons;
  for (int i = 0; i < 6; ++i) persons.push_back(r.sample_person(o));
  for (int i = 0; i < 30; ++i) g_frames.push_back(r.render(r.sample_scene(persons[static_cast<std::size_t>(i % 6)], i % 6, o)).bgr);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<char*> args;
  const bool quick = gf::bench::take_quick(argc, argv, args);
  // The heap as `gestureflow run` sets it up (tools/gestureflow/malloc_tuning.hpp), so the figure is what a run gets.
  gf::cli::tune_malloc();
  cv::setNumThreads(1);
  gf::set_log_level("warn");
  auto rep = gf::load_plugins(gf::Registry::global(), {GF_PLUGIN_DIR});
  for (auto& e : rep.errors) std::fprintf(stderr, "%s\n", e.c_str());
  gf::Registry::global().add(gf::bench::ReplaySource::spec(), [] { return std::make_unique<gf::bench::ReplaySource>(); },
                             "<robust_bench>");
  g_count = quick ? 60 : 300;
  const int reps = quick ? 1 : 5;
  int n = static_cast<int>(args.size());
  benchmark::Initialize(&n, args.data());
  // Both scene sets, their models and every benchmark are set up first; one run (Google Benchmark runs once).
  const std::vector<std::pair<std::string, unsigned>> sets{
      {"medium", 0u}, {"medium + face, desk, warm, thumb", gf::synth::parse_extras({"face", "desk", "warm", "thumb"})}};
  static std::vector<std::vector<cv::Mat>> frames(sets.size());
  static std::vector<std::string> robust_yaml(sets.size()), models(sets.size());
  for (std::size_t k = 0; k < sets.size(); ++k) {
    render_frames(sets[k].second);
    frames[k] = g_frames;
    models[k] = (std::filesystem::temp_directory_path() / ("robust_bench_" + std::to_string(::getpid()) + "_" + std::to_string(k) + ".model")).string();
    train_model(models[k]);
    robust_yaml[k] = kRobust;
    robust_yaml[k].replace(robust_yaml[k].find("MODEL"), 5, "'" + models[k] + "'");
  }
  static std::string current;
  for (std::size_t k = 0; k < sets.size(); ++k)
    for (int r = 0; r < reps; ++r) {
      const std::string s = "/set" + std::to_string(k) + "/rep" + std::to_string(r);
      const std::string label = sets[k].first;
      auto use = [k, label] { g_frames = frames[k]; current = label; g_label = label; };
      benchmark::RegisterBenchmark(("p1" + s).c_str(), [use](benchmark::State& st) { use(); BM_Graph(st, current + "|p1", kP1); })->Iterations(1);
      benchmark::RegisterBenchmark(("p2" + s).c_str(), [use](benchmark::State& st) { use(); BM_Graph(st, current + "|p2", kP2); })->Iterations(1);
      benchmark::RegisterBenchmark(("robust" + s).c_str(), [use, k](benchmark::State& st) {
        use();
        BM_Graph(st, current + "|robust", robust_yaml[k].c_str());
      })->Iterations(1);
      benchmark::RegisterBenchmark(("robust/stages" + s).c_str(), [use](benchmark::State& st) { use(); BM_Stages(st); })->Iterations(1);
    }
  benchmark::RunSpecifiedBenchmarks();
  std::printf("\nrobust per frame, 640x480 synthetic scenes, one thread, %d frames x %d repetitions (medians); malloc: %s "
              "(as gestureflow run)\n",
              g_count, reps, gf::cli::malloc_tuning().c_str());
  for (auto& [label, extras] : sets) {
    const double p1 = gf::bench::median(g_ms[label + "|p1"]), p2 = gf::bench::median(g_ms[label + "|p2"]),
                 rb = gf::bench::median(g_ms[label + "|robust"]);
    std::printf("%s:\n", label.c_str());
    // A graph that --benchmark_filter left out has no figure (not a 0 ms one that meets the target).
    auto ms = [](double v) {
      char b[32];
      std::snprintf(b, sizeof b, "%.3f ms", v);
      return v > 0 ? std::string(b) : std::string("not measured");
    };
    std::printf("  P1 graph (threads: 0):     %s\n", ms(p1).c_str());
    std::printf("  P2 graph (threads: 0):     %s\n", ms(p2).c_str());
    std::string vs;
    char r[64];
    if (rb > 0 && p1 > 0) std::snprintf(r, sizeof r, "  = %.2f x P1", rb / p1), vs += r;
    if (rb > 0 && p2 > 0) std::snprintf(r, sizeof r, "%s%.2f x P2", vs.empty() ? "  = " : ", ", rb / p2), vs += r;
    std::printf("  robust graph (threads: 0): %s%s%s\n", ms(rb).c_str(), vs.c_str(),
                rb > 0 ? (rb <= 8 ? "  target <= 8 ms: met" : "  target <= 8 ms: MISSED") : "");
    std::string nodes;
    for (auto& [id, v] : g_node_ms[label + "|robust"]) nodes += "  " + id + " " + std::to_string(gf::bench::median(v)).substr(0, 5);
    std::printf("    its nodes (median process() ms):%s\n", nodes.c_str());
    for (auto& [k, v] : g_stage_ms)
      if (k.rfind(label + "|", 0) == 0)
        std::printf("    stage %-18s %.3f ms (straight line)\n", k.substr(label.size() + 1).c_str(), gf::bench::median(v));
  }
  for (auto& m : models) std::filesystem::remove(m);
  benchmark::Shutdown();
  return 0;
}
