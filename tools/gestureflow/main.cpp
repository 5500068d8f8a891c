// gestureflow — run, validate and inspect YAML gesture pipelines built from plugin nodes.
#include <unistd.h>

#include <algorithm>
#include <functional>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>

#include <CLI/CLI.hpp>

#include "gf/crash.hpp"
#include "gf/graph.hpp"
#include "gf/log.hpp"
#include "gf/plugin.hpp"
#include "gf/media.hpp"
#include "gf/version.hpp"
#include "compare_cmd.hpp"
#include "inspect.hpp"
#include "new_plugin_cmd.hpp"
#include "prepare.hpp"
#include "run_summary.hpp"
#include "bench_cmd.hpp"
#include "malloc_tuning.hpp"
#include "soak_cmd.hpp"
#include "synth_cmd.hpp"
#include "train_cmd.hpp"
#include "watch.hpp"

namespace {

using gf::cli::kExitOk, gf::cli::kExitRuntime, gf::cli::kExitInvalid;

std::string exe_path(const char* argv0) {
  char buf[4096];
  ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n > 0) return std::string(buf, static_cast<std::size_t>(n));
  return argv0;
}

struct Env {
  std::vector<std::string> plugin_dirs;
  gf::PluginReport report;
};

// Loads plugins; prints rejections. Returns false when any plugin was rejected. `lazily`: through the plugin
// index, so only the plugins whose node types the pipeline names are loaded (gf/plugin.hpp).
bool load(Env& env, const std::string& exe, const std::vector<std::string>& extra, bool lazily) {
  env.plugin_dirs = extra;
  for (auto& d : gf::default_plugin_dirs(exe)) env.plugin_dirs.push_back(d);
  env.report = lazily ? gf::load_plugins_lazily(gf::Registry::global(), env.plugin_dirs, gf::default_plugin_index_path())
                      : gf::load_plugins(gf::Registry::global(), env.plugin_dirs);
  for (auto& e : env.report.errors) std::cerr << "error: " << e << "\n";
  return env.report.errors.empty();
}

// --plugin-dir is read before the command line is parsed: the loaded trainers add their flags and commands.
std::vector<std::string> plugin_dirs_in(int argc, char** argv) {
  std::vector<std::string> dirs;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--plugin-dir" && i + 1 < argc) dirs.push_back(argv[++i]);
    else if (a.rfind("--plugin-dir=", 0) == 0) dirs.push_back(a.substr(13));
  }
  return dirs;
}

// The subcommand, read before parsing like --plugin-dir: the first word that is neither an option nor the value
// of a global option that takes one.
std::string subcommand_in(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--plugin-dir" || a == "--log-level" || a == "--log-file") {
      ++i;
      continue;
    }
    if (!a.empty() && a[0] == '-') continue;
    return a;
  }
  return "";
}

// External commands: `gestureflow NAME ...` runs `gestureflow-NAME ...` from the folder of this binary (like git),
// so tools that link robot or plugin code (gestureflow-nao-sweep) stay out of the command itself.
bool has_subcommand(CLI::App& app, const std::string& name) {
  for (const CLI::App* sub : app.get_subcommands({}))
    if (sub->check_name(name)) return true;
  return false;
}

std::vector<std::string> external_commands(const std::string& exe) {
  std::vector<std::string> names;
  std::error_code ec;
  const auto dir = std::filesystem::path(exe).parent_path();
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    const std::string f = e.path().filename().string();
    if (f.rfind("gestureflow-", 0) == 0 && e.is_regular_file(ec) && access(e.path().c_str(), X_OK) == 0) names.push_back(f.substr(12));
  }
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace

