// A plugin that announces an ABI version this core does not speak.
#include "gf/plugin.hpp"
static int reg(gf_registrar*, char*, std::size_t) { return 0; }
extern "C" __attribute__((visibility("default"))) const gf_plugin_descriptor* gf_plugin_entry(void) {
  static const gf_plugin_descriptor d = {999u, sizeof(gf_plugin_descriptor), "wrong_abi", "1", GF_BUILD_ID, &reg};
  return &d;
}
