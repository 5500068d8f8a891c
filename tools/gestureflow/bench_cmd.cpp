// gestureflow bench — the pipelines' speed on generated frames at several sizes, each as a graph (threads: 0, 1
// and every core) and as an independent straight-line reference (bench_reference.cpp) in the same process, with
// the process's page faults, OpenCV image allocations (a counting cv::MatAllocator) and peak resident memory.
// Repetitions interleave the graph and the reference, so a noisy machine moves both; the figures are medians over
// repetitions with their min-max spread. The Google Benchmark suites (build/bin/*_bench) time single stages.
#include "bench_cmd.hpp"

#include <dlfcn.h>
#include <fcntl.h>
#include <sys/ptrace.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "bench_reference.hpp"
#include "bench_robust_reference.hpp"
#include "gf/files.hpp"
#include "gf/graph.hpp"
#include "gf/log.hpp"
#include "gf/metrics.hpp"
#include "gf/node.hpp"
#include "gf/registry.hpp"
#include "hand_renderer.hpp"
#include "malloc_tuning.hpp"
#include "prepare.hpp"
#include "replay_source.hpp"
#include "svg_plot.hpp"

namespace fs = std::filesystem;

namespace gf::cli {

namespace {

struct BenchArgs {
  std::string sizes = "320x240,640x480,1280x720,1920x1080", threads = "0,1,all", pipelines = "p1,p2,robust,side_by_side";
  std::string dir = "pipelines", json, live, plots;
  bool startup = false;
  int frames = 300, reps = 5, scenes = 24;
  double seconds = 5;
  unsigned seed = 11;
  bool quick = false;
};

// ---- what the process spends: page faults, image allocations, peak memory -----------------------------------

/// Counts every OpenCV matrix allocation (data the Mat owns), and those of at least `image_bytes`.
class CountingAllocator : public cv::MatAllocator {
 public:
  explicit CountingAllocator(cv::MatAllocator* base) : base_(base) {}
  cv::UMatData* allocate(int dims, const int* sizes, int type, void* data, size_t* step, cv::AccessFlag flags,
                         cv::UMatUsageFlags usage) const override {
    cv::UMatData* u = base_->allocate(dims, sizes, type, data, step, flags, usage);
    if (!data && u) {
      all.fetch_add(1, std::memory_order_relaxed);
      if (u->size >= image_bytes.load(std::memory_order_relaxed)) images.fetch_add(1, std::memory_order_relaxed);
    }
    return u;
  }
  bool allocate(cv::UMatData* u, cv::AccessFlag flags, cv::UMatUsageFlags usage) const override {
    return base_->allocate(u, flags, usage);
  }
  void deallocate(cv::UMatData* u) const override { base_->deallocate(u); }
  mutable std::atomic<std::uint64_t> all{0}, images{0};
  std::atomic<std::size_t> image_bytes{1};

 private:
  cv::MatAllocator* base_;
};

CountingAllocator& counter() {
  static CountingAllocator a(cv::Mat::getStdAllocator());
  return a;
}

long minor_faults() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_minflt;
}

/// Resets the kernel's peak-RSS mark (Linux: clear_refs 5); false where it cannot.
bool reset_peak_rss() {
  std::ofstream f("/proc/self/clear_refs");
  return static_cast<bool>(f << "5");
}

double peak_rss_mb() {
  std::ifstream f("/proc/self/status");
  for (std::string line; std::getline(f, line);)
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  return 0;
}

// The frames: rendered once per size, replayed by gf::bench::ReplaySource (replay_source.hpp).
std::vector<cv::Mat>& frames() { return gf::bench::replay_frames(); }

// ---- what is measured -------------------------------------------------------------------------------------

struct PipelineDef {
  std::string name;
  std::vector<std::string> includes;     // under <dir>/include
  std::vector<std::string> gestures;     // the gesture streams (one per recognition pipeline)
  bool p1 = false, p2 = false;           // which references make up its straight line
  bool robust = false;                   // the robust pipeline: its core, its SVM, its own reference (a module)
};

std::vector<PipelineDef> known_pipelines() {
  return {{"p1", {"p1_tips_core.yaml"}, {"p1t.gesture"}, true, false},
          {"p2", {"p2_core.yaml"}, {"p2.gesture"}, false, true},
          {"robust", {"robust_core.yaml"}, {"rb.gesture"}, false, false, true},
          {"side_by_side", {"p1_tips_core.yaml", "p2_core.yaml"}, {"p1t.gesture", "p2.gesture"}, true, true}};
}

// ---- the robust pipeline: its SVM trained on the frames, its reference loaded from a module ---------------------

// The SVM model of the robust graph for the frames of the current size (a temporary file), set by train_robust_model.
std::string& robust_model() {
  static std::string path;
  return path;
}

// The robust pipeline's classifier node as the shipped pipelines/robust.yaml declares it (the node that produces
// rb.gesture: the command names no node type), its model param pointed at robust_model(). Set by prepare_robust.
NodeConfig& robust_classifier() {
  static NodeConfig node;
  return node;
}

// The robust reference (bench_robust_reference.hpp), from <libdir>/gestureflow/bench/gf_bench_robust.so beside the
// core library; loaded once, kept to the end of the process.
std::unique_ptr<bench::RobustReference>& robust_reference() {
  static std::unique_ptr<bench::RobustReference> ref;
  return ref;
}

std::string robust_module_path() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<const void*>(&Registry::global), &info) && info.dli_fname) {
    std::error_code ec;
    const fs::path core = fs::weakly_canonical(info.dli_fname, ec);
    if (!core.empty()) return (core.parent_path() / "gestureflow" / "bench" / "gf_bench_robust.so").string();
  }
  return "gf_bench_robust.so";
}

bool load_robust_reference(std::string& error) {
  if (robust_reference()) return true;
  const std::string path = robust_module_path();
  void* h = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!h) {
    const char* why = dlerror();
    error = "the robust reference module " + path + " does not load: " + (why ? why : "unknown reason");
    return false;
  }
  using Make = bench::RobustReference* (*)(const char*, char*, int);
  auto make = reinterpret_cast<Make>(dlsym(h, "gf_bench_robust_reference"));
  if (!make) {
    error = path + ": no entry point gf_bench_robust_reference";
    return false;
  }
  char why[512] = {0};
  robust_reference().reset(make("", why, sizeof why));
  if (!robust_reference()) {
    error = path + ": " + why;
    return false;
  }
  return true;  // the module stays loaded: the reference's code lives in it
}

struct Rep {
  double ms_per_frame = 0, fps = 0, p99_ms = 0, median_ms = 0;
  double faults_per_frame = 0, allocs_per_frame = 0, image_allocs_per_frame = 0;
  std::map<std::string, std::pair<double, double>> stages;  // median, p99 ms
  std::vector<int> fingers;                                  // per frame, the first gesture stream's
  std::vector<double> frame_ms;  // per frame, its compute (reference: timed; graph: its nodes' process() times)
};

struct Variant {
  std::string label;  // "reference" or "threads: N"
  int threads = -2;   // -2 = reference
  std::vector<Rep> reps;
  double peak_rss_mb = 0;
};

double median_of(std::vector<double> v) { return metrics::quantile(std::move(v), 0.5); }

struct Spread {
  double median = 0, min = 0, max = 0;
};
Spread spread_of(const std::vector<double>& v) {
  if (v.empty()) return {};
  return {median_of(v), *std::min_element(v.begin(), v.end()), *std::max_element(v.begin(), v.end())};
}
template <class F>
Spread spread(const std::vector<Rep>& reps, F f) {
  std::vector<double> v;
  for (const Rep& r : reps) v.push_back(f(r));
  return spread_of(v);
}

