// A plugin built against another C++ standard library, string ABI and OpenCV (and another compiler and core).
#include "gf/plugin.hpp"
static int reg(gf_registrar*, char*, std::size_t) { return 0; }
extern "C" __attribute__((visibility("default"))) const gf_plugin_descriptor* gf_plugin_entry(void) {
  static const gf_plugin_descriptor d = {GF_PLUGIN_ABI_VERSION, sizeof(gf_plugin_descriptor), "wrong_build", "1",
                                         "stdlib-libc++ cxx11abi-0 opencv-3.2.0 compiler-clang-7 core-0.0.1", &reg};
  return &d;
}
