#include "gf/log.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>

namespace gf {

spdlog::logger& log() {
  static std::shared_ptr<spdlog::logger> logger = [] {
    auto l = spdlog::stderr_color_mt("gestureflow");
    l->set_pattern("[%H:%M:%S.%e] [%^%l%$] %v");
    l->set_level(spdlog::level::info);
    return l;
  }();
  return *logger;
}

bool set_log_level(const std::string& level) {
  static const char* names[] = {"trace", "debug", "info", "warn", "error", "critical", "off"};
  for (int i = 0; i < 7; ++i)
    if (level == names[i]) {
      log().set_level(static_cast<spdlog::level::level_enum>(i));
      return true;
    }
  return false;
}

}  // namespace gf