int finger_count(const Gesture& g) {
  if (g.rejected) return -1;
  try {
    return std::stoi(g.label);
  } catch (...) {
    return -1;
  }
}

/// Time, page faults and OpenCV allocations from its construction to stop(), per frame into `rep`.
struct Meter {
  long faults = minor_faults();
  std::uint64_t all = counter().all.load(), images = counter().images.load();
  std::chrono::steady_clock::time_point t0 = std::chrono::steady_clock::now();
  void stop(Rep& rep, int count) const {
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    rep.ms_per_frame = 1000 * secs / count;
    rep.fps = count / secs;
    rep.faults_per_frame = static_cast<double>(minor_faults() - faults) / count;
    rep.allocs_per_frame = static_cast<double>(counter().all.load() - all) / count;
    rep.image_allocs_per_frame = static_cast<double>(counter().images.load() - images) / count;
  }
};

Rep run_reference(const PipelineDef& def, int count) {
  bench::P1Reference p1;
  bench::P2Reference p2;
  Rep rep;
  // Stage names and their sample vectors are set up before the timed loop, which only appends.
  std::vector<std::string> names;
  if (def.p1)
    for (const auto& n : bench::P1Reference::stages()) names.push_back("p1." + n);
  const std::size_t p2_first = names.size();
  if (def.p2)
    for (const auto& n : bench::P2Reference::stages()) names.push_back("p2." + n);
  if (def.robust)
    for (const auto& n : bench::RobustReference::stages()) names.push_back("rb." + n);
  std::vector<std::vector<double>> stage(names.size());
  for (auto& v : stage) v.reserve(static_cast<std::size_t>(count));
  std::vector<double> totals;
  totals.reserve(static_cast<std::size_t>(count));
  rep.fingers.reserve(static_cast<std::size_t>(count));
  auto add = [&](const bench::RefResult& r, std::size_t first, double& total) {
    for (std::size_t s = 0; s < r.stage_ms.size(); ++s) {
      stage[first + s].push_back(r.stage_ms[s]);
      total += r.stage_ms[s];
    }
  };
  double hu = 0;
  Meter meter;
  for (int i = 0; i < count; ++i) {
    const cv::Mat& img = frames()[static_cast<std::size_t>(i) % frames().size()];
    double total = 0;
    int fingers = -2;
    if (def.p1) {
      const bench::RefResult r = p1.run(img);
      add(r, 0, total);
      fingers = r.fingers;
      hu += r.hu1;
    }
    if (def.p2) {
      const bench::RefResult r = p2.run(img);
      add(r, p2_first, total);
      if (fingers == -2) fingers = r.fingers;
    }
    if (def.robust) {
      const bench::RefResult r = robust_reference()->run(img);
      add(r, 0, total);
      fingers = r.fingers;
    }
    totals.push_back(total);
    rep.fingers.push_back(fingers);
  }
  meter.stop(rep, count);
  rep.median_ms = median_of(totals);
  rep.p99_ms = metrics::quantile(totals, 0.99);
  rep.frame_ms = std::move(totals);
  for (std::size_t k = 0; k < names.size(); ++k) rep.stages[names[k]] = {median_of(stage[k]), metrics::quantile(stage[k], 0.99)};
  volatile double sink = hu;  // the moments are computed, not optimised away
  (void)sink;
  return rep;
}

bool run_graph(const GraphConfig& cfg, const PipelineDef& def, int count, Rep& rep, std::string& error) {
  Diagnostics d;
  auto g = Graph::create(cfg, Registry::global(), d);
  if (!g) {
    error = d.str();
    return false;
  }
  // Frame i's count, -3 until its gesture is seen (the observer runs on the graph's timed path: a store, no more).
  rep.fingers.assign(static_cast<std::size_t>(count), -3);
  g->observe(def.gestures.front(), [&](const Packet& p) {
    if (p.seq() < rep.fingers.size()) rep.fingers[p.seq()] = finger_count(p.get<Gesture>());
  });
  // Per gesture stream and frame, the process() times of the nodes on the frame's path to it (the source's left
  // out): one vector per stream, as two streams' observers may run at once.
  std::vector<std::vector<float>> path_us(def.gestures.size(), std::vector<float>(static_cast<std::size_t>(count), -1.0f));
  for (std::size_t k = 0; k < def.gestures.size(); ++k)
    g->observe(def.gestures[k], [&v = path_us[k]](const Packet& p) {
      if (p.seq() >= v.size()) return;
      float us = 0;
      for (const TraceEntry& t : p.trace())
        if (t.node != "src") us += t.process_us;
      v[p.seq()] = us;
    });
  Meter meter;
  g->run();
  meter.stop(rep, count);
  for (std::size_t i = 0; i < static_cast<std::size_t>(count); ++i) {
    double ms = 0;
    bool all = true;
    for (const auto& v : path_us) {
      all = all && v[i] >= 0;
      ms += v[i] / 1000.0;
    }
    if (all) rep.frame_ms.push_back(ms);
  }
  const GraphStats st = g->stats();
  double sum_median = 0, sum_p99 = 0;
  for (const NodeStats& n : st.nodes) {
    if (n.id == "src") continue;
    rep.stages[n.id] = {n.latency.median_us / 1000, n.latency.p99_us / 1000};
    sum_median += n.latency.median_us / 1000;
    sum_p99 += n.latency.p99_us / 1000;
  }
  // A frame's compute time through the graph: per frame, the sum of the process() times on its paths to the gesture
  // streams (as the reference times each frame); the sums of the nodes' medians and p99s where no frame reached every
  // stream (the p99s' sum is an upper bound: one frame is rarely every node's slowest).
  if (!rep.frame_ms.empty()) {
    rep.median_ms = median_of(rep.frame_ms);
    rep.p99_ms = metrics::quantile(rep.frame_ms, 0.99);
  } else {
    rep.median_ms = sum_median;
    rep.p99_ms = sum_p99;
  }
  return true;
}

std::string fmt(double v, int prec = 2) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", prec, v);
  return b;
}

// The pipeline's include files, comma-separated absolute paths (for a graph's `include: [...]`).
// The robust core with the classic skin prior (no model file, nothing read from ../shared) and no tracking between
// frames (the replayed scenes are unrelated), as the robust Google Benchmark suite runs it.
std::string include_list(const PipelineDef& def, const std::string& dir) {
  std::string out;
  for (std::size_t i = 0; i < def.includes.size(); ++i) {
    const std::string file = (fs::absolute(fs::path(dir) / "include" / def.includes[i])).string();
    out += i ? ", " : "";
    out += def.robust ? "{file: '" + file + "', params: {rb_skin: {model: '', fit_from: ''}, rb_hand: {track: false}}}" : file;
  }
  return out;
}

// A param the bench sets on a node of its own making.
void set_param(NodeConfig& n, const std::string& name, const std::string& value) {
  const SourceLoc loc{"<gestureflow bench>", 0, 0, name};
  n.params[name] = ParamValue{YAML::Node(value), loc, loc};
}

// The nodes a pipeline adds after its includes: the robust pipeline's classifier (robust_classifier()).
void add_nodes(const PipelineDef& def, GraphConfig& cfg) {
  if (def.robust) cfg.nodes.push_back(robust_classifier());
}

