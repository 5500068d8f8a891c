// gestureflow soak — runs a pipeline (default: the side-by-side graph, both robots simulated) on endless synthetic
// input for a while and samples resident memory, throughput and end-to-end latency at a fixed interval. At the end
// it checks what a long run must hold: memory grows at most 5% after the warm-up, the latency does not drift, and
// every frame the source emitted is in every results file (the run is lossless: recorded, not live, input).
#include "soak_cmd.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <filesystem>
#include <functional>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <thread>

#include <sys/resource.h>

#include <nlohmann/json.hpp>

#include "gf/files.hpp"
#include "gf/graph.hpp"
#include "gf/log.hpp"
#include "gf/metrics.hpp"
#include "gf/registry.hpp"
#include "prepare.hpp"

namespace fs = std::filesystem;

namespace gf::cli {

namespace {

struct SoakArgs {
  std::string pipeline = "pipelines/side_by_side.yaml", out, json;
  std::vector<std::string> sets;
  double minutes = 30, sample = 60, warmup = 60, max_growth = 5, max_drift = 1.5;
  bool keep = false;
};

double rss_mb() {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("VmRSS:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  return 0;
}

// The process's CPU time (user + system, every thread), seconds.
double process_cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec) / 1e6;
}

struct Sample {
  double t = 0, rss = 0, fps = 0;
  double cpu_ms_per_frame = 0;  // the process's CPU time in the interval over its frames
  std::uint64_t frames = 0;
  std::size_t rss_reads = 0;  // how many reads rss is the median of
  std::map<std::string, std::pair<double, double>> latency;  // stream -> (median, p99) ms in the interval
};

long long count_lines(const std::string& path) {
  std::ifstream in(path);
  long long n = 0;
  for (std::string line; std::getline(in, line);) n += line.empty() ? 0 : 1;
  return n;
}

int soak(const SoakArgs& a) {
  GraphConfig cfg;
  if (!prepare(a.pipeline, a.sets, cfg)) return 2;
  // The source: endless frames, as fast as the graph takes them. A source qualifies when it declares `count`
  // (0 = endless, as the synthetic source does); a `sequence` is cleared (its random mode) and `live` turned off.
  NodeConfig* src = nullptr;
  const NodeSpec* src_spec = nullptr;
  for (auto& n : cfg.nodes)
    if (const auto* info = Registry::global().find(n.type); info && info->spec.is_source()) {
      src = &n;
      src_spec = &info->spec;
    }
  if (!src || !src_spec->find_param("count")) {
    std::cerr << "error: " << a.pipeline
              << ": soak needs a source with a 'count' param where 0 means endless (the synthetic source: synth)\n";
    return 2;
  }
  const SourceLoc here{"<soak>", 0, 0, ""};
  src->params["count"] = ParamValue{YAML::Node(0), here, here};
  if (src_spec->find_param("sequence")) src->params["sequence"] = ParamValue{YAML::Node(std::string()), here, here};
  if (src_spec->find_param("live")) src->params["live"] = ParamValue{YAML::Node(false), here, here};
  // Outputs into a folder of their own; the videos are dropped (30 minutes of them would fill the disk).
  const std::string out = a.out.empty() ? (fs::temp_directory_path() / ("gf_soak_" + std::to_string(::getpid()))).string() : a.out;
  fs::create_directories(out);
  std::vector<std::string> results;
  std::vector<NodeConfig> kept;
  auto is_video = [](const std::string& f) {
    const std::string e = lower_ext(f);
    return e == ".mp4" || e == ".avi" || e == ".mkv" || e == ".mov" || e == ".webm";
  };
  for (auto& n : cfg.nodes) {
    const auto* info = Registry::global().find(n.type);
    // A sink (no outputs) that writes a video is left out.
    bool video_sink = info->spec.outputs.empty() && !info->spec.results_sink;
    bool writes_video = false;
    for (const auto& ps : info->spec.params) {
      auto it = n.params.find(ps.name);
      const std::string v = !ps.writes ? "" : it != n.params.end() ? it->second.value.as<std::string>("") : ps.default_value.as<std::string>("");
      writes_video = writes_video || (!v.empty() && is_video(v));
    }
    if (video_sink && writes_video) continue;
    for (const auto& ps : info->spec.params) {
      if (!ps.writes) continue;
      auto it = n.params.find(ps.name);
      const std::string was = it != n.params.end() ? it->second.value.as<std::string>("") : ps.default_value.as<std::string>("");
      if (was.empty()) continue;
      const std::string moved = (fs::path(out) / (n.id + "_" + fs::path(was).filename().string())).string();
      n.params[ps.name] = ParamValue{YAML::Node(moved), here, here};
      if (info->spec.results_sink && ps.name == "path") results.push_back(moved);
    }
    kept.push_back(n);
  }
  cfg.nodes = kept;
  Diagnostics diag;
  validate_graph(cfg, Registry::global(), diag);
  if (!diag.empty()) {
    std::cerr << diag.str() << "error: " << a.pipeline << ": the pipeline without its video writers is not valid\n";
    return 2;
  }
  share_cores_with_opencv(cfg.threads);  // as `run` does
  auto graph = Graph::create(cfg, Registry::global(), diag);
  if (!graph) {
    std::cerr << diag.str();
    return 1;
  }
  // Latency: from the frame's entry into the graph (Packet::origin) to each gesture stream.
  std::mutex mu;
  std::map<std::string, std::vector<float>> lat;  // us, this interval
  std::atomic<std::uint64_t> frames{0};
  const std::string src_stream = src->outputs.empty() ? "" : src->outputs.front().stream;
  graph->observe(src_stream, [&](const Packet&) { ++frames; });
  for (const auto& n : cfg.nodes)
    for (const auto& o : n.outputs)
      if (const auto* info = Registry::global().find(n.type)) {
        const int k = info->spec.output_index(o.tag);
        if (k >= 0 && info->spec.outputs[static_cast<std::size_t>(k)].type == PortType::Gesture)
          graph->observe(o.stream, [&, s = o.stream](const Packet& p) {
            if (p.origin() <= 0) return;
            const auto us = static_cast<float>((steady_seconds() - p.origin()) * 1e6);
            std::lock_guard<std::mutex> lk(mu);
            lat[s].push_back(us);
          });
      }

  const double t0 = steady_seconds(), total = a.minutes * 60;
  std::vector<Sample> samples;
  std::mutex stop_mu;
  std::condition_variable stop_cv;
  bool finished = false;
  std::printf("soak: %s for %.1f min on endless synthetic frames, a sample every %.0f s (RSS: the median of a read a "
              "second), warm-up %.0f s; outputs in %s\n",
              a.pipeline.c_str(), a.minutes, a.sample, a.warmup, out.c_str());
  std::printf("%8s %10s %9s %8s %9s  %s\n", "t (s)", "frames", "frames/s", "RSS MB", "CPU ms/f",
              "latency median / p99 (ms) per gesture stream");
  std::thread sampler([&] {
    std::uint64_t last_frames = 0;
    double last_t = 0, last_cpu = process_cpu_seconds();
    std::vector<double> rss_reads;  // once a second in the interval
    for (;;) {
      const double next = std::min(total, last_t + a.sample);
      for (;;) {
        rss_reads.push_back(rss_mb());
        const double left = t0 + next - steady_seconds();
        if (left <= 0) break;
        std::unique_lock<std::mutex> lk(stop_mu);
        if (stop_cv.wait_for(lk, std::chrono::duration<double>(std::min(1.0, left)), [&] { return finished; })) return;
      }
      Sample s;
      s.t = steady_seconds() - t0;
      // The interval's resident size: the median of its reads. One read lands anywhere in the frames' transient
      // buffers (freed, kept or trimmed by malloc), a spread of about 5% on the side-by-side graph; a leak moves the
      // median, that spread does not.
      s.rss_reads = rss_reads.size();
      s.rss = metrics::quantile(std::move(rss_reads), 0.5);
      rss_reads.clear();
      s.frames = frames.load();
      s.fps = static_cast<double>(s.frames - last_frames) / std::max(1e-9, s.t - last_t);
      const double cpu = process_cpu_seconds();
      s.cpu_ms_per_frame = s.frames > last_frames ? (cpu - last_cpu) * 1e3 / static_cast<double>(s.frames - last_frames) : 0;
      last_cpu = cpu;
      {
        std::lock_guard<std::mutex> lk(mu);
        for (auto& [stream, v] : lat) {
          const LatencySummary q = summarize_latency(std::move(v));
          s.latency[stream] = {q.median_us / 1e3, q.p99_us / 1e3};
          v.clear();
        }
      }
      std::string l;
      for (auto& [stream, m] : s.latency) l += stream + " " + cv::format("%.1f / %.1f", m.first, m.second) + "   ";
      std::printf("%8.0f %10llu %9.1f %8.1f %9.2f  %s\n", s.t, static_cast<unsigned long long>(s.frames), s.fps, s.rss,
                  s.cpu_ms_per_frame, l.c_str());
      std::fflush(stdout);
      samples.push_back(s);
      last_frames = s.frames;
      last_t = s.t;
      if (s.t >= total - 1e-6) {
        graph->stop();
        return;
      }
    }
  });
  StopOnSignal on_signal(graph.get());
  const RunResult r = graph->run();
  {
    std::lock_guard<std::mutex> lk(stop_mu);
    finished = true;
  }
  stop_cv.notify_all();
  sampler.join();
  graph.reset();

  // The verdict, over the samples after the warm-up.
  std::vector<Sample> steady;
  for (const auto& s : samples)
    if (s.t >= a.warmup - 1e-6) steady.push_back(s);
  nlohmann::json j;
  j["pipeline"] = a.pipeline;
  j["minutes"] = a.minutes;
  j["frames"] = frames.load();
  j["samples"] = nlohmann::json::array();
  for (const auto& s : samples) {
    nlohmann::json e{{"t", s.t}, {"frames", s.frames}, {"fps", s.fps}, {"rss_mb", s.rss}, {"rss_reads", s.rss_reads},
                     {"cpu_ms_per_frame", s.cpu_ms_per_frame}};
    for (auto& [stream, m] : s.latency) e["latency_ms"][stream] = {{"median", m.first}, {"p99", m.second}};
    j["samples"].push_back(e);
  }
  bool ok = r.ok && StopOnSignal::received() == 0;
  std::printf("\n");
  if (steady.size() >= 2) {
    // Start and end are each the median of up to three samples (a third of them at most): one noisy sample on a
    // shared machine is not a trend. (A mean let one sample move it: P1's median latency read 1.0, 2.0, 1.0 ms in
    // the last three samples of a fresh-clone run, a mean of 1.33 against 0.83 at the start, x1.57.)
    const std::size_t w = std::max<std::size_t>(1, std::min<std::size_t>(3, steady.size() / 3));
    auto window_of = [&](bool head, const std::function<double(const Sample&)>& f) {
      std::vector<double> v;
      for (std::size_t i = 0; i < w; ++i) v.push_back(f(head ? steady[i] : steady[steady.size() - 1 - i]));
      return metrics::quantile(std::move(v), 0.5);
    };
    const double rss0 = window_of(true, [](const Sample& s) { return s.rss; }), rss1 = window_of(false, [](const Sample& s) { return s.rss; });
    double peak = 0;
    for (const auto& s : steady) peak = std::max(peak, s.rss);
    const double growth = (rss1 - rss0) / rss0 * 100;
    std::printf("memory: %.1f MB after the warm-up, %.1f MB at the end (medians of %zu samples), peak %.1f MB: %+.1f%% (limit +%.0f%%)\n",
                rss0, rss1, w, peak, growth, a.max_growth);
    j["rss_growth_percent"] = growth;
    j["rss_peak_mb"] = peak;
    ok = ok && growth <= a.max_growth;
    // The work per frame: the process's CPU time over its frames. Another process on the machine slows the wall
    // clock (the latencies below) but hardly this; a cost that grows with the run's length (a store searched every
    // frame, say) raises both.
    const auto cpu_of = [](const Sample& s) { return s.cpu_ms_per_frame; };
    const double cpu0 = window_of(true, cpu_of), cpu1 = window_of(false, cpu_of);
    const double cpu_drift = cpu0 > 0 ? cpu1 / cpu0 : 0;
    std::printf("CPU per frame: %.2f ms after the warm-up, %.2f ms at the end: x%.2f (limit x%.2f)\n", cpu0, cpu1, cpu_drift,
                a.max_drift);
    j["cpu_drift"] = cpu_drift;
    ok = ok && cpu_drift <= a.max_drift;
    for (auto& [stream, m] : steady.front().latency) {
      auto median_of = [&, s = stream](const Sample& x) { return x.latency.count(s) ? x.latency.at(s).first : 0.0; };
      const double first = window_of(true, median_of), lastm = window_of(false, median_of);
      const double drift = first > 0 ? lastm / first : 0;
      std::printf("latency %s: median %.2f ms after the warm-up, %.2f ms at the end: x%.2f (limit x%.2f)\n", stream.c_str(), first,
                  lastm, drift, a.max_drift);
      j["latency_drift"][stream] = drift;
      ok = ok && drift <= a.max_drift;
    }
  } else {
    std::printf("memory and latency: fewer than two samples after the warm-up; raise --minutes or lower --sample\n");
    ok = false;
  }
  const auto emitted = static_cast<long long>(frames.load());
  for (const auto& f : results) {
    const long long n = count_lines(f);
    std::printf("results %s: %lld of %lld frames (%lld lost)\n", f.c_str(), n, emitted, emitted - n);
    j["results"][fs::path(f).filename().string()] = {{"records", n}, {"lost", emitted - n}};
    ok = ok && n == emitted;
  }
  if (!r.ok) std::printf("the run failed: %s\n", r.stop_reason.c_str());
  j["passed"] = ok;
  if (!a.json.empty()) {
    try {
      write_file_atomic(a.json, j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n", "the soak's JSON");
      std::printf("json: %s\n", a.json.c_str());
    } catch (const std::exception& e) {
      std::cerr << "error: --json: " << e.what() << "\n";
      ok = false;
    }
  }
  if (a.out.empty() && !a.keep) {
    std::error_code ec;
    fs::remove_all(out, ec);
  }
  std::printf("soak: %s\n", ok ? "passed" : "FAILED");
  if (const int sig = StopOnSignal::received()) return exit_for_signal(sig);
  return ok ? 0 : 1;
}

}  // namespace

std::function<int()> add_soak_command(CLI::App& app) {
  auto a = std::make_shared<SoakArgs>();
  auto* c = app.add_subcommand("soak", "Run a pipeline for a long time on endless synthetic input; sample memory and latency");
  c->add_option("pipeline", a->pipeline, "pipeline whose source takes count: 0 for endless frames (default: pipelines/side_by_side.yaml)");
  c->add_option("--minutes", a->minutes, "how long (default 30)")->check(CLI::Range(0.05, 10000.0));
  c->add_option("--sample", a->sample, "seconds between samples (default 60)")->check(CLI::Range(1.0, 3600.0));
  c->add_option("--warmup", a->warmup, "seconds before the memory and latency baseline (default 60)")->check(CLI::Range(0.0, 36000.0));
  c->add_option("--max-growth", a->max_growth, "resident memory may grow this many percent after the warm-up (default 5)");
  c->add_option("--max-drift", a->max_drift, "the median latency and the CPU time per frame at the end may be this many times those after the warm-up (default 1.5)");
  c->add_option("--set", a->sets, "node.param=value override (repeatable)");
  c->add_option("--out", a->out, "keep the results and plots in this folder (default: a temporary folder, removed)");
  c->add_option("--json", a->json, "write the samples and the verdict as JSON");
  c->footer("Exit 0 when memory grew at most --max-growth % after the warm-up, the median latency and the CPU time per "
            "frame at most --max-drift times, and every results file holds every frame; 1 otherwise. The overlay videos are not written.");
  return [a, c]() -> int {
    if (!*c) return -1;
    return guarded([&] { return soak(*a); });
  };
}

}  // namespace gf::cli
