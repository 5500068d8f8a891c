#pragma once
/// @file plugin.hpp
/// The plugin ABI: each plugin .so exports exactly one C symbol, `gf_plugin_entry`, returning a plain
/// descriptor. The loader checks `abi_version`, `struct_size` and `build_id` before calling anything else.
///
///     static void register_nodes(gf::Registrar& r) { r.add<MyNode>(); r.add<OtherNode>(); }
///     GF_PLUGIN("my_plugin", "1.0.0", register_nodes)
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <exception>

#include "gf/registry.hpp"
#include "gf/version.hpp"

#define GF_PLUGIN_ABI_VERSION 7u  // 2: Plugin API 2 (NodeSpec gained trainer, source_uri, results_sink; PortType is an interned id); 3: RobotState gained z, phase, steps, fallen; 4: ParamSpec gained writes; 5: NodeSpec gained param_rules; 6: TrainContext gained stop; 7: TraceEntry gained cpu_us
#define GF_PLUGIN_ENTRY_SYMBOL "gf_plugin_entry"

extern "C" {
typedef struct gf_registrar gf_registrar;  // opaque: a gf::Registrar

typedef struct gf_plugin_descriptor {
  std::uint32_t abi_version;  // GF_PLUGIN_ABI_VERSION
  std::uint32_t struct_size;  // sizeof(gf_plugin_descriptor)
  const char* name;
  const char* version;
  const char* build_id;  // GF_BUILD_ID of the plugin's build
  // Registers the node types; returns 0, or non-zero with a message in err. Never throws.
  int (*register_nodes)(gf_registrar* registrar, char* err, std::size_t err_len);
} gf_plugin_descriptor;

typedef const gf_plugin_descriptor* (*gf_plugin_entry_fn)(void);
}

#define GF_PLUGIN(NAME, VERSION, REGISTER_FN)                                                   \
  static int gf_plugin_register_(gf_registrar* r, char* err, std::size_t n) {                   \
    try {                                                                                        \
      REGISTER_FN(*reinterpret_cast<gf::Registrar*>(r));                                         \
      return 0;                                                                                  \
    } catch (const std::exception& e) {                                                          \
      std::snprintf(err, n, "%s", e.what());                                                     \
    } catch (...) {                                                                              \
      std::snprintf(err, n, "unknown exception");                                                \
    }                                                                                            \
    return 1;                                                                                    \
  }                                                                                              \
  extern "C" __attribute__((visibility("default"))) const gf_plugin_descriptor* gf_plugin_entry( \
      void) {                                                                                    \
    static const gf_plugin_descriptor d = {GF_PLUGIN_ABI_VERSION, sizeof(gf_plugin_descriptor),  \
                                           NAME, VERSION, GF_BUILD_ID, &gf_plugin_register_};    \
    return &d;                                                                                   \
  }

namespace gf {

struct PluginInfo {
  std::string path, name, version;
  std::vector<std::string> types;
};

struct PluginReport {
  std::vector<std::string> searched;  ///< folders, in search order
  std::vector<PluginInfo> loaded;
  std::vector<std::string> errors;  ///< one sentence per rejected file
};

/// The plugin search path: GESTUREFLOW_PLUGIN_PATH (colon-separated) first, then `<exe_dir>/../lib/gestureflow/plugins`
/// (the build's plugin folder in a build tree, the installed one in an install).
GF_API std::vector<std::string> default_plugin_dirs(const std::string& exe_path);

/// Loads every `*.so` in `dirs` (sorted by name, non-recursive) into `registry`. A file is loaded at most once.
/// Plugins are never unloaded, so nothing they made can outlive their code.
GF_API PluginReport load_plugins(Registry& registry, const std::vector<std::string>& dirs);

/// Loads one file; returns an error sentence, or empty on success.
GF_API std::string load_plugin_file(Registry& registry, const std::string& path, PluginReport& report);

/// Where the plugin index lives: GESTUREFLOW_PLUGIN_INDEX (a file; `off` turns the index off), else
/// `$XDG_CACHE_HOME/gestureflow/plugin-index`, else `$HOME/.cache/gestureflow/plugin-index`; empty = off.
GF_API std::string default_plugin_index_path();

/// Loads only the plugins a pipeline uses. The index (a text file at `index_path`) records, for each plugin file,
/// its size, modification time and inode and the node types it registered, and the core's ABI version and build
/// id it was checked against (another core ignores the index). Every file of `dirs` that the index
/// does not know, or that changed since, is loaded now, exactly as load_plugins would (so a rejected file is
/// reported every time, and the index is rewritten with what loaded); a file the index knows is loaded the first
/// time one of its types is looked up (Registry::find), and every remaining one when a type is not in the index or
/// all types are listed (Registry::types). Where two files register the same type, everything is loaded in order
/// as load_plugins does, so the duplicate is reported as before. With an empty `index_path` it is load_plugins.
/// The report lists the files loaded now; later loads are logged (debug), their rejections as errors.
GF_API PluginReport load_plugins_lazily(Registry& registry, const std::vector<std::string>& dirs,
                                        const std::string& index_path);

}  // namespace gf