// The robust graph's classifier for the frames of this size: the pipeline's features of each rendered scene (scene
// i shows i % 6 fingers) fitted by the classifier's own trainer, as `gestureflow train` runs it (for the SVM: coarse
// grid, 2 folds), into a temporary file. The bench times prediction, not training, and scores on the frames it trained on, so the model
// only has to be the size of a real one.
bool train_robust_model(const PipelineDef& def, const std::string& dir, std::string& error) {
  const auto scenes = static_cast<std::uint64_t>(frames().size());
  std::string yaml = "name: bench_robust_train\nthreads: 0\ninclude: [" + include_list(def, dir) +
                     "]\nnodes:\n  - {id: src, type: " + gf::bench::ReplaySource::spec().type +
                     ", params: {count: " + std::to_string(scenes) + "}, outputs: {FRAME: frames}}\n";
  Diagnostics d;
  GraphConfig cfg = parse_graph_string(yaml, "<bench robust training>", d);
  validate_graph(cfg, Registry::global(), d);
  auto g = d.empty() ? Graph::create(cfg, Registry::global(), d) : nullptr;
  if (!g) {
    error = d.str();
    return false;
  }
  TrainData data;
  data.classes = {"0", "1", "2", "3", "4", "5"};
  std::map<std::uint64_t, Packet> got;
  g->observe("rb.features", [&](const Packet& p) { got[p.seq()] = p; });
  g->run();
  for (auto& [seq, p] : got) {
    TrainSample t;
    t.packet = p;
    t.label = std::to_string(seq % scenes % 6);
    t.source = "scene " + std::to_string(seq % scenes);
    t.frame = seq;
    data.samples.push_back(std::move(t));
  }
  const NodeConfig& clf = robust_classifier();
  const NodeTypeInfo* info = Registry::global().find(clf.type);
  if (!info || !info->spec.trainer) {
    error = "the robust pipeline's classifier (" + clf.type + ", node '" + clf.id + "' of robust.yaml) is not installed or has no trainer";
    return false;
  }
  const TrainerSpec& trainer = *info->spec.trainer;
  const Params node_params = resolve_params(clf, info->spec);
  NodeSpec option_schema;
  option_schema.type = clf.type;
  option_schema.params = trainer.options;
  NodeConfig opts;
  opts.id = "--opt";
  opts.type = clf.type;
  // A quick fit where the trainer has these options (the SVM's do): the bench times prediction, not training.
  for (const ParamSpec& o : trainer.options) {
    if (o.name == "grid") set_param(opts, "grid", "coarse");
    if (o.name == "folds") set_param(opts, "folds", "2");
  }
  const Params options = resolve_params(opts, option_schema);
  TrainContext ctx;
  ctx.data = &data;
  ctx.options = &options;
  ctx.node_params = &node_params;
  ctx.artifact = robust_model();
  TrainReport report;
  const Status st = trainer.fit(ctx, report);
  if (!st.is_ok()) {
    error = "training the robust pipeline's SVM on " + std::to_string(data.samples.size()) + " frames: " + st.message();
    return false;
  }
  return true;
}

// Before the robust pipeline runs at a size: its reference (loaded once) and its graph's SVM, each trained on this
// size's frames.
bool prepare_robust(const std::vector<PipelineDef>& defs, const std::string& dir, std::string& error) {
  const auto it = std::find_if(defs.begin(), defs.end(), [](const PipelineDef& d) { return d.robust; });
  if (it == defs.end()) return true;
  if (!load_robust_reference(error)) return false;
  if (robust_classifier().type.empty()) {
    const std::string file = (fs::path(dir) / "robust.yaml").string();
    Diagnostics d;
    const GraphConfig shipped = parse_graph_file(file, d);
    for (const NodeConfig& n : shipped.nodes)
      for (const PortBinding& b : n.outputs)
        if (b.stream == "rb.gesture") robust_classifier() = n;
    if (robust_classifier().type.empty()) {
      error = file + ": no node produces rb.gesture (the robust pipeline's classifier)" + (d.empty() ? "" : ":\n" + d.str());
      return false;
    }
    robust_model() = (fs::temp_directory_path() / ("gestureflow_bench_robust_" + std::to_string(::getpid()) + ".model")).string();
    set_param(robust_classifier(), "model", robust_model());
  }
  if (!robust_reference()->train(frames(), error)) return false;
  return train_robust_model(*it, dir, error);
}

// The temporary model goes when the command ends.
struct RemoveRobustModel {
  ~RemoveRobustModel() {
    std::error_code ec;
    if (!robust_model().empty()) fs::remove(robust_model(), ec);
  }
};

// ---- live: a paced camera ---------------------------------------------------------------------------------

struct LiveRun {
  int threads = 0;
  double rate = 0;
  std::uint64_t captured = 0, computed = 0, joined = 0, lost = 0;
  double latency_median_ms = 0, latency_p99_ms = 0, compute_ms = 0, drift = 0;
  double real_fps = 0;  // frames captured over the run's wall time: below the rate where the camera waited
  std::size_t max_depth = 0;  // the deepest queue of the camera's stream
  std::vector<double> latencies_ms;  // capture to sink, every joined gesture, in frame order
};

// The pipeline on a camera paced at `rate` frames/s for `seconds`: the camera's stream `latest` (as a live camera's
// is), and per gesture stream a sink that pairs it with the frame, where a results writer sits.
bool run_live(const PipelineDef& def, const std::string& dir, int threads, double rate, double seconds, LiveRun& out,
              std::string& error) {
  const int count = std::max(1, static_cast<int>(std::lround(rate * seconds)));
  std::string yaml = "name: bench_live_" + def.name + "\nthreads: " + std::to_string(threads) + "\ninclude: [";
  yaml += include_list(def, dir);
  yaml += "]\nstreams:\n  frames: {policy: latest}\nnodes:\n  - {id: src, type: " + gf::bench::ReplaySource::camera_spec().type +
          ", params: {count: " + std::to_string(count) + ", fps: " + fmt(rate, 3) + "}, outputs: {FRAME: frames}}\n";
  for (std::size_t k = 0; k < def.gestures.size(); ++k)
    yaml += "  - {id: sink" + std::to_string(k) + ", type: " + gf::bench::ResultSink::spec().type + ", params: {slot: " +
            std::to_string(k) + "}, inputs: {FRAME: frames, GESTURE: " + def.gestures[k] + "}}\n";
  Diagnostics d;
  GraphConfig cfg = parse_graph_string(yaml, "<bench live " + def.name + ">", d);
  add_nodes(def, cfg);
  validate_graph(cfg, Registry::global(), d);
  auto g = d.empty() ? Graph::create(cfg, Registry::global(), d) : nullptr;
  if (!g) {
    error = d.str();
    return false;
  }
  auto& arrivals = gf::bench::ResultSink::arrivals();
  for (auto& a : arrivals) a.clear();
  std::vector<std::vector<std::uint64_t>> computed(def.gestures.size());
  for (std::size_t k = 0; k < def.gestures.size(); ++k) {
    computed[k].reserve(static_cast<std::size_t>(count));
    g->observe(def.gestures[k], [&c = computed[k]](const Packet& p) { c.push_back(p.seq()); });
  }
  const double t0 = steady_seconds();
  const RunResult r = g->run();
  const double wall = steady_seconds() - t0;
  if (!r.ok) {
    error = r.stop_reason;
    return false;
  }
  const GraphStats st = g->stats();
  out.real_fps = wall > 0 ? count / wall : 0;
  out.threads = threads;
  out.rate = rate;
  out.captured = static_cast<std::uint64_t>(count);
  std::vector<std::pair<std::uint64_t, double>> by_frame;  // (frame, latency ms) of every sink
  for (std::size_t k = 0; k < def.gestures.size(); ++k) {
    out.computed += computed[k].size();
    out.joined += arrivals[k].size();
    std::set<std::uint64_t> arrived;
    for (const auto& a : arrivals[k]) {
      arrived.insert(a.seq);
      by_frame.emplace_back(a.seq, a.latency_s * 1000);
    }
    for (std::uint64_t s : computed[k]) out.lost += arrived.count(s) ? 0 : 1;
  }
  // In frame order, so the drift's first and last quarters are early and late frames of every gesture stream.
  std::stable_sort(by_frame.begin(), by_frame.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  std::vector<double> lat;
  lat.reserve(by_frame.size());
  for (const auto& f : by_frame) lat.push_back(f.second);
  if (!lat.empty()) {
    out.latency_median_ms = median_of(lat);
    out.latency_p99_ms = metrics::quantile(lat, 0.99);
    // Backlog shows as latency that grows over the run: the last quarter's median against the first quarter's.
    const std::size_t q = std::max<std::size_t>(1, lat.size() / 4);
    std::vector<double> first(lat.begin(), lat.begin() + static_cast<std::ptrdiff_t>(q));
    std::vector<double> last(lat.end() - static_cast<std::ptrdiff_t>(q), lat.end());
    out.drift = median_of(first) > 0 ? median_of(last) / median_of(first) : 0;
  }
  out.latencies_ms = std::move(lat);
  for (const NodeStats& n : st.nodes)
    if (n.id != "src" && n.id.rfind("sink", 0) != 0) out.compute_ms += n.latency.median_us / 1000;
  for (const StreamStats& q : st.streams)
    if (q.stream == "frames") out.max_depth = std::max(out.max_depth, q.max_depth);
  return true;
}

bool parse_rates(const std::string& s, std::vector<double>& out) {
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, ',');) {
    try {
      std::size_t used = 0;
      const double v = std::stod(item, &used);
      if (used != item.size() || !(v >= 1 && v <= 1000)) throw std::invalid_argument(item);
      out.push_back(v);
    } catch (...) {
      std::cerr << "error: --live: '" << item << "' is not a frame rate (1 to 1000 frames/s), e.g. --live 30,60,120\n";
      return false;
    }
  }
  if (out.empty()) std::cerr << "error: --live: no frame rate given, e.g. --live 30,60,120\n";
  return !out.empty();
}

