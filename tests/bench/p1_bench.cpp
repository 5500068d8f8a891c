// Pipeline P1 per frame (640x480, one thread): the graph (threads: 0; SkinYCbCrOtsu -> RegionGateP1 ->
// ContourHuFingertips -> SvmClassifier) against a straight-line loop of the same functions; and the time of
// `gestureflow train`'s learning step (full grid.py grid, 5-fold CV on every core) on ~1,000 rendered hands.
// Frames are synthetic scenes rendered once and replayed, so decoding is not measured.
//   p1_bench            7 repetitions x 600 frames, 1,000 training images;   p1_bench --quick   what CI runs
// Targets: graph <= 1.15 x the straight-line reference; training <= 30 s.
#include <benchmark/benchmark.h>

#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <thread>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "bench_replay.hpp"
#include "bench_util.hpp"
#include "contour_hu_fingertips_node.hpp"
#include "gf/graph.hpp"
#include "gf/log.hpp"
#include "gf/plugin.hpp"
#include "hand_renderer.hpp"
#include "region_gate_p1_node.hpp"
#include "skin_model.hpp"
#include "svm_model.hpp"

namespace {

std::vector<cv::Mat>& g_frames = gf::bench::replay_frames();
int g_count = 600;
std::string g_model;
std::map<std::string, std::vector<double>> g_ms;


gf::GateP1Params gate_params() {
  gf::GateP1Params gp;
  gp.border = "keep";  // the forearm enters from the image edge
  return gp;
}

void BM_Graph(benchmark::State& state) {
  const std::string yaml = R"(
threads: 0
nodes:
  - {id: src, type: BenchReplaySource, outputs: {FRAME: frames}}
  - {id: skin, type: SkinYCbCrOtsu, inputs: {FRAME: frames}, outputs: {MASK: skin}}
  - {id: gate, type: RegionGateP1, params: {border: keep}, inputs: {MASK: skin}, outputs: {MASK: hand, REGIONS: regions}}
  - {id: features, type: ContourHuFingertips, inputs: {REGIONS: regions}, outputs: {FEATURES: features}}
  - {id: svm, type: SvmClassifier, params: {model: ")" + g_model + R"("}, inputs: {FEATURES: features}, outputs: {GESTURE: gesture}}
)";
  const double ms = gf::bench::replay_graph_ms(state, yaml, "p1_bench.yaml", g_count);
  if (ms >= 0) g_ms["graph"].push_back(ms);
}

// The same OpenCV and libsvm calls, in a loop.
void BM_StraightLine(benchmark::State& state) {
  const cv::Mat lut = gf::similarity_lut(gf::SkinGaussian{});
  const gf::GateP1Params gp = gate_params();
  const gf::HuTipParams tp;
  const auto model = gf::learn::SvmModel::load(g_model);
  double secs = 0;
  int sum = 0;
  for (auto _ : state) {
    auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < g_count; ++i) {
      const cv::Mat& img = g_frames[static_cast<std::size_t>(i) % g_frames.size()];
      cv::Mat sim, skin, hand;
      gf::similarity_map(img, lut, sim);
      cv::threshold(sim, skin, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);
      gf::HandRegions r;
      gf::region_gate_p1(skin, gp, hand, r);
      const gf::Features f = gf::contour_hu_fingertips(r, tp);
      if (f.reject_reason.empty()) sum += model.predict(f.values).cls;
    }
    secs += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  benchmark::DoNotOptimize(sum);
  g_ms["reference"].push_back(1000 * secs / (static_cast<double>(state.iterations()) * g_count));
}

// ~1,000 rendered hands through the straight-line features: the training set.
gf::learn::TrainSet training_set(int images) {
  gf::synth::Renderer r(23);
  gf::synth::Options o;
  o.difficulty = gf::synth::Difficulty::Medium;
  o.width = 320;
  o.height = 240;
  std::vector<gf::synth::Person> persons;
  for (int i = 0; i < 20; ++i) persons.push_back(r.sample_person(o));
  const cv::Mat lut = gf::similarity_lut(gf::SkinGaussian{});
  gf::learn::TrainSet set;
  set.classes = {"0", "1", "2", "3", "4", "5"};
  for (int i = 0; i < images; ++i) {
    const cv::Mat img = r.render(r.sample_scene(persons[static_cast<std::size_t>(i) % persons.size()], i % 6, o)).bgr;
    cv::Mat sim, skin, hand;
    gf::similarity_map(img, lut, sim);
    cv::threshold(sim, skin, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);
    gf::HandRegions reg;
    gf::region_gate_p1(skin, gate_params(), hand, reg);
    const gf::Features f = gf::contour_hu_fingertips(reg, gf::HuTipParams{});
    if (!f.reject_reason.empty()) continue;
    set.layout = f.names;
    set.x.push_back(f.values);
    set.y.push_back(i % 6);
  }
  return set;
}

