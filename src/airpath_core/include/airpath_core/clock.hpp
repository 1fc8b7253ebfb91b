// Copyright 2026 airpath developers. Apache-2.0.
#ifndef AIRPATH_CORE__CLOCK_HPP_
#define AIRPATH_CORE__CLOCK_HPP_

#include <chrono>
#include <cstdint>

namespace airpath::core {

/// The time base of a host: wall-clock ns since the Unix epoch, optionally running 'rate'
/// times faster than real time from an epoch.
///
/// The clock reads 'epoch_ns' at wall time 'epoch_ns' and then advances 'rate' times faster
/// than the steady clock: now() = epoch_ns + rate * (steady_now - steady time of the epoch).
/// With rate 1 it is the system clock made monotonic, so stamps compare across hosts (with NTP).
/// Processes of one deploy get the same epoch from the supervisor, so their scaled clocks agree
/// whenever each started. Every timer, time stamp and source timestamp goes through one Clock.
class Clock {
 public:
  /// A clock at 'rate' x real time that read 'epoch_ns' at wall time 'epoch_ns'
  /// (epoch_ns < 0: now).
  explicit Clock(double rate = 1.0, int64_t epoch_ns = -1);

  /// Current time, ns.
  int64_t now_ns() const noexcept;
  /// Current time, s.
  double now_s() const noexcept { return static_cast<double>(now_ns()) * 1e-9; }
  /// Speed-up over real time.
  double rate() const noexcept { return rate_; }
  /// Real (steady-clock) duration, ns, until the clock reads 'clock_ns' (negative if past).
  int64_t real_ns_until(int64_t clock_ns) const noexcept;
  /// The clock reading at which the steady clock reads 'steady'.
  int64_t at_steady(std::chrono::steady_clock::time_point steady) const noexcept;

 private:
  double rate_;
  int64_t epoch_ns_;
  std::chrono::steady_clock::time_point steady_epoch_;
};

}  // namespace airpath::core

#endif  // AIRPATH_CORE__CLOCK_HPP_