bool parse_sizes(const std::string& s, std::vector<cv::Size>& out) {
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, ',');) {
    int w = 0, h = 0;
    char x = 0;
    std::stringstream is(item);
    if (!(is >> w >> x >> h) || x != 'x' || w < 64 || h < 48 || w > 7680 || h > 4320 || !is.eof()) {
      std::cerr << "error: --sizes: '" << item << "' is not WIDTHxHEIGHT (64x48 to 7680x4320), e.g. 640x480\n";
      return false;
    }
    out.emplace_back(w, h);
  }
  return !out.empty();
}

bool parse_threads(const std::string& s, std::vector<int>& out) {
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, ',');) {
    if (item == "all") {
      out.push_back(cores);
      continue;
    }
    try {
      std::size_t used = 0;
      const int t = std::stoi(item, &used);
      if (used != item.size() || t < 0 || t > 256) throw std::invalid_argument(item);
      out.push_back(t);
    } catch (...) {
      std::cerr << "error: --threads: '" << item << "' is not a thread count (0 = the calling thread) or 'all'\n";
      return false;
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return !out.empty();
}

// The frames of one size: `scenes` medium synthetic scenes of six persons, into replay_frames().
void render_frames(cv::Size size, int scenes, unsigned seed) {
  frames().clear();
  synth::Renderer r(seed);
  synth::Options o;
  o.difficulty = synth::Difficulty::Medium;
  o.width = size.width;
  o.height = size.height;
  std::vector<synth::Person> persons;
  for (int i = 0; i < 6; ++i) persons.push_back(r.sample_person(o));
  for (int i = 0; i < scenes; ++i) frames().push_back(r.render(r.sample_scene(persons[static_cast<std::size_t>(i) % 6], i % 6, o)).bgr);
}

// ---- plots (--plots DIR) ------------------------------------------------------------------------------------

struct KeptRun {  // one pipeline at one size, every variant
  std::string pipeline;
  cv::Size size;
  std::vector<Variant> vars;
};
struct KeptLive {
  std::string pipeline;
  cv::Size size;
  std::vector<LiveRun> runs;
};

std::string size_text(cv::Size s) { return std::to_string(s.width) + "x" + std::to_string(s.height); }

// The folder for --plots, made before the runs so a bad one fails at once; false (with the error printed) if not.
bool make_plots_dir(const std::string& dir) {
  if (dir.empty()) return true;
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) {
    std::cerr << "error: --plots: " << dir << ": not a folder\n";
    return false;
  }
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) {
    std::cerr << "error: --plots: " << dir << ": cannot make the folder (" << ec.message() << ")\n";
    return false;
  }
  return true;
}

void write_plot(const std::string& dir, const std::string& name, const std::string& svg) {
  const std::string path = (fs::path(dir) / name).string();
  write_file_atomic(path, svg, "a bench plot");
  std::printf("bench: wrote %s\n", path.c_str());
}

std::vector<std::string> pipeline_order(const std::vector<KeptRun>& kept) {
  std::vector<std::string> names;
  for (const KeptRun& k : kept)
    if (std::find(names.begin(), names.end(), k.pipeline) == names.end()) names.push_back(k.pipeline);
  return names;
}

// Latency vs frame size, throughput vs threads and the per-frame compute histogram, one panel per pipeline.
void write_bench_plots(const std::string& dir, const std::vector<KeptRun>& kept) {
  using namespace gf::cli::plot;
  const std::vector<std::string> names = pipeline_order(kept);
  std::vector<LinePanel> by_size, by_threads;
  std::vector<HistPanel> hists;
  for (const std::string& name : names) {
    std::vector<const KeptRun*> runs;
    for (const KeptRun& k : kept)
      if (k.pipeline == name) runs.push_back(&k);
    std::sort(runs.begin(), runs.end(), [](const KeptRun* x, const KeptRun* y) { return x->size.area() < y->size.area(); });
    // 1. ms per frame against megapixels, a line per variant (a cost proportional to pixels is a straight line
    // through the origin).
    LinePanel ls{name, "megapixels per frame", "ms per frame (median, min-max)", {}, {}, 0, ""};
    for (std::size_t v = 0; v < runs.front()->vars.size(); ++v) {
      Series se{runs.front()->vars[v].label, {}, {}, {}, {}, runs.front()->vars[v].threads == -2};
      for (const KeptRun* r : runs) {
        const Spread ms = spread(r->vars[v].reps, [](const Rep& x) { return x.ms_per_frame; });
        se.x.push_back(r->size.area() / 1e6);
        se.y.push_back(ms.median);
        se.lo.push_back(ms.min);
        se.hi.push_back(ms.max);
      }
      ls.series.push_back(std::move(se));
    }
    by_size.push_back(std::move(ls));
    // 2. frames/s against the graph's thread count, relative to the fewest threads, a line per size.
    const Variant* base = nullptr;
    for (const Variant& v : runs.front()->vars)
      if (v.threads >= 0 && (!base || v.threads < base->threads)) base = &v;
    if (base) {
      LinePanel lt{name, "graph threads", "frames/s relative to threads: " + std::to_string(base->threads), {}, {}, 0, ""};
      if (name == "side_by_side") {
        lt.guide_y = 1.7;
        lt.guide_label = "target on 2 cores: 1.7x";
      }
      for (const Variant& v : runs.front()->vars)
        if (v.threads >= 0) lt.x_ticks.emplace_back(v.threads, std::to_string(v.threads));
      for (const KeptRun* r : runs) {
        double base_fps = 0;
        for (const Variant& v : r->vars)
          if (v.threads == base->threads) base_fps = spread(v.reps, [](const Rep& x) { return x.fps; }).median;
        Series se{size_text(r->size) + " (" + fmt(base_fps, 0) + " frames/s at threads " + std::to_string(base->threads) + ")",
                  {}, {}, {}, {}, false};
        for (const Variant& v : r->vars) {
          if (v.threads < 0 || base_fps <= 0) continue;
          const Spread fps = spread(v.reps, [](const Rep& x) { return x.fps; });
          se.x.push_back(v.threads);
          se.y.push_back(fps.median / base_fps);
          se.lo.push_back(fps.min / base_fps);
          se.hi.push_back(fps.max / base_fps);
        }
        lt.series.push_back(std::move(se));
      }
      by_threads.push_back(std::move(lt));
    }
    // 3. the per-frame compute at the size nearest 640x480, every repetition's frames pooled.
    const KeptRun* near = runs.front();
    for (const KeptRun* r : runs)
      if (std::abs(r->size.area() - 640 * 480) < std::abs(near->size.area() - 640 * 480)) near = r;
    HistPanel h{name + " at " + size_text(near->size), "compute ms per frame", {}};
    for (const Variant& v : near->vars) {
      std::vector<double> all;
      for (const Rep& r : v.reps) all.insert(all.end(), r.frame_ms.begin(), r.frame_ms.end());
      h.samples.emplace_back(v.label, std::move(all));
    }
    hists.push_back(std::move(h));
  }
  write_plot(dir, "bench_latency_vs_size.svg",
             line_chart_svg("gestureflow bench: time per frame against frame size (wall time over the run / frames)", by_size));
  write_plot(dir, "bench_throughput_vs_threads.svg",
             line_chart_svg("gestureflow bench: throughput against the graph's thread count (recorded input, lossless)", by_threads));
  write_plot(dir, "bench_compute_histogram.svg",
             histogram_svg("gestureflow bench: per-frame compute (reference: timed; graph: the process() times of the nodes "
                           "on the frame's path)", hists));
}