// The full grid search on `jobs` threads (0: every core); its wall time.
double training_seconds(const gf::learn::TrainSet& set, int jobs, gf::learn::SvmTrainReport& rep) {
  gf::learn::SvmTrainOptions opt;  // grid.py's grid, 5 folds
  opt.jobs = jobs;
  auto model = gf::learn::SvmModel::train(set, opt, &rep);
  model.save(g_model);
  return rep.seconds;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<char*> args;
  const bool quick = gf::bench::take_quick(argc, argv, args);
  cv::setNumThreads(1);
  gf::set_log_level("warn");
  auto rep = gf::load_plugins(gf::Registry::global(), {GF_PLUGIN_DIR});
  for (auto& e : rep.errors) std::fprintf(stderr, "%s\n", e.c_str());
  gf::Registry::global().add(gf::bench::ReplaySource::spec(), [] { return std::make_unique<gf::bench::ReplaySource>(); }, "<p1_bench>");
  g_model = (std::filesystem::temp_directory_path() / ("p1_bench_" + std::to_string(::getpid()) + ".model")).string();

  const int train_images = quick ? 300 : 1000;
  gf::learn::SvmTrainReport tr;
  const gf::learn::TrainSet set = training_set(train_images);
  const std::size_t used = set.size();
  // The grid search on every core and on one, interleaved (a noisy machine moves both); medians.
  std::vector<double> all_s, one_s;
  for (int k = 0; k < (quick ? 1 : 3); ++k) {
    all_s.push_back(training_seconds(set, 0, tr));
    gf::learn::SvmTrainReport tr1;
    one_s.push_back(training_seconds(set, 1, tr1));
  }
  const double train_s = gf::bench::median(all_s), train_1 = gf::bench::median(one_s);
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());

  gf::synth::Renderer r(11);
  gf::synth::Options o;
  o.difficulty = gf::synth::Difficulty::Medium;
  std::vector<gf::synth::Person> persons;
  for (int i = 0; i < 6; ++i) persons.push_back(r.sample_person(o));
  for (int i = 0; i < 30; ++i) g_frames.push_back(r.render(r.sample_scene(persons[i % 6], i % 6, o)).bgr);
  g_count = quick ? 120 : 600;
  const int reps = quick ? 2 : 7;
  for (int k = 0; k < reps; ++k) {
    benchmark::RegisterBenchmark(("p1/reference/rep" + std::to_string(k)).c_str(), BM_StraightLine)->Iterations(1);
    benchmark::RegisterBenchmark(("p1/graph/rep" + std::to_string(k)).c_str(), BM_Graph)->Iterations(1);
  }
  int n = static_cast<int>(args.size());
  benchmark::Initialize(&n, args.data());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  std::filesystem::remove(g_model);
  const double ref = gf::bench::median(g_ms["reference"]), graph = gf::bench::median(g_ms["graph"]);
  std::printf("\nP1 per frame, 640x480 synthetic scenes, one thread, %d frames x %d repetitions (medians)\n", g_count, reps);
  std::printf("  straight-line reference: %.3f ms\n", ref);
  std::printf("  graph (threads: 0):      %.3f ms  ratio %.3f  target <= 1.15: %s\n", graph, ref > 0 ? graph / ref : 0.0,
              graph <= 1.15 * ref ? "met" : "MISSED");
  std::printf("P1 training, %d rendered hands (%zu accepted), %zu grid points x 5 folds on %u threads: %.2f s  target <= 30 s: %s"
              " (C = %g, gamma = %g, cross-validated %.1f%%)\n",
              train_images, used, tr.grid.size(), cores, train_s, train_s <= 30 ? "met" : "MISSED", tr.c, tr.gamma,
              100 * tr.cv_accuracy);
  std::printf("  the same on 1 thread: %.2f s; %u threads are %.2fx faster (medians of %zu)%s\n", train_1, cores,
              train_s > 0 ? train_1 / train_s : 0.0, all_s.size(),
              cores == 2 ? (train_1 >= 1.8 * train_s ? "  target >= 1.8x on 2 cores: met" : "  target >= 1.8x on 2 cores: MISSED") : "");
  return 0;
}