int main(int argc, char** argv) {
  gf::install_crash_report();  // a crash in a plugin names its node (gf/crash.hpp)
  gf::cli::tune_malloc();       // large frame buffers are reused, not faulted back in every frame (malloc_tuning.hpp)
  CLI::App app{"gestureflow " GF_CORE_VERSION
               " - turn a camera's view of a hand into robot motion.\n"
               "Pipelines are YAML graphs of plugin nodes; see docs/yaml.md.\n"
               "Exit codes: 0 success, 1 runtime failure, 2 invalid pipeline or arguments, 128+N stopped by signal N "
               "(130: Ctrl-C), its outputs closed and valid."};
  app.require_subcommand(1);
  std::string log_level = "info";
  std::vector<std::string> extra_dirs;
  // Global options work before or after the subcommand (fallthrough): gestureflow run x.yaml --log-level debug.
  app.fallthrough();
  auto* log_level_opt =
      app.add_option("--log-level", log_level, "trace, debug, info, warn, error, critical, off (default: info, or SPDLOG_LEVEL)");
  int verbose = 0, quiet = 0;
  std::string log_file;
  app.add_flag("-v,--verbose", verbose, "more log: debug (-vv: trace)");
  app.add_flag("-q,--quiet", quiet, "less log: warnings and errors only (-qq: errors only)");
  app.add_option("--log-file", log_file, "also write the log to this file (appended)");
  // Declared for --help and parsing; plugin_dirs_in() reads it before parsing, since plugins add flags.
  app.add_option("--plugin-dir", extra_dirs, "extra plugin folder, searched first (repeatable)");
  app.set_version_flag("--version", std::string("gestureflow ") + GF_CORE_VERSION + " (" + gf::core_build_id() + ")");

  // run
  auto* run = app.add_subcommand("run", "Run a pipeline to the end of its sources");
  std::string run_file;
  std::vector<std::string> run_sets;
  bool run_stats = false;
  int run_threads = -2;
  double run_stall = 0;
  run->add_option("pipeline", run_file, "pipeline YAML file")->required();
  run->add_option("--set", run_sets, "override a param: node.param=value (repeatable)")
      ->allow_extra_args(false);
  run->add_option("--threads", run_threads, "worker threads: 0 = one thread in topological order (deterministic); default: the pipeline's 'threads:'")
      ->check(CLI::Range(0, 256));
  run->add_option("--stall-timeout", run_stall, "seconds without progress before a running graph is reported stalled")
      ->check(CLI::PositiveNumber);
  int run_in_flight = -1;
  run->add_option("--in-flight", run_in_flight,
                  "frames of a source anywhere in the graph at once (bounds memory on recorded input); 0 = as far "
                  "ahead as the queues allow")
      ->check(CLI::Range(0, 1000));
  std::string run_source;
  run->add_option("--source", run_source,
                  "replace the pipeline's frame source (same id) by whichever source opens it: synth-sequence, "
                  "camera[:DEVICE], video:PATH, dataset:PATH, bag:PATH, or a file/folder (gestureflow plugins lists the sources)");
  run->add_flag("--stats", run_stats, "print per-node latency (median, p99) and per-stream drop counts at the end");
  bool run_cpu_time = false;
  run->add_flag("--cpu-time", run_cpu_time,
                "also measure each node's CPU time per frame (the results file's node_cpu_ms): its own cost, without "
                "the waits for a core");
  std::string run_robot_video;
  run->add_option("--robot-video", run_robot_video,
                  "write a video of the simulated robot (every node with a robot_video param: the robot backends; "
                  "with several, each file gets the node id before its extension)");
  bool run_show = false;
  run->add_flag("--show", run_show,
                "show the overlays live in a window as they are written (q or Esc stops); where there is no display "
                "it says so and runs on");
  bool run_watch = false;
  run->add_flag("--watch", run_watch,
                "follow the pipeline's files while it runs: on each save they are read and validated again; a valid "
                "edit swaps the graph between two frames (unchanged nodes, the source and its position are kept), "
                "an invalid one prints its errors and the running graph goes on");
  std::string run_summary;
  run->add_option("--summary", run_summary,
                  "where to write the run's summary (markdown: every file written, accuracy on labeled frames); "
                  "default: summary.md in the folder that holds every output");

  // validate
  auto* validate = app.add_subcommand("validate", "Check pipelines without building any node; lists every error");
  std::vector<std::string> val_files;
  std::vector<std::string> val_sets;
  validate->add_option("pipelines", val_files, "pipeline YAML files")->required();
  validate->add_option("--set", val_sets, "override a param: node.param=value (repeatable)")
      ->allow_extra_args(false);

  // plugins
  auto* plugins = app.add_subcommand("plugins", "List the plugin search path, the plugins found and their node types");

  // inspect
  auto* inspect = app.add_subcommand("inspect", "Print a node type's ports, params and an example, from its spec");
  std::string insp_type;
  bool insp_all = false, insp_md = false;
  inspect->add_option("type", insp_type, "node type (PascalCase)");
  inspect->add_flag("--all", insp_all, "every node type");
  inspect->add_flag("--markdown", insp_md, "with --all: the Markdown reference (docs/nodes.md)");

  // synth
  auto run_synth = gf::cli::add_synth_command(app);
  auto* synth = app.get_subcommand("synth");
  auto run_new_plugin = gf::cli::add_new_plugin_command(app);
  auto* new_plugin = app.get_subcommand("new-plugin");
  Env env;
  const std::string exe = exe_path(argv[0]);
  // Plugins first: trainers declare their options' flags and their command aliases (e.g. fit-skin). `run` and
  // `validate` add no plugin flags: they load a plugin when their pipeline names one of its node types.
  const std::string sub = subcommand_in(argc, argv);
  // `gestureflow --version` alone and `bench --startup` (its children are the command's own runs) load no plugin
  // at all: not even a first run without a plugin index, which would load them all to write it.
  auto has_arg = [&](const char* flag) {
    return std::any_of(argv + 1, argv + argc, [flag](const char* a) { return std::strcmp(a, flag) == 0; });
  };
  const bool no_plugins = (sub.empty() && has_arg("--version")) || (sub == "bench" && has_arg("--startup"));
  const bool lazily = sub == "run" || sub == "validate" || no_plugins;
  const bool plugins_ok = no_plugins || load(env, exe, plugin_dirs_in(argc, argv), lazily);
  auto run_train = gf::cli::add_train_commands(app, !lazily);
  auto run_compare = gf::cli::add_compare_command(app, [&] { return plugins_ok; });
  auto* compare = app.get_subcommand("compare");
  auto run_soak = gf::cli::add_soak_command(app);
  auto* soak = app.get_subcommand("soak");
  auto run_bench = gf::cli::add_bench_command(app);
  auto* bench = app.get_subcommand("bench");

  const auto externals = external_commands(exe);
  if (!externals.empty()) {
    std::string list;
    for (const auto& n : externals) list += "\n  " + n + "  (gestureflow " + n + " --help)";
    app.footer("External commands:" + list);
  }
  if (argc >= 2 && argv[1][0] != '-' && !has_subcommand(app, argv[1]) &&
      std::find(externals.begin(), externals.end(), argv[1]) != externals.end()) {
    const std::string tool = (std::filesystem::path(exe).parent_path() / ("gestureflow-" + std::string(argv[1]))).string();
    std::vector<char*> args{const_cast<char*>(tool.c_str())};
    for (int i = 2; i < argc; ++i) args.push_back(argv[i]);
    args.push_back(nullptr);
    execv(tool.c_str(), args.data());
    std::cerr << "error: cannot run " << tool << ": " << std::strerror(errno) << "\n";
    return kExitRuntime;
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int rc = app.exit(e);
    return rc == 0 ? kExitOk : kExitInvalid;
  }
  // --log-level, else -v/-q, else SPDLOG_LEVEL, else info.
  std::string level = log_level, level_from = "--log-level";
  if (log_level_opt->count() == 0) {
    if (verbose || quiet) {
      level = verbose >= 2 ? "trace" : verbose ? "debug" : quiet >= 2 ? "error" : "warn";
    } else if (const std::string env = gf::env_log_level(); !env.empty()) {
      level = env;
      level_from = "SPDLOG_LEVEL";
    }
  }
  if (!gf::set_log_level(level)) {
    std::cerr << "error: " << level_from << ": unknown level '" << level
              << "' (trace, debug, info, warn, error, critical, off)\n";
    return kExitInvalid;
  }
  if (!log_file.empty())
    if (const std::string e = gf::add_log_file(log_file); !e.empty()) {
      std::cerr << "error: --log-file: " << e << "\n";
      return kExitInvalid;
    }
  // A media module (gf/media.hpp) missing from a broken install: say which, instead of terminating.
  auto media_guard = [](const std::function<int()>& fn) {
    try {
      return fn();
    } catch (const gf::media::MediaUnavailable& e) {
      std::cerr << "error: " << e.what() << "\n";
      return kExitRuntime;
    }
  };
  if (*synth) return media_guard(run_synth);  // needs no plugins
  if (*new_plugin) return run_new_plugin();
  if (*compare) return media_guard(run_compare);
  if (auto train_fn = run_train()) {
    if (!plugins_ok) {
      std::cerr << "error: plugins were rejected (above); nothing was started\n";
      return kExitInvalid;
    }
    return train_fn();
  }

  if (*plugins) {
    bool ok = plugins_ok;
    std::cout << "plugin search path:\n";
    for (auto& d : env.report.searched) std::cout << "  " << d << "\n";
    std::cout << "\n";
    for (auto& p : env.report.loaded) {
      std::cout << p.name << " " << p.version << "  " << p.path << "\n";
      for (auto& t : p.types) {
        const auto& spec = gf::Registry::global().find(t)->spec;
        std::cout << "  " << t << " - " << spec.summary << (spec.trainer ? " [trainable]" : "") << "\n";
      }
    }
    if (env.report.loaded.empty()) std::cout << "no plugins found\n";
    std::cout << "\npacket types:";
    for (auto& n : gf::packet_type_names()) std::cout << " " << n;
    std::cout << "\n";
    return ok ? kExitOk : kExitRuntime;
  }

  if (!plugins_ok) {
    std::cerr << "error: plugins were rejected (above); nothing was started\n";
    return kExitInvalid;
  }
  if (*soak) return run_soak();
  if (*bench) return run_bench();

  if (*inspect) {
    const auto& reg = gf::Registry::global();
    if (insp_all) {
      if (insp_md) {
        std::cout << gf::cli::nodes_markdown(reg);
      } else {
        bool first = true;
        for (auto& t : reg.types()) {
          std::cout << (first ? "" : "\n") << gf::cli::describe_node(*reg.find(t));
          first = false;
        }
      }
      return kExitOk;
    }
    if (insp_type.empty()) {
      std::cerr << "error: inspect: give a node type, or --all\n";
      return kExitInvalid;
    }
    const gf::NodeTypeInfo* info = reg.find(insp_type);
    if (!info) {
      std::cerr << "error: unknown node type '" << insp_type << "'" << gf::did_you_mean(insp_type, reg.types())
                << " (gestureflow plugins lists them)\n";
      return kExitInvalid;
    }
    std::cout << gf::cli::describe_node(*info);
    return kExitOk;
  }

  if (*validate) {
    int bad = 0;
    for (auto& f : val_files) {
      gf::GraphConfig cfg;
      if (gf::cli::prepare(f, val_sets, cfg))
        std::cout << f << ": ok (" << cfg.nodes.size() << " nodes)\n";
      else
        ++bad;
    }
    return bad ? kExitInvalid : kExitOk;
  }

  if (*run) {
    gf::GraphConfig cfg;
    if (!gf::cli::prepare(run_file, run_sets, cfg, run_source)) return kExitInvalid;
    if (!run_robot_video.empty() && !gf::cli::set_robot_video(cfg, run_file, run_robot_video)) return kExitInvalid;
    if (run_show && !gf::cli::set_show(cfg, run_file)) return kExitInvalid;
    gf::share_cores_with_opencv(run_threads >= 0 ? run_threads : cfg.threads);
    gf::Diagnostics diag;
    auto graph = gf::Graph::create(cfg, gf::Registry::global(), diag);
    if (!graph) {
      std::cerr << diag.str();
      return kExitRuntime;
    }
    gf::RunOptions opts;
    opts.cpu_time = run_cpu_time;
    if (run_threads >= 0) opts.threads = run_threads;
    if (run_stall > 0) opts.stall_timeout_s = run_stall;
    if (run_in_flight >= 0) opts.max_in_flight = run_in_flight;
    gf::RunResult r;
    {
      gf::cli::StopOnSignal on_signal(graph.get());
      gf::log().info("running {} ({} nodes)", run_file, cfg.nodes.size());
      std::unique_ptr<gf::cli::Watcher> watcher;
      if (run_watch)
        watcher = std::make_unique<gf::cli::Watcher>(*graph, cfg, [&](gf::GraphConfig& next, gf::Diagnostics& diag) {
          if (!gf::cli::read_pipeline(run_file, run_sets, next, run_source, diag)) return false;
          if (!run_robot_video.empty() && !gf::cli::set_robot_video(next, run_file, run_robot_video)) return false;
          if (run_show && !gf::cli::set_show(next, run_file)) return false;
          return true;
        });
      r = graph->run(opts);
      watcher.reset();  // joined: cfg is the graph that ran last
    }
    gf::GraphStats st = graph->stats();
    if (run_stats) std::cout << st.table();
    if (!r.ok) {
      std::cerr << "error: " << (r.stop_reason.empty() ? "the run failed" : r.stop_reason) << "\n";
      for (auto& e : r.errors)
        if (e != r.stop_reason) std::cerr << "  " << e << "\n";
      std::cout.flush();
      if (r.stalled) {
        // A node stuck in process() cannot be joined; leave without running its destructors.
        std::fflush(nullptr);
        std::_Exit(kExitRuntime);
      }
      return kExitRuntime;
    }
    if (!r.errors.empty()) gf::log().warn("{} frame(s) skipped after node errors (on_error: skip)", r.errors.size());
    if (const int sig = gf::cli::StopOnSignal::received()) {
      std::uint64_t frames = 0;
      for (auto& n : st.nodes) frames = std::max(frames, n.processed);
      std::cerr << "interrupted by " << gf::cli::StopOnSignal::name(sig) << " after " << frames << " frames ("
                << std::fixed << std::setprecision(2) << st.wall_s << " s): the frames read were finished, every output closed and valid; the input was not "
                << "read to its end\n";
      std::cout.flush();
      gf::cli::print_run_summary(cfg, {run_file, st.wall_s, run_summary});
      return gf::cli::exit_for_signal(sig);
    }
    gf::log().info("done in {:.2f} s", st.wall_s);
    std::cout.flush();
    gf::cli::print_run_summary(cfg, {run_file, st.wall_s, run_summary});
    return kExitOk;
  }
  return kExitInvalid;
}