// Capture-to-sink latency of every live run, one panel per pipeline, size and thread count, an outline per rate.
void write_live_plots(const std::string& dir, const std::vector<KeptLive>& kept) {
  using namespace gf::cli::plot;
  std::vector<HistPanel> hists;
  for (const KeptLive& k : kept) {
    std::vector<int> threads;
    for (const LiveRun& r : k.runs)
      if (std::find(threads.begin(), threads.end(), r.threads) == threads.end()) threads.push_back(r.threads);
    for (int t : threads) {
      HistPanel h{k.pipeline + " at " + size_text(k.size) + ", threads " + std::to_string(t), "capture to sink, ms", {}};
      for (const LiveRun& r : k.runs)
        if (r.threads == t) h.samples.emplace_back(fmt(r.rate, 0) + " fps", r.latencies_ms);
      hists.push_back(std::move(h));
    }
  }
  write_plot(dir, "bench_live_latency_histogram.svg",
             histogram_svg("gestureflow bench --live: capture-to-result latency of every joined gesture", hists));
}

int run_live_bench(const BenchArgs& a, const std::vector<cv::Size>& sizes, const std::vector<int>& threads,
                   const std::vector<double>& rates, const std::vector<PipelineDef>& defs) {
  std::printf("gestureflow bench --live: %zu size(s) x %zu pipeline(s); graph with threads %s; a camera paced at %s "
              "frames/s for %.1f s each, its stream `latest`; %u cores; malloc: %s\n",
              sizes.size(), defs.size(), a.threads.c_str(), a.live.c_str(), a.seconds,
              std::max(1u, std::thread::hardware_concurrency()), malloc_tuning().c_str());
  nlohmann::json out = nlohmann::json::array();
  std::vector<KeptLive> kept;
  std::uint64_t lost_total = 0;
  RemoveRobustModel remove_model;
  for (const cv::Size& size : sizes) {
    render_frames(size, a.scenes, a.seed);
    if (std::string err; !prepare_robust(defs, a.dir, err)) {
      std::cerr << "error: " << err << "\n";
      return 1;
    }
    for (const PipelineDef& def : defs) {
      std::printf("\n%s at %dx%d, live\n", def.name.c_str(), size.width, size.height);
      std::printf("  %-11s %7s %8s %9s %9s %8s %7s %5s %11s %9s %11s %12s %7s %6s\n", "variant", "fps in", "fps real", "captured",
                  "computed", "dropped", "joined", "lost", "median ms", "p99 ms", "compute ms", "p99/compute", "drift",
                  "depth");
      nlohmann::json jr = nlohmann::json::array();
      kept.push_back({def.name, size, {}});
      for (int t : threads)
        for (double rate : rates) {
          LiveRun lr;
          std::string err;
          if (!run_live(def, a.dir, t, rate, a.seconds, lr, err)) {
            std::cerr << "error: the live " << def.name << " graph: " << err << "\n";
            return 1;
          }
          lost_total += lr.lost;
          kept.back().runs.push_back(lr);
          const std::uint64_t streams = def.gestures.size();
          const std::uint64_t dropped = lr.captured * streams - std::min(lr.captured * streams, lr.computed);
          const double ratio = lr.compute_ms > 0 ? lr.latency_p99_ms / lr.compute_ms : 0;
          std::printf("  %-11s %7.0f %8.1f %9llu %9llu %8llu %7llu %5llu %11s %9s %11s %12s %7s %6zu\n",
                      ("threads: " + std::to_string(t)).c_str(), rate, lr.real_fps, static_cast<unsigned long long>(lr.captured),
                      static_cast<unsigned long long>(lr.computed), static_cast<unsigned long long>(dropped),
                      static_cast<unsigned long long>(lr.joined), static_cast<unsigned long long>(lr.lost),
                      fmt(lr.latency_median_ms, 2).c_str(), fmt(lr.latency_p99_ms, 2).c_str(), fmt(lr.compute_ms, 2).c_str(),
                      fmt(ratio, 2).c_str(), fmt(lr.drift, 2).c_str(), lr.max_depth);
          jr.push_back({{"threads", t},
                        {"fps", rate},
                        {"real_fps", lr.real_fps},
                        {"captured", lr.captured},
                        {"computed", lr.computed},
                        {"dropped", dropped},
                        {"joined", lr.joined},
                        {"lost", lr.lost},
                        {"latency_ms", {{"median", lr.latency_median_ms}, {"p99", lr.latency_p99_ms}}},
                        {"compute_ms", lr.compute_ms},
                        {"p99_to_compute", ratio},
                        {"latency_drift", lr.drift},
                        {"frames_max_depth", lr.max_depth}});
        }
      out.push_back({{"pipeline", def.name}, {"width", size.width}, {"height", size.height}, {"seconds", a.seconds}, {"live", jr}});
    }
  }
  std::printf("\nfps in: the camera's rate; fps real: the frames it made over the run's wall time (with threads 0 the "
              "camera is read by the graph's one thread, so it waits for the graph instead of dropping: the rate "
              "falls). captured: frames it made; computed: gestures computed (per gesture stream, "
              "summed); dropped: frames the `latest` stream let go because the graph was busy; joined: gestures that "
              "reached the sink beside their frame, where a results writer sits; lost: computed but never joined. "
              "median/p99 ms: capture to the sink. compute ms: a frame's compute (the sum of the nodes' medians). "
              "drift: the last quarter's median latency over the first quarter's (backlog grows it). depth: the "
              "deepest queue of the camera's stream.\n");
  std::printf("lost results: %llu\n", static_cast<unsigned long long>(lost_total));
  if (!a.json.empty()) {
    nlohmann::json doc = {{"command", "gestureflow bench --live"},
                          {"cores", std::max(1u, std::thread::hardware_concurrency())},
                          {"malloc", malloc_tuning()},
                          {"seed", a.seed},
                          {"runs", out}};
    write_file_atomic(a.json, doc.dump(2) + "\n", "the bench's JSON");
    std::printf("bench: wrote %s\n", a.json.c_str());
  }
  if (!a.plots.empty()) write_live_plots(a.plots, kept);
  return lost_total == 0 ? 0 : 1;
}

