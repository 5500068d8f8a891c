#include <dlfcn.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include "gf/files.hpp"
#include "gf/log.hpp"
#include "gf/plugin.hpp"

namespace fs = std::filesystem;

namespace gf {

std::vector<std::string> default_plugin_dirs(const std::string& exe_path) {
  std::vector<std::string> dirs;
  if (const char* env = std::getenv("GESTUREFLOW_PLUGIN_PATH")) {
    std::string s = env;
    std::size_t start = 0;
    while (start <= s.size()) {
      std::size_t end = s.find(':', start);
      if (end == std::string::npos) end = s.size();
      if (end > start) dirs.push_back(s.substr(start, end - start));
      start = end + 1;
    }
  }
  std::error_code ec;
  fs::path exe = fs::weakly_canonical(fs::path(exe_path), ec);
  if (!exe.empty()) dirs.push_back((exe.parent_path().parent_path() / "lib" / "gestureflow" / "plugins").string());
  return dirs;
}

namespace {
// The key a loaded file is known by (Registry::has_loaded, the plugin index).
std::string canonical_of(const std::string& path) {
  std::error_code ec;
  std::string canon = fs::weakly_canonical(path, ec).string();
  return canon.empty() ? path : canon;
}
}  // namespace

std::string load_plugin_file(Registry& registry, const std::string& path, PluginReport& report) {
  const std::string canon = canonical_of(path);
  if (registry.has_loaded(canon)) return {};  // loading a file twice into one registry is a no-op

  // RTLD_LOCAL: a plugin's symbols stay private; core is a shared dependency, so there is one registry.
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* e = dlerror();
    return "plugin " + path + " failed to load: " + (e ? e : "unknown dlopen error");
  }
  // Never dlclose: nodes and specs (std::function, vtables) made by the plugin may be alive until exit.
  dlerror();
  auto entry = reinterpret_cast<gf_plugin_entry_fn>(dlsym(handle, GF_PLUGIN_ENTRY_SYMBOL));
  if (!entry) return "plugin " + path + " has no entry point '" GF_PLUGIN_ENTRY_SYMBOL "' (is it a gestureflow plugin?)";
  const gf_plugin_descriptor* d = entry();
  if (!d) return "plugin " + path + " returned no descriptor from '" GF_PLUGIN_ENTRY_SYMBOL "'";
  if (d->abi_version != GF_PLUGIN_ABI_VERSION)
    return "plugin " + path + " has ABI version " + std::to_string(d->abi_version) + " but this gestureflow expects ABI version " +
           std::to_string(GF_PLUGIN_ABI_VERSION) + "; rebuild the plugin against this core";
  if (d->struct_size != sizeof(gf_plugin_descriptor))
    return "plugin " + path + " has a descriptor of " + std::to_string(d->struct_size) + " bytes but this gestureflow expects " +
           std::to_string(sizeof(gf_plugin_descriptor)) + "; rebuild the plugin against this core";
  if (!d->build_id) return "plugin " + path + " records no build id; rebuild the plugin against this core";
  if (const std::string why = build_id_mismatch(d->build_id, core_build_id()); !why.empty())
    return "plugin " + path + " cannot share C++ objects with this core (" + why + "): it was built as '" + d->build_id +
           "', core as '" + core_build_id() + "'; rebuild the plugin against this core";
  if (!d->register_nodes) return "plugin " + path + " has no registration function";

  Registrar registrar(path);
  char err[1024] = {0};
  if (d->register_nodes(reinterpret_cast<gf_registrar*>(&registrar), err, sizeof err) != 0)
    return "plugin " + path + " failed to register its node types: " + err;

  // All or nothing: a duplicate rejects the whole plugin, so a graph never runs half of it.
  for (auto& info : registrar.staged()) {
    if (auto* prev = registry.find(info.spec.type))
      return "plugin " + path + " registers node type '" + info.spec.type + "', which " + prev->library +
             " already registers";
  }
  std::set<std::string> seen;
  for (auto& info : registrar.staged())
    if (!seen.insert(info.spec.type).second)
      return "plugin " + path + " registers node type '" + info.spec.type + "' twice";

  PluginInfo pi{path, d->name ? d->name : "", d->version ? d->version : "", {}};
  for (auto& info : registrar.staged()) {
    pi.types.push_back(info.spec.type);
    registry.add(std::move(info.spec), std::move(info.factory), path);
  }
  registry.mark_loaded(canon);
  report.loaded.push_back(std::move(pi));
  log().debug("loaded plugin {} ({} node types)", path, report.loaded.back().types.size());
  return {};
}

