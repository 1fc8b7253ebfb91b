// Copyright 2026 airpath developers. Apache-2.0.
#include "airpath_core/log.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>

#include <cstdlib>

namespace airpath::core {

std::shared_ptr<spdlog::logger> make_logger(const std::string& name) {
  static const auto sink = std::make_shared<spdlog::sinks::stderr_color_sink_mt>();
  auto logger = std::make_shared<spdlog::logger>(name, sink);
  logger->set_pattern("[%H:%M:%S.%e] [%^%l%$] [%n] %v");
  const char* level = std::getenv("AIRPATH_LOG_LEVEL");
  logger->set_level(level != nullptr ? spdlog::level::from_str(level) : spdlog::level::info);
  return logger;
}

}  // namespace airpath::core
