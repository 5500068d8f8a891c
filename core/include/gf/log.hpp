#pragma once
/// @file log.hpp
/// The one logger, shared by core, the host and every plugin.
#include <memory>
#include <string>

#include <spdlog/spdlog.h>

#include "gf/types.hpp"

namespace gf {
GF_API spdlog::logger& log();
/// trace, debug, info, warn, error, critical, off. Returns false for an unknown level.
GF_API bool set_log_level(const std::string& level);
/// Also writes every log line to `path` (appended; created with its folder). Returns an error sentence, or empty.
GF_API std::string add_log_file(const std::string& path);
/// The level SPDLOG_LEVEL asks for ("debug", or "gestureflow=debug" among comma-separated logger=level pairs);
/// empty when it is unset or names no level for this logger.
GF_API std::string env_log_level();
}  // namespace gf