// ---- start-up: whole processes of the command, each running one frame -----------------------------------------

struct ProcessCost {
  double seconds = 0;
  double peak_mb = 0;
  int status = 0;
  bool traced = true;  // peak_mb is the child's own (else wait4's, which includes this process's)
};

// The VmHWM line of /proc/PID/status in MB (the peak resident memory of the process's current image); 0 if none.
double vm_hwm_mb(pid_t pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(f, line);)
    if (line.rfind("VmHWM:", 0) == 0) return std::strtod(line.c_str() + 6, nullptr) / 1024.0;  // kB
  return 0;
}

// Runs argv to its end with stdout and stderr to /dev/null: wall time and the child's peak resident memory. The
// peak is read from /proc at the child's exit (it is traced, stopping only at its exec and its exit), because
// wait4's ru_maxrss of a child counts the memory of the process it was forked from: this one's.
ProcessCost run_process(const std::vector<std::string>& argv, bool trace) {
  std::vector<char*> args;
  for (const auto& s : argv) args.push_back(const_cast<char*>(s.c_str()));
  args.push_back(nullptr);
  ProcessCost c;
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid < 0) {
    c.status = -1;
    return c;
  }
  if (pid == 0) {
    if (trace) ptrace(PTRACE_TRACEME, 0, nullptr, nullptr);
    const int null = open("/dev/null", O_WRONLY);
    if (null >= 0) {
      dup2(null, 1);
      dup2(null, 2);
    }
    execv(args[0], args.data());
    _exit(127);
  }
  int st = 0;
  struct rusage ru{};
  bool first = true;
  for (;;) {
    if (wait4(pid, &st, 0, &ru) < 0) {
      if (errno == EINTR) continue;
      c.status = -1;
      return c;
    }
    if (WIFEXITED(st) || WIFSIGNALED(st)) break;
    if (!WIFSTOPPED(st)) continue;
    int deliver = WSTOPSIG(st);
    if (trace && first && deliver == SIGTRAP) {  // the stop at exec: from now on, stop once more at the exit
      ptrace(PTRACE_SETOPTIONS, pid, nullptr, reinterpret_cast<void*>(PTRACE_O_TRACEEXIT | PTRACE_O_EXITKILL));
      deliver = 0;
    } else if ((st >> 8) == (SIGTRAP | (PTRACE_EVENT_EXIT << 8))) {
      c.peak_mb = vm_hwm_mb(pid);
      deliver = 0;
    }
    first = false;
    ptrace(PTRACE_CONT, pid, nullptr, reinterpret_cast<void*>(static_cast<long>(deliver)));
  }
  c.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  c.status = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
  if (c.peak_mb == 0) {  // not traced (or ptrace refused): the figure that includes this process's, an upper bound
    c.peak_mb = static_cast<double>(ru.ru_maxrss) / 1024.0;
    c.traced = false;
  }
  return c;
}

// `gestureflow bench --startup`: the command's start-up as a user meets it. Each case is a whole process (the
// command at /proc/self/exe, so the one being measured is this build), run once to warm the page cache and the
// plugin index, then --reps times. A one-frame run's wall time and peak memory bound the start-up to its first
// frame from above (they include that frame and the exit). The reference is a bare process (/bin/true).
int run_startup_bench(const BenchArgs& a) {
  std::error_code ec;
  const std::string exe = fs::read_symlink("/proc/self/exe", ec).string();
  if (exe.empty()) {
    std::cerr << "error: cannot find this program's path (/proc/self/exe)\n";
    return 1;
  }
  const fs::path tmp = fs::temp_directory_path() / ("gf_bench_startup_" + std::to_string(::getpid()));
  fs::create_directories(tmp);
  // Shipped pipelines cut to one frame, their outputs moved into a folder of the bench's own.
  auto pipeline = [&](const std::string& file, bool video) {
    std::vector<std::string> v = {exe, "run", (fs::path(a.dir) / file).string(), "--set", "camera.count=1", "--set",
                                  "results.path=" + (tmp / (file + ".jsonl")).string()};
    if (video) v.insert(v.end(), {"--set", "overlay.path=" + (tmp / (file + ".avi")).string()});
    return v;
  };
  struct Case {
    std::string name;
    std::vector<std::string> argv;
    bool target;  // a run to its first frame: the targets apply
  };
  const std::vector<Case> cases = {
      {"bare process (/bin/true)", {"/bin/true"}, false},
      {"gestureflow --version", {exe, "--version"}, false},
      {"run p2_results.yaml, 1 frame", pipeline("p2_results.yaml", false), true},
      {"run p1_results.yaml, 1 frame", pipeline("p1_results.yaml", false), true},
      {"run p2_rules.yaml (+ overlay video), 1 frame", pipeline("p2_rules.yaml", true), false},
  };
  const int reps = a.quick ? 3 : a.reps;
  std::printf("start-up: %d runs per case after one warm-up, %s\n\n", reps, exe.c_str());
  std::printf("%-44s %22s %22s %9s\n", "case", "seconds median (min-max)", "peak MB median (min-max)", "time/bare");
  nlohmann::json jcases = nlohmann::json::array();
  double bare = 0;
  bool failed = false, met = true, traced = true;
  bool trace = true;
  for (const Case& c : cases) {
    // The warm-up. A child that fails when traced (a sanitizer's leak check ptraces its own process) is run
    // untraced, and so is every child after it.
    int status = run_process(c.argv, trace).status;
    if (status != 0 && trace && (status = run_process(c.argv, false).status) == 0) trace = false;
    if (status != 0) {
      std::string cmd;
      for (const auto& w : c.argv) cmd += (cmd.empty() ? "" : " ") + w;
      std::cerr << "error: bench --startup: '" << c.name << "' failed; run it by hand: " << cmd << "\n";
      failed = true;
      continue;
    }
    std::vector<double> secs, mb;
    for (int r = 0; r < reps; ++r) {
      const ProcessCost pc = run_process(c.argv, trace);
      secs.push_back(pc.seconds);
      mb.push_back(pc.peak_mb);
      traced = traced && pc.traced;
    }
    const Spread t = spread_of(secs), m = spread_of(mb);
    if (bare == 0) bare = t.median;
    std::printf("%-44s %7.3f (%.3f-%.3f) %9.1f (%.1f-%.1f) %9.1f%s\n", c.name.c_str(), t.median, t.min, t.max,
                m.median, m.min, m.max, t.median / std::max(1e-6, bare), c.target ? "  *" : "");
    if (c.target && (t.median > 0.15 || m.median > 30)) met = false;
    jcases.push_back({{"case", c.name}, {"argv", c.argv},
                      {"seconds", {{"median", t.median}, {"min", t.min}, {"max", t.max}}},
                      {"peak_mb", {{"median", m.median}, {"min", m.min}, {"max", m.max}}}, {"target", c.target}});
  }
  std::printf("\nseconds: the process's wall time from fork to exit; peak MB: its peak resident memory (VmHWM at its "
              "exit). "
              "For a one-frame run both bound the start-up to the first frame from above. * targets (start-up "
              "<= 0.15 s, <= 30 MB before the first frame): %s. An overlay video loads OpenCV's videoio when it "
              "writes its first frame (docs/architecture.md, media modules).\n",
              met ? "met" : "NOT met");
  if (!traced)
    std::printf("peak MB: the children could not be traced (ptrace refused, or a sanitizer build whose leak check "
                "traces them itself), so the figures are wait4's, "
                "which include the memory of this process at the fork: upper bounds.\n");
  if (!a.json.empty()) {
    nlohmann::json doc = {{"command", "gestureflow bench --startup"}, {"repetitions", reps}, {"cases", jcases},
                          {"targets_met", met}, {"peak_is_the_childs_own", traced}};
    write_file_atomic(a.json, doc.dump(2) + "\n", "the bench's JSON");
    std::printf("bench: wrote %s\n", a.json.c_str());
  }
  fs::remove_all(tmp, ec);
  return failed ? 1 : 0;
}

