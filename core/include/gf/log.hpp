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
}  // namespace gf
