#include "run_summary.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "gf/files.hpp"
#include "gf/log.hpp"
#include "gf/registry.hpp"
#include "gf/results.hpp"

namespace fs = std::filesystem;

namespace gf::cli {
namespace {

struct Output {
  std::string node, param, path;
  std::uintmax_t bytes = 0;
  bool results = false;
};

std::string human_size(std::uintmax_t b) {
  char buf[32];
  if (b >= 1024 * 1024)
    std::snprintf(buf, sizeof buf, "%.1f MB", static_cast<double>(b) / (1024.0 * 1024.0));
  else
    std::snprintf(buf, sizeof buf, "%.1f kB", static_cast<double>(b) / 1024.0);
  return buf;
}

std::uintmax_t size_of(const fs::path& p) {
  std::error_code ec;
  if (fs::is_regular_file(p, ec)) return fs::file_size(p, ec);
  std::uintmax_t total = 0;
  if (fs::is_directory(p, ec))
    for (auto it = fs::recursive_directory_iterator(p, ec); !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
      if (it->is_regular_file(ec)) total += it->file_size(ec);
  return total;
}

struct Accuracy {
  std::size_t records = 0, labeled = 0, correct = 0, rejected = 0;
  std::string pipeline;
};

Accuracy accuracy_of(const std::string& path) {
  Accuracy a;
  const ResultsFile f = read_results(path);
  for (const auto& r : f.records) {
    ++a.records;
    if (a.pipeline.empty()) a.pipeline = r.pipeline;
    if (!r.truth) continue;
    ++a.labeled;
    if (r.rejected || !r.gesture)
      ++a.rejected;
    else if (*r.gesture == *r.truth)
      ++a.correct;
  }
  return a;
}

std::string pct(std::size_t n, std::size_t d) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f%%", d ? 100.0 * static_cast<double>(n) / static_cast<double>(d) : 0.0);
  return buf;
}

}  // namespace

std::string print_run_summary(const GraphConfig& cfg, const RunSummaryOptions& o) {
  std::vector<Output> outs;
  for (const auto& n : cfg.nodes) {
    const NodeTypeInfo* info = Registry::global().find(n.type);
    if (!info) continue;
    for (const auto& p : info->spec.params) {
      if (!p.writes) continue;
      std::string value;
      auto it = n.params.find(p.name);
      try {
        if (it != n.params.end() && it->second.value.IsScalar())
          value = it->second.value.as<std::string>();
        else if (it == n.params.end() && p.default_value.IsScalar())
          value = p.default_value.as<std::string>();
      } catch (const std::exception&) {
      }
      std::error_code ec;
      if (value.empty() || !fs::exists(value, ec)) continue;
      outs.push_back({n.id, p.name, value, size_of(value), info->spec.results_sink});
    }
  }
  if (outs.empty()) return {};
  std::ostringstream md;
  md << "# " << (cfg.name.empty() ? o.pipeline_file : cfg.name) << "\n\n`gestureflow run " << o.pipeline_file << "`, "
     << std::fixed;
  md.precision(1);
  md << o.wall_s << " s.\n\n## Files\n\n| node | what | file | size |\n|---|---|---|---|\n";
  std::cout << "\noutputs of " << o.pipeline_file << ":\n";
  std::size_t w = 0;
  for (auto& x : outs) w = std::max(w, x.node.size() + x.param.size() + 1);
  for (auto& x : outs) {
    std::string key = x.node + "." + x.param;
    key.resize(w, ' ');
    std::cout << "  " << key << "  " << x.path << "  (" << human_size(x.bytes) << ")\n";
    md << "| " << x.node << " | " << x.param << " | " << x.path << " | " << human_size(x.bytes) << " |\n";
  }
  bool any_acc = false;
  for (auto& x : outs) {
    if (!x.results) continue;
    Accuracy a;
    try {
      a = accuracy_of(x.path);
    } catch (const std::exception& e) {
      log().warn("summary: cannot read {}: {}", x.path, e.what());
      continue;
    }
    if (!any_acc) {
      std::cout << "accuracy on labeled frames (rejections count as errors):\n";
      md << "\n## Accuracy on labeled frames\n\nRejected frames count as errors.\n\n"
            "| pipeline | results | frames | labeled | correct | rejected | accuracy |\n|---|---|---|---|---|---|---|\n";
      any_acc = true;
    }
    const std::string name = a.pipeline.empty() ? x.node : a.pipeline;
    if (a.labeled)
      std::cout << "  " << name << ": " << pct(a.correct, a.labeled) << " (" << a.correct << " of " << a.labeled
                << " labeled frames; " << a.rejected << " rejected)\n";
    else
      std::cout << "  " << name << ": " << a.records << " frames, none labeled (no accuracy)\n";
    md << "| " << name << " | " << x.path << " | " << a.records << " | " << a.labeled << " | " << a.correct << " | "
       << a.rejected << " | " << (a.labeled ? pct(a.correct, a.labeled) : std::string("-")) << " |\n";
  }
  // The summary file: where asked, else in the one folder that holds every output.
  fs::path target = o.summary_path;
  if (target.empty()) {
    fs::path common = fs::path(outs.front().path).parent_path();
    for (auto& x : outs)
      if (fs::path(x.path).parent_path() != common) return {};
    if (common.empty()) return {};
    target = common / "summary.md";
  }
  try {
    write_file_atomic(target.string(), md.str());
  } catch (const std::exception& e) {
    log().warn("summary: {}", e.what());
    return {};
  }
  std::cout << "summary: " << target.string() << "\n";
  return target.string();
}

}  // namespace gf::cli
