// Copyright 2026 airpath developers. Apache-2.0.
#ifndef AIRPATH_CORE__EXECUTOR_HPP_
#define AIRPATH_CORE__EXECUTOR_HPP_

#include <dds/dds.h>

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <list>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <unordered_map>
#include <vector>

#include "airpath_core/clock.hpp"
#include "airpath_core/entity.hpp"

namespace airpath::core {

class Executor;

/// A mutually exclusive callback group: callbacks of one strand never run concurrently.
///
/// The host gives every component one strand, so component code needs no locks. A strand is
/// inactive until activated: its conditions are detached and its timers do not fire.
class Strand {
 public:
  Strand(const Strand&) = delete;
  Strand& operator=(const Strand&) = delete;
  /// Name for logs (the component instance name).
  const std::string& name() const noexcept { return name_; }

 private:
  friend class Executor;
  explicit Strand(std::string name) : name_(std::move(name)) {}
  std::string name_;
  bool active_ = false;
  bool scheduled_ = false;           // in the run queue or running
  std::thread::id running_on_{};     // thread running its callback, if any
  std::deque<uint64_t> queue_;       // ready source ids
  std::function<void(const std::exception&)> on_error_;
};

/// Waitset-driven executor: data-available conditions, status conditions and guard conditions
/// from Cyclone, and timers with absolute deadlines on a (possibly scaled) Clock.
///
/// With one thread, callbacks run on the thread that calls spin(). With N > 1 threads, the
/// spin() thread only waits and dispatches, N workers run callbacks, and each strand still runs
/// one callback at a time. No polling, no sleeps: the only blocking call is dds_waitset_wait
/// with the time to the next timer deadline.
class Executor {
 public:
  /// Removes its source from the executor when destroyed.
  class Registration {
   public:
    Registration() = default;
    Registration(Executor* exec, uint64_t id) : exec_(exec), id_(id) {}
    Registration(const Registration&) = delete;
    Registration& operator=(const Registration&) = delete;
    Registration(Registration&& o) noexcept : exec_(std::exchange(o.exec_, nullptr)), id_(o.id_) {}
    Registration& operator=(Registration&& o) noexcept {
      reset();
      exec_ = std::exchange(o.exec_, nullptr);
      id_ = o.id_;
      return *this;
    }
    ~Registration() { reset(); }
    void reset() noexcept;
    uint64_t id() const noexcept { return id_; }

   private:
    Executor* exec_ = nullptr;
    uint64_t id_ = 0;
  };

  /// An executor on 'participant' (waitsets need one as parent in Cyclone 0.10.2) using
  /// 'clock' for timers, with 'threads' >= 1 callback threads.
  Executor(const Participant& participant, const Clock& clock, size_t threads = 1);
  Executor(const Executor&) = delete;
  Executor& operator=(const Executor&) = delete;
  ~Executor();

  /// Creates a strand; it lives as long as the executor.
  Strand& create_strand(std::string name);
  /// Sets the handler called (on the strand) when one of its callbacks throws.
  void set_error_handler(Strand& strand, std::function<void(const std::exception&)> handler);
  /// Activates or deactivates 'strand'; deactivation waits until its running callback ends
  /// (unless called from that callback). Timers restart their phase on activation.
  /// Call it from outside callbacks or from the strand's own callbacks only: two strands
  /// deactivating each other from their callbacks would wait for each other.
  void set_active(Strand& strand, bool active);

  /// Calls 'on_ready' on 'strand' whenever the condition or entity 'entity' is triggered.
  /// The callback must clear the trigger (take the data, read the status).
  Registration add_condition(Strand& strand, dds_entity_t entity, std::function<void()> on_ready);
  /// Calls 'on_tick' on 'strand' every 'period_ns' of clock time, at absolute deadlines
  /// start + k * period; ticks that fall due while the previous one still runs are skipped
  /// and counted.
  Registration add_timer(Strand& strand, int64_t period_ns, std::function<void()> on_tick);
  /// Number of timer ticks skipped because the callback overran ('id' from add_timer).
  uint64_t timer_overruns(uint64_t id) const;

  /// Runs until stop(); returns after every worker has finished its callback. An executor spins
  /// once: after stop() (even one called before spin()), spin() returns at once.
  void spin();
  /// Makes spin() return; safe from any thread, including callbacks (not from signal handlers).
  void stop();
  bool stop_requested() const noexcept { return stop_.load(); }

  const Clock& clock() const noexcept { return clock_; }
  size_t threads() const noexcept { return threads_; }

 private:
  struct Source {
    Strand* strand = nullptr;
    std::function<void()> callback;
    dds_entity_t entity = 0;       // 0 for timers
    int64_t period_ns = 0;
    int64_t next_ns = 0;
    bool attached = false;
    bool queued = false;
    uint64_t overruns = 0;
  };

  void remove(uint64_t id) noexcept;
  void attach_locked(uint64_t id, Source& s);
  void detach_locked(Source& s);
  void wake();
  /// Hands a callback's exception to its strand's handler; stops the executor if there is none
  /// or the handler throws.
  void report_error(Strand& st, const std::exception& e) noexcept;
  void ready_locked(uint64_t id, Source& s, std::vector<uint64_t>& inline_run);
  void run_source(uint64_t id);
  /// Runs the callback of 's' on 'st' with the lock released; returns with it held.
  void invoke_locked(std::unique_lock<std::mutex>& lock, Strand& st, const Source& s);
  void worker_loop();
  void wait_idle_locked(std::unique_lock<std::mutex>& lock, Strand& strand);

  const Clock& clock_;
  const size_t threads_;
  WaitSet waitset_;
  GuardCondition wake_;
  mutable std::mutex mutex_;
  std::condition_variable work_cv_;   // workers: run queue not empty or stopping
  std::condition_variable idle_cv_;   // a strand finished a callback
  std::unordered_map<uint64_t, Source> sources_;
  std::vector<std::unique_ptr<Strand>> strands_;
  std::deque<Strand*> run_queue_;
  uint64_t next_id_ = 1;
  std::atomic<bool> stop_{false};
  bool workers_running_ = false;
};

}  // namespace airpath::core

#endif  // AIRPATH_CORE__EXECUTOR_HPP_