namespace {

// The plugin files of `dirs` in load order: each folder's regular `*.so` files, sorted by name.
std::vector<std::string> plugin_files(const std::vector<std::string>& dirs, PluginReport& report) {
  std::vector<std::string> all;
  for (const auto& dir : dirs) {
    report.searched.push_back(dir);
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) {
      log().warn("plugin folder {} {}: skipped", dir, fs::exists(dir, ec) ? "is not a folder" : "does not exist");
      continue;
    }
    std::vector<std::string> files;
    for (auto& e : fs::directory_iterator(dir, ec)) {
      if (e.path().extension() != ".so") continue;
      std::error_code fe;
      if (!e.is_regular_file(fe)) {  // a FIFO or device would block or fail inside dlopen
        log().warn("{}: not a regular file: skipped", e.path().string());
        continue;
      }
      files.push_back(e.path().string());
    }
    std::sort(files.begin(), files.end());
    all.insert(all.end(), files.begin(), files.end());
  }
  return all;
}

}  // namespace

PluginReport load_plugins(Registry& registry, const std::vector<std::string>& dirs) {
  PluginReport report;
  for (auto& f : plugin_files(dirs, report)) {
    std::string err = load_plugin_file(registry, f, report);
    if (!err.empty()) report.errors.push_back(err);
  }
  return report;
}

// ---- The plugin index -------------------------------------------------------------------------------------------

namespace {

constexpr const char* kIndexHeader = "gestureflow-plugin-index 1";
constexpr std::uintmax_t kIndexMaxBytes = 4u << 20;  // a hostile or corrupt cache never costs more than this

struct IndexEntry {
  long long size = -1, mtime_ns = -1, inode = -1;
  std::vector<std::string> types;
  bool same_file(const IndexEntry& o) const { return size == o.size && mtime_ns == o.mtime_ns && inode == o.inode; }
};

bool stat_entry(const std::string& path, IndexEntry& e) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return false;
  e.size = static_cast<long long>(st.st_size);
  e.mtime_ns = static_cast<long long>(st.st_mtim.tv_sec) * 1000000000LL + st.st_mtim.tv_nsec;
  e.inode = static_cast<long long>(st.st_ino);
  return true;
}

// The core the entries were checked against: a plugin the loader accepted for another ABI or build id is loaded
// (and so checked) again.
std::string index_core_line() {
  std::string id = core_build_id();
  std::replace(id.begin(), id.end(), '\t', ' ');
  std::replace(id.begin(), id.end(), '\n', ' ');
  return "core\t" + std::to_string(GF_PLUGIN_ABI_VERSION) + "\t" + id;
}

// Path TAB size TAB mtime_ns TAB inode TAB types (space-separated). A line that does not parse is ignored: its
// file is then simply loaded and indexed again.
std::map<std::string, IndexEntry> read_index(const std::string& path) {
  std::map<std::string, IndexEntry> idx;
  std::error_code ec;
  if (!fs::is_regular_file(path, ec) || fs::file_size(path, ec) > kIndexMaxBytes) return idx;
  std::ifstream in(path);
  std::string line;
  if (!std::getline(in, line) || line != kIndexHeader) return idx;
  if (!std::getline(in, line) || line != index_core_line()) return idx;  // another core: every plugin is checked again
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::size_t start = 0;
    for (;;) {
      const std::size_t tab = line.find('\t', start);
      f.push_back(line.substr(start, tab == std::string::npos ? std::string::npos : tab - start));
      if (tab == std::string::npos) break;
      start = tab + 1;
    }
    if (f.size() != 5 || f[0].empty()) continue;
    IndexEntry e;
    try {
      e.size = std::stoll(f[1]);
      e.mtime_ns = std::stoll(f[2]);
      e.inode = std::stoll(f[3]);
    } catch (...) {
      continue;
    }
    std::istringstream ts(f[4]);
    for (std::string t; ts >> t;) e.types.push_back(t);
    idx[f[0]] = std::move(e);
  }
  return idx;
}

// Through write_file_atomic (gf/files.hpp): a reader sees the old index or the new one, never half of one, and a
// planted temporary file or link is never followed.
void write_index(const std::string& path, const std::map<std::string, IndexEntry>& idx) {
  std::ostringstream out;
  out << kIndexHeader << "\n" << index_core_line() << "\n";
  for (const auto& [file, e] : idx) {
    out << file << '\t' << e.size << '\t' << e.mtime_ns << '\t' << e.inode << '\t';
    for (std::size_t i = 0; i < e.types.size(); ++i) out << (i ? " " : "") << e.types[i];
    out << '\n';
  }
  try {
    write_file_atomic(path, out.str(), "the plugin index");
  } catch (const std::exception& e) {
    log().debug("{}; plugins load without it", e.what());
  }
}

