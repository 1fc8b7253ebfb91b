// Copyright 2026 airpath developers. Apache-2.0.
#ifndef AIRPATH_CORE__LOG_HPP_
#define AIRPATH_CORE__LOG_HPP_

#include <spdlog/spdlog.h>

#include <memory>
#include <string>

namespace airpath::core {

/// A logger named 'name' writing to stderr through the process's one shared sink.
///
/// Level from AIRPATH_LOG_LEVEL (trace, debug, info, warn, error; default info).
std::shared_ptr<spdlog::logger> make_logger(const std::string& name);

}  // namespace airpath::core

#endif  // AIRPATH_CORE__LOG_HPP_