int run_bench(BenchArgs a) {
  if (a.startup) return run_startup_bench(a);
  const bool live = !a.live.empty();
  if (a.quick && live) {
    a.sizes = "640x480";
    a.threads = "all";
    a.seconds = 1.5;
    a.scenes = 12;
  } else if (a.quick) {
    a.sizes = "320x240,640x480";
    a.threads = "0,all";
    a.frames = 60;
    a.reps = 2;
    a.scenes = 12;
  }
  std::vector<cv::Size> sizes;
  std::vector<int> threads;
  std::vector<double> rates;
  if (!parse_sizes(a.sizes, sizes) || !parse_threads(a.threads, threads)) return 2;
  if (live && !parse_rates(a.live, rates)) return 2;
  if (!make_plots_dir(a.plots)) return 2;
  std::vector<PipelineDef> defs;
  {
    const auto known = known_pipelines();
    std::stringstream ss(a.pipelines);
    for (std::string item; std::getline(ss, item, ',');) {
      auto it = std::find_if(known.begin(), known.end(), [&](const PipelineDef& d) { return d.name == item; });
      if (it == known.end()) {
        std::cerr << "error: --pipelines: '" << item << "' is not one of p1, p2, robust, side_by_side\n";
        return 2;
      }
      defs.push_back(*it);
    }
  }
  for (const auto& d : defs)
    for (const auto& inc : d.includes)
      if (!fs::is_regular_file(fs::path(a.dir) / "include" / inc)) {
        std::cerr << "error: " << (fs::path(a.dir) / "include" / inc).string()
                  << ": not found (--dir: the folder holding the shipped pipelines, default 'pipelines')\n";
        return 2;
      }
  if (!Registry::global().find(gf::bench::ReplaySource::spec().type))
    Registry::global().add(gf::bench::ReplaySource::spec(), [] { return std::make_unique<gf::bench::ReplaySource>(); },
                           "<gestureflow bench>");
  if (live && !Registry::global().find(gf::bench::ResultSink::spec().type)) {
    Registry::global().add(gf::bench::ResultSink::spec(), [] { return std::make_unique<gf::bench::ResultSink>(); },
                           "<gestureflow bench>");
    Registry::global().add(gf::bench::ReplaySource::camera_spec(), [] { return std::make_unique<gf::bench::ReplaySource>(); },
                           "<gestureflow bench>");
  }
  if (live) return run_live_bench(a, sizes, threads, rates, defs);
  cv::MatAllocator* const allocator_before = cv::Mat::getDefaultAllocator();
  cv::Mat::setDefaultAllocator(&counter());
  cv::setNumThreads(1);  // OpenCV's own threads off: the graph's threads are what is measured
  const bool peak_ok = reset_peak_rss();

  std::printf("gestureflow bench: %zu size(s) x %zu pipeline(s); graph with threads %s, and the straight-line "
              "reference; %d frames x %d repetitions (%d rendered scenes replayed, medium difficulty, seed %u); "
              "OpenCV threads: 1; %u cores; malloc: %s\n",
              sizes.size(), defs.size(), a.threads.c_str(), a.frames, a.reps, a.scenes, a.seed,
              std::max(1u, std::thread::hardware_concurrency()), malloc_tuning().c_str());
  nlohmann::json out = nlohmann::json::array();
  std::vector<KeptRun> kept;
  RemoveRobustModel remove_model;
  for (const cv::Size& size : sizes) {
    render_frames(size, a.scenes, a.seed);
    if (std::string err; !prepare_robust(defs, a.dir, err)) {
      std::cerr << "error: " << err << "\n";
      return 1;
    }
    counter().image_bytes = static_cast<std::size_t>(size.area()) / 4;

    for (const PipelineDef& def : defs) {
      std::vector<Variant> vars;
      vars.push_back({"reference", -2, {}, 0});
      std::vector<GraphConfig> cfgs;
      for (int t : threads) {
        std::string yaml = "name: bench_" + def.name + "\nthreads: " + std::to_string(t) + "\ninclude: [";
        yaml += include_list(def, a.dir);
        yaml += "]\nnodes:\n  - {id: src, type: " + gf::bench::ReplaySource::spec().type + ", params: {count: " + std::to_string(a.frames) +
                "}, outputs: {FRAME: frames}}\n";
        Diagnostics d;
        GraphConfig cfg = parse_graph_string(yaml, "<bench " + def.name + ">", d);
        add_nodes(def, cfg);
        validate_graph(cfg, Registry::global(), d);
        if (!d.empty()) {
          std::cerr << "error: the " << def.name << " bench graph: " << d.str() << "\n";
          return 2;
        }
        cfgs.push_back(std::move(cfg));
        vars.push_back({"threads: " + std::to_string(t), t, {}, 0});
      }
      for (int k = 0; k < a.reps; ++k)
        for (std::size_t v = 0; v < vars.size(); ++v) {
          if (peak_ok) reset_peak_rss();
          Rep rep;
          if (vars[v].threads == -2) {
            rep = run_reference(def, a.frames);
          } else {
            std::string err;
            if (!run_graph(cfgs[v - 1], def, a.frames, rep, err)) {
              std::cerr << "error: the " << def.name << " graph: " << err << "\n";
              return 1;
            }
          }
          vars[v].peak_rss_mb = std::max(vars[v].peak_rss_mb, peak_rss_mb());
          vars[v].reps.push_back(std::move(rep));
        }

      // The report of this size and pipeline.
      std::printf("\n%s at %dx%d\n", def.name.c_str(), size.width, size.height);
      std::printf("  %-12s %24s %9s %10s %10s %12s %9s %13s %14s %9s\n", "variant", "ms/frame (min-max)", "frames/s",
                  "median ms", "p99 ms", "graph/ref", "agree", "faults/frame", "allocs/frame", "peak MB");
      nlohmann::json jv = nlohmann::json::array();
      for (const Variant& v : vars) {
        const Spread ms = spread(v.reps, [](const Rep& r) { return r.ms_per_frame; });
        const Spread fps = spread(v.reps, [](const Rep& r) { return r.fps; });
        const Spread med = spread(v.reps, [](const Rep& r) { return r.median_ms; });
        const Spread p99 = spread(v.reps, [](const Rep& r) { return r.p99_ms; });
        const Spread flt = spread(v.reps, [](const Rep& r) { return r.faults_per_frame; });
        const Spread all = spread(v.reps, [](const Rep& r) { return r.allocs_per_frame; });
        const Spread img = spread(v.reps, [](const Rep& r) { return r.image_allocs_per_frame; });
        // graph/reference per repetition (each against the reference of the same repetition).
        std::vector<double> ratios;
        for (std::size_t k = 0; k < v.reps.size() && k < vars[0].reps.size(); ++k)
          if (vars[0].reps[k].ms_per_frame > 0) ratios.push_back(v.reps[k].ms_per_frame / vars[0].reps[k].ms_per_frame);
        const double ratio = median_of(ratios);
        const double rmin = ratios.empty() ? 0 : *std::min_element(ratios.begin(), ratios.end());
        const double rmax = ratios.empty() ? 0 : *std::max_element(ratios.begin(), ratios.end());
        // Agreement with the reference's finger count, frame by frame (first repetition).
        int same = 0, n = 0;
        if (!v.reps.empty() && !vars[0].reps.empty())
          for (std::size_t i = 0; i < v.reps[0].fingers.size() && i < vars[0].reps[0].fingers.size(); ++i, ++n)
            same += v.reps[0].fingers[i] == vars[0].reps[0].fingers[i];
        const std::string ratio_s = v.threads == -2 ? "-" : fmt(ratio) + " (" + fmt(rmin) + "-" + fmt(rmax) + ")";
        std::printf("  %-12s %8s (%6s-%6s) %9.0f %10s %10s %12s %8s%% %13.1f %7.1f (%4.1f) %9.0f\n", v.label.c_str(),
                    fmt(ms.median, 3).c_str(), fmt(ms.min, 2).c_str(), fmt(ms.max, 2).c_str(), fps.median,
                    fmt(med.median, 3).c_str(), fmt(p99.median, 3).c_str(), ratio_s.c_str(),
                    v.threads == -2 ? "-" : fmt(n ? 100.0 * same / n : 0, 0).c_str(), flt.median, all.median, img.median,
                    v.peak_rss_mb);
        nlohmann::json stages = nlohmann::json::object();
        std::map<std::string, std::vector<double>> sm, sp;
        for (const Rep& r : v.reps)
          for (const auto& [name, mp] : r.stages) {
            sm[name].push_back(mp.first);
            sp[name].push_back(mp.second);
          }
        std::string line;
        for (const auto& [name, vals] : sm) {
          stages[name] = {{"median_ms", median_of(vals)}, {"p99_ms", median_of(sp[name])}};
          line += "  " + name + " " + fmt(median_of(vals), 3) + "/" + fmt(median_of(sp[name]), 3);
        }
        std::printf("  %12s stages (median/p99 ms):%s\n", "", line.c_str());
        nlohmann::json j = {{"variant", v.label},
                            {"ms_per_frame", {{"median", ms.median}, {"min", ms.min}, {"max", ms.max}}},
                            {"frames_per_s", {{"median", fps.median}, {"min", fps.min}, {"max", fps.max}}},
                            {"frame_median_ms", med.median},
                            {"frame_p99_ms", p99.median},
                            {"minor_faults_per_frame", {{"median", flt.median}, {"min", flt.min}, {"max", flt.max}}},
                            {"mat_allocations_per_frame", all.median},
                            {"image_allocations_per_frame", img.median},
                            {"peak_rss_mb", v.peak_rss_mb},
                            {"stages", stages}};
        if (v.threads != -2) {
          j["threads"] = v.threads;
          j["ratio_to_reference"] = {{"median", ratio}, {"min", rmin}, {"max", rmax}};
          j["agreement_with_reference"] = n ? static_cast<double>(same) / n : 0.0;
        }
        jv.push_back(j);
      }
      out.push_back({{"pipeline", def.name}, {"width", size.width}, {"height", size.height}, {"frames", a.frames},
                     {"repetitions", a.reps}, {"variants", jv}});
      if (!a.plots.empty()) kept.push_back({def.name, size, std::move(vars)});
    }
  }
  std::printf("\nms/frame: wall time over the run / frames (its median over repetitions, min-max). median/p99 ms: a "
              "frame's compute (reference: timed; graph: the sum of its nodes' process() times on the frame's path). graph/ref: against "
              "the reference of the same repetition. agree: frames whose finger count matches the reference's. "
              "faults: minor page faults; allocs: OpenCV matrix allocations (in parentheses those of at least a "
              "quarter of the frame's pixels in bytes). peak MB: the process's peak resident memory during the "
              "variant%s.\n",
              peak_ok ? "" : " (could not reset the peak here: the process's peak so far)");
  if (!a.json.empty()) {
    nlohmann::json doc = {{"command", "gestureflow bench"},
                          {"cores", std::max(1u, std::thread::hardware_concurrency())},
                          {"opencv_threads", 1},
                          {"malloc", malloc_tuning()},
                          {"seed", a.seed},
                          {"runs", out}};
    write_file_atomic(a.json, doc.dump(2) + "\n", "the bench's JSON");
    std::printf("bench: wrote %s\n", a.json.c_str());
  }
  if (!a.plots.empty()) write_bench_plots(a.plots, kept);
  cv::Mat::setDefaultAllocator(allocator_before);  // OpenCV 4.6 has no null default: the one before comes back
  return 0;
}

}  // namespace

