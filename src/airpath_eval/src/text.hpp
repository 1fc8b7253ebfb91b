// Copyright 2026 airpath developers. Apache-2.0.
// Number formatting shared by the log line and the plot title (private to airpath_eval_core).
#ifndef AIRPATH_EVAL__TEXT_HPP_
#define AIRPATH_EVAL__TEXT_HPP_

#include <array>
#include <cstdio>
#include <string>

namespace airpath::eval::internal {

/// 'v' with 'decimals' digits after the point ("%.*f").
inline std::string fixed(double v, int decimals) {
  std::array<char, 48> buf{};
  std::snprintf(buf.data(), buf.size(), "%.*f", decimals, v);
  return buf.data();
}

}  // namespace airpath::eval::internal

#endif  // AIRPATH_EVAL__TEXT_HPP_
