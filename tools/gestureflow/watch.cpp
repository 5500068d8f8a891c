#include "watch.hpp"

#include <chrono>
#include <filesystem>
#include <iostream>
#include <set>

#include "gf/log.hpp"
#include "gf/registry.hpp"

namespace gf::cli {

namespace fs = std::filesystem;

std::vector<std::string> pipeline_files(const gf::GraphConfig& cfg) {
  std::set<std::string> files;
  std::error_code ec;
  auto add = [&](const SourceLoc& l) {
    if (!l.file.empty() && l.text.empty() && fs::is_regular_file(l.file, ec)) files.insert(l.file);
  };
  add(SourceLoc{cfg.file, 0, 0});
  for (const auto& n : cfg.nodes) {
    add(n.loc);
    for (const auto& [k, v] : n.params) add(v.loc);
  }
  for (const auto& s : cfg.streams) add(s.loc);
  return {files.begin(), files.end()};
}

namespace {

// What a file looks like from outside: its time and size (a missing file reads as such, and counts as a change).
std::string stamp(const std::vector<std::string>& files) {
  std::string s;
  for (const auto& f : files) {
    std::error_code ec;
    const auto t = fs::last_write_time(f, ec);
    const auto n = ec ? 0 : fs::file_size(f, ec);
    s += f + "@" + (ec ? std::string("missing") : std::to_string(t.time_since_epoch().count()) + ":" + std::to_string(n)) + ";";
  }
  return s;
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

}  // namespace

Watcher::Watcher(gf::Graph& graph, gf::GraphConfig& current, Reread reread, double poll_s)
    : graph_(graph), current_(current), reread_(std::move(reread)), poll_s_(poll_s) {
  thread_ = std::thread([this] { loop(); });
}

Watcher::~Watcher() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

void Watcher::loop() {
  std::vector<std::string> files = pipeline_files(current_);
  const std::string top = current_.file;
  log().info("watching {} file(s) of {}: a valid edit is swapped in between two frames", files.size(), top);
  std::string seen = stamp(files);
  const auto poll = std::chrono::duration<double>(poll_s_);
  while (!stop_) {
    std::this_thread::sleep_for(poll);
    std::string now = stamp(files);
    if (now == seen) continue;
    // Settle: an editor may write in several steps.
    for (std::string again; !stop_; now = again) {
      std::this_thread::sleep_for(poll / 2);
      again = stamp(files);
      if (again == now) break;
    }
    seen = now;
    if (stop_) break;
    gf::GraphConfig next;
    gf::Diagnostics diag;
    if (!reread_(next, diag)) {
      if (diag.empty()) {  // said above (e.g. --source)
        std::cerr << "watch: " << top << " cannot be used as it is now; the running graph goes on unchanged\n";
        continue;
      }
      std::cerr << diag.str() << "watch: " << top << ": " << diag.size() << (diag.size() == 1 ? " error" : " errors")
                << "; the running graph goes on unchanged\n";
      continue;
    }
    gf::SwapReport rep;
    gf::Diagnostics why;
    if (!graph_.reconfigure(next, gf::Registry::global(), why, &rep)) {
      if (stop_) break;
      std::cerr << "watch: " << top << ": cannot swap the graph: " << why.items().front().message
                << "; the running graph goes on unchanged\n";
      continue;
    }
    current_ = next;
    files = pipeline_files(current_);
    seen = stamp(files);
    if (!rep.changed()) {
      log().info("watch: {} changed, but no node did; the graph runs on", top);
      continue;
    }
    std::string what;
    if (!rep.rebuilt.empty()) what += "rebuilt " + join(rep.rebuilt);
    if (!rep.added.empty()) what += std::string(what.empty() ? "" : "; ") + "added " + join(rep.added);
    if (!rep.removed.empty()) what += std::string(what.empty() ? "" : "; ") + "removed " + join(rep.removed);
    log().info("watch: {} changed: the graph is swapped from frame {} ({})", top, rep.from_frame, what);
  }
}

}  // namespace gf::cli