// What the registry's resolver loads from: the indexed files not loaded yet, in load order.
struct Deferred {
  Registry* registry = nullptr;
  std::vector<std::string> files;                 // load order
  std::map<std::string, std::string> type_file;  // node type -> the file that registers it
  void load(const std::string& file) {
    PluginReport r;
    const std::string err = load_plugin_file(*registry, file, r);
    if (!err.empty()) log().error("{}", err);
    files.erase(std::remove(files.begin(), files.end(), file), files.end());
  }
  void load_all() {
    const auto rest = files;
    for (const auto& f : rest) load(f);
  }
};

}  // namespace

std::string default_plugin_index_path() {
  if (const char* own = std::getenv("GESTUREFLOW_PLUGIN_INDEX")) return std::strcmp(own, "off") ? own : "";
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg) return std::string(xdg) + "/gestureflow/plugin-index";
  if (const char* home = std::getenv("HOME"); home && *home) return std::string(home) + "/.cache/gestureflow/plugin-index";
  return "";
}

PluginReport load_plugins_lazily(Registry& registry, const std::vector<std::string>& dirs, const std::string& index_path) {
  if (index_path.empty()) return load_plugins(registry, dirs);
  const bool was_empty = registry.types().empty();
  PluginReport report;
  const std::vector<std::string> files = plugin_files(dirs, report);
  std::map<std::string, IndexEntry> idx = read_index(index_path);
  bool changed = false;
  auto deferred = std::make_shared<Deferred>();
  deferred->registry = &registry;
  // In load order, who registers each type; a second owner means a duplicate, which only loading in order reports.
  std::map<std::string, std::string> owner;
  bool duplicate = false;
  for (const auto& f : files) {
    const std::string canon = canonical_of(f);
    if (registry.has_loaded(canon)) continue;
    IndexEntry now;
    // A path with a tab or newline cannot be written as an index line: such a file always loads at start-up.
    const bool indexable = stat_entry(canon, now) && canon.find_first_of("\t\n") == std::string::npos;
    auto it = idx.find(canon);
    std::vector<std::string> types;
    if (indexable && it != idx.end() && it->second.same_file(now)) {
      types = it->second.types;
      deferred->files.push_back(f);
      for (const auto& t : types) deferred->type_file.emplace(t, f);
    } else {
      const std::size_t before = report.loaded.size();
      const std::string err = load_plugin_file(registry, f, report);
      if (it != idx.end()) {
        idx.erase(it);
        changed = true;
      }
      if (!err.empty()) {
        report.errors.push_back(err);
        continue;
      }
      if (report.loaded.size() > before) {
        types = report.loaded.back().types;
        if (indexable) {
          now.types = types;
          idx[canon] = now;
          changed = true;
        }
      }
    }
    for (const auto& t : types)
      if (!owner.emplace(t, f).second) duplicate = true;
  }
  // Entries of files that are gone.
  for (auto it = idx.begin(); it != idx.end();) {
    std::error_code ec;
    if (!fs::exists(it->first, ec)) {
      it = idx.erase(it);
      changed = true;
    } else {
      ++it;
    }
  }
  if (changed) write_index(index_path, idx);
  if (duplicate) {
    // Loading in order names the same two files, in the same order, as load_plugins does.
    log().debug("plugin index: two plugins register the same node type; loading every plugin in order");
    if (was_empty) {
      registry.clear();
      return load_plugins(registry, dirs);
    }
    PluginReport full = load_plugins(registry, dirs);
    report.loaded.insert(report.loaded.end(), full.loaded.begin(), full.loaded.end());
    for (auto& e : full.errors)
      if (std::find(report.errors.begin(), report.errors.end(), e) == report.errors.end()) report.errors.push_back(e);
    return report;
  }
  if (!deferred->files.empty()) {
    log().debug("plugin index {}: {} plugin(s) load when a pipeline uses them", index_path, deferred->files.size());
    registry.set_resolver([deferred](const std::string* type) {
      if (type) {
        auto it = deferred->type_file.find(*type);
        if (it != deferred->type_file.end() &&
            std::find(deferred->files.begin(), deferred->files.end(), it->second) != deferred->files.end()) {
          deferred->load(it->second);
          return;
        }
        if (it != deferred->type_file.end()) return;  // its file was loaded (or rejected) already
      }
      deferred->load_all();  // a type no index entry names, or every type: load the rest
      deferred->registry->set_resolver(nullptr);
    });
  }
  return report;
}

}  // namespace gf