std::function<int()> add_bench_command(CLI::App& app) {
  auto a = std::make_shared<BenchArgs>();
  auto* c = app.add_subcommand("bench", "Time the pipelines' graphs against independent straight-line references on generated frames");
  c->add_option("--sizes", a->sizes, "frame sizes, WIDTHxHEIGHT,... (default 320x240,640x480,1280x720,1920x1080)");
  c->add_option("--threads", a->threads, "the graph's thread counts, N,... or 'all' (default 0,1,all)");
  c->add_option("--pipelines", a->pipelines, "any of p1,p2,robust,side_by_side (default: all four)");
  c->add_option("--frames", a->frames, "frames per run (default 300)")->check(CLI::Range(1, 1000000));
  c->add_option("--reps", a->reps, "repetitions, graph and reference interleaved (default 5)")->check(CLI::Range(1, 1000));
  c->add_option("--scenes", a->scenes, "distinct rendered scenes the frames cycle through (default 24)")->check(CLI::Range(1, 10000));
  c->add_option("--seed", a->seed, "the scenes' seed (default 11)");
  c->add_option("--dir", a->dir, "the folder of the shipped pipelines (default 'pipelines': run from the source tree)");
  c->add_option("--live", a->live, "instead: live runs, a camera paced at these frames/s (e.g. 30,60,120) into a "
                 "`latest` stream; capture-to-result latency, dropped frames and lost results");
  c->add_flag("--startup", a->startup, "instead: the command's start-up, as whole processes each running one "
              "synthetic frame (P1, P2, with and without an overlay video) against a bare process: wall time and "
              "peak resident memory, --reps runs each");
  c->add_option("--seconds", a->seconds, "seconds per live run (default 5)")->check(CLI::Range(0.1, 3600.0));
  c->add_flag("--quick", a->quick, "the short run CI does: 320x240 and 640x480, threads 0 and all, 60 frames x 2 "
              "(with --live: 640x480, all threads, 1.5 s per rate; with --startup: 3 runs per case)");
  c->add_option("--json", a->json, "write every figure as JSON");
  c->add_option("--plots", a->plots, "write SVG plots into this folder: time per frame against frame size, throughput "
                "against threads, the per-frame compute histogram (with --live: the capture-to-result latency histogram)");
  c->footer("P1 is the shipped P1 through its fingertip count (include/p1_tips_core.yaml), P2 as published "
            "(include/p2_core.yaml), robust the robust pipeline (include/robust_core.yaml with the classic skin prior, "
            "no tracking, and an SVM trained on each size's frames first), side_by_side P1 and P2 on one stream. The "
            "robust reference is a module (<libdir>/gestureflow/bench/gf_bench_robust.so: OpenCV's face cascade and "
            "HOG, libsvm). Timings are printed, not checked: targets and "
            "measured tables are in docs/benchmarks.md. With --live a lost result (a gesture computed that never "
            "reached the sink beside its frame) is an error: exit 1.");
  return [a, c]() -> int {
    if (!*c) return -1;
    return guarded([&] { return run_bench(*a); });
  };
}

}  // namespace gf::cli
