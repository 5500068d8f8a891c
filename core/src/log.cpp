#include "gf/log.hpp"

#include <cstdlib>
#include <filesystem>
#include <sstream>

#include <spdlog/sinks/basic_file_sink.h>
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

std::string add_log_file(const std::string& path) {
  try {
    const std::filesystem::path p(path);
    if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path());
    auto sink = std::make_shared<spdlog::sinks::basic_file_sink_mt>(path, false);
    sink->set_pattern("[%Y-%m-%d %H:%M:%S.%e] [%l] %v");
    log().sinks().push_back(sink);
    return {};
  } catch (const std::exception& e) {
    return "cannot write the log file " + path + ": " + e.what();
  }
}

std::string env_log_level() {
  const char* v = std::getenv("SPDLOG_LEVEL");
  if (!v || !*v) return {};
  std::string plain;
  std::istringstream in(v);
  std::string item;
  while (std::getline(in, item, ',')) {
    const auto eq = item.find('=');
    if (eq == std::string::npos)
      plain = item;
    else if (item.substr(0, eq) == "gestureflow")
      return item.substr(eq + 1);
  }
  return plain;
}

}  // namespace gf
