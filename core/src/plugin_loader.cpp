#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <set>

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

std::string load_plugin_file(Registry& registry, const std::string& path, PluginReport& report) {
  std::error_code ec;
  std::string canon = fs::weakly_canonical(path, ec).string();
  if (canon.empty()) canon = path;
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

PluginReport load_plugins(Registry& registry, const std::vector<std::string>& dirs) {
  PluginReport report;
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
    for (auto& f : files) {
      std::string err = load_plugin_file(registry, f, report);
      if (!err.empty()) report.errors.push_back(err);
    }
  }
  return report;
}

}  // namespace gf
