// Copyright 2026 airpath developers. Apache-2.0.
#include "airpath_core/clock.hpp"

#include <cmath>

#include "airpath_core/error.hpp"

namespace airpath::core {

Clock::Clock(double rate, int64_t epoch_ns)
: rate_(rate), steady_epoch_(std::chrono::steady_clock::now()) {
  if (!(rate > 0.0) || !std::isfinite(rate)) {
    throw ConfigError("clock rate must be a finite number > 0 (got " + std::to_string(rate) + ")");
  }
  const int64_t wall_now_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                                std::chrono::system_clock::now().time_since_epoch()).count();
  epoch_ns_ = epoch_ns >= 0 ? epoch_ns : wall_now_ns;
  // The steady-clock instant at which the wall clock read the epoch.
  steady_epoch_ -= std::chrono::nanoseconds(wall_now_ns - epoch_ns_);
}

int64_t Clock::at_steady(std::chrono::steady_clock::time_point steady) const noexcept {
  const auto real = std::chrono::duration_cast<std::chrono::nanoseconds>(steady - steady_epoch_);
  if (rate_ == 1.0) {
    return epoch_ns_ + real.count();
  }
  return epoch_ns_ + static_cast<int64_t>(std::llround(static_cast<double>(real.count()) * rate_));
}

int64_t Clock::now_ns() const noexcept { return at_steady(std::chrono::steady_clock::now()); }

int64_t Clock::real_ns_until(int64_t clock_ns) const noexcept {
  const int64_t delta = clock_ns - now_ns();
  if (rate_ == 1.0) {
    return delta;
  }
  // Round up so a waiter never wakes before the deadline and spins.
  return static_cast<int64_t>(std::ceil(static_cast<double>(delta) / rate_));
}

}  // namespace airpath::core
