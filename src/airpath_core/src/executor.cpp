// Copyright 2026 airpath developers. Apache-2.0.
#include "airpath_core/executor.hpp"

#include <algorithm>
#include <limits>

namespace airpath::core {
namespace {
constexpr dds_attach_t kWakeArg = 0;
}  // namespace

void Executor::Registration::reset() noexcept {
  if (exec_ != nullptr) {
    exec_->remove(id_);
    exec_ = nullptr;
  }
}

Executor::Executor(const Participant& participant, const Clock& clock, size_t threads)
: clock_(clock), threads_(std::max<size_t>(threads, 1)), waitset_(participant), wake_(participant) {
  waitset_.attach(wake_.get(), kWakeArg);
}

Executor::~Executor() {
  try {
    stop();
  } catch (const DdsError&) {
    // Nothing is waiting any more: a failed wake-up cannot be acted on at destruction.
  }
  std::lock_guard lock(mutex_);
  for (auto& [id, s] : sources_) {
    detach_locked(s);
  }
}

Strand& Executor::create_strand(std::string name) {
  std::lock_guard lock(mutex_);
  return *strands_.emplace_back(new Strand(std::move(name)));
}

void Executor::set_error_handler(Strand& strand, std::function<void(const std::exception&)> h) {
  std::lock_guard lock(mutex_);
  strand.on_error_ = std::move(h);
}

void Executor::set_active(Strand& strand, bool active) {
  std::unique_lock lock(mutex_);
  strand.active_ = active;
  const int64_t now = clock_.now_ns();
  for (auto& [id, s] : sources_) {
    if (s.strand != &strand) {
      continue;
    }
    if (s.entity == 0) {
      s.next_ns = now + s.period_ns;
    } else if (active && !s.attached && !s.queued) {
      attach_locked(id, s);
    } else if (!active) {
      detach_locked(s);
    }
  }
  if (!active) {
    wait_idle_locked(lock, strand);
  }
  lock.unlock();
  wake();
}

Executor::Registration Executor::add_condition(Strand& strand, dds_entity_t entity,
                                               std::function<void()> on_ready) {
  std::lock_guard lock(mutex_);
  const uint64_t id = next_id_++;
  Source& s = sources_[id];
  s.strand = &strand;
  s.callback = std::move(on_ready);
  s.entity = entity;
  if (strand.active_) {
    attach_locked(id, s);
  }
  return Registration(this, id);
}

Executor::Registration Executor::add_timer(Strand& strand, int64_t period_ns,
                                           std::function<void()> on_tick) {
  if (period_ns <= 0) {
    throw ConfigError("timer period must be > 0 (got " + std::to_string(period_ns) + " ns)");
  }
  uint64_t id = 0;
  {
    std::lock_guard lock(mutex_);
    id = next_id_++;
    Source& s = sources_[id];
    s.strand = &strand;
    s.callback = std::move(on_tick);
    s.period_ns = period_ns;
    s.next_ns = clock_.now_ns() + period_ns;
  }
  wake();
  return Registration(this, id);
}

uint64_t Executor::timer_overruns(uint64_t id) const {
  std::lock_guard lock(mutex_);
  const auto it = sources_.find(id);
  return it == sources_.end() ? 0 : it->second.overruns;
}

void Executor::remove(uint64_t id) noexcept {
  std::unique_lock lock(mutex_);
  auto it = sources_.find(id);
  if (it == sources_.end()) {
    return;
  }
  wait_idle_locked(lock, *it->second.strand);
  it = sources_.find(id);
  if (it != sources_.end()) {
    detach_locked(it->second);
    sources_.erase(it);
  }
}

void Executor::attach_locked(uint64_t id, Source& s) {
  waitset_.attach(s.entity, static_cast<dds_attach_t>(id));
  s.attached = true;
}

void Executor::detach_locked(Source& s) {
  if (s.attached) {
    // Fails only when the entity is already deleted, which also detached it.
    (void)dds_waitset_detach(waitset_.get(), s.entity);
    s.attached = false;
  }
}

void Executor::wake() {
  // Wakes the waiter so it recomputes the next timer deadline or sees stop().
  wake_.set(true);
}

void Executor::wait_idle_locked(std::unique_lock<std::mutex>& lock, Strand& strand) {
  const auto self = std::this_thread::get_id();
  idle_cv_.wait(lock, [&] {
    return strand.running_on_ == std::thread::id{} || strand.running_on_ == self;
  });
}

void Executor::ready_locked(uint64_t id, Source& s, std::vector<uint64_t>& inline_run) {
  if (threads_ == 1) {
    inline_run.push_back(id);
    return;
  }
  if (s.queued) {
    ++s.overruns;
    return;
  }
  // A level-triggered condition would wake the waiter again and again until a worker has
  // taken its data: detach it while queued, re-attach when the callback is done.
  detach_locked(s);
  s.queued = true;
  Strand& st = *s.strand;
  st.queue_.push_back(id);
  if (!st.scheduled_) {
    st.scheduled_ = true;
    run_queue_.push_back(&st);
    work_cv_.notify_one();
  }
}

void Executor::invoke_locked(std::unique_lock<std::mutex>& lock, Strand& st, const Source& s) {
  // Copied so the source may be removed (even by its own callback) while the callback runs.
  std::function<void()> callback = s.callback;
  st.running_on_ = std::this_thread::get_id();
  lock.unlock();
  try {
    callback();
  } catch (const std::exception& e) {
    report_error(st, e);
  } catch (...) {
    report_error(st, std::runtime_error("callback threw a non-standard exception"));
  }
  lock.lock();
  st.running_on_ = {};
}

void Executor::report_error(Strand& st, const std::exception& e) noexcept {
  if (!st.on_error_) {
    stop_.store(true);
    return;
  }
  try {
    st.on_error_(e);
  } catch (...) {
    // The handler itself failed: nothing on this strand can be trusted, stop everything.
    stop_.store(true);
  }
}

void Executor::run_source(uint64_t id) {
  std::unique_lock lock(mutex_);
  const auto it = sources_.find(id);
  if (it == sources_.end() || !it->second.strand->active_) {
    return;
  }
  invoke_locked(lock, *it->second.strand, it->second);
  idle_cv_.notify_all();
}

void Executor::worker_loop() {
  std::unique_lock lock(mutex_);
  for (;;) {
    work_cv_.wait(lock, [&] { return stop_.load() || !run_queue_.empty(); });
    if (stop_.load()) {
      return;
    }
    Strand& st = *run_queue_.front();
    run_queue_.pop_front();
    if (st.queue_.empty()) {
      st.scheduled_ = false;
      continue;
    }
    const uint64_t id = st.queue_.front();
    st.queue_.pop_front();
    auto it = sources_.find(id);
    if (it != sources_.end() && st.active_) {
      it->second.queued = false;
      invoke_locked(lock, st, it->second);
      it = sources_.find(id);
      if (it != sources_.end() && it->second.entity != 0 && st.active_ && !it->second.attached) {
        attach_locked(id, it->second);
        // Data that arrived while detached: queue it again ourselves rather than rely on the
        // waitset noticing a condition that was already triggered when attached.
        if (check(dds_triggered(it->second.entity), "dds_triggered") > 0) {
          std::vector<uint64_t> unused;
          ready_locked(id, it->second, unused);
        }
      }
    } else if (it != sources_.end()) {
      it->second.queued = false;
    }
    if (!st.queue_.empty()) {
      run_queue_.push_back(&st);
      work_cv_.notify_one();
    } else {
      st.scheduled_ = false;
    }
    idle_cv_.notify_all();
  }
}

void Executor::spin() {
  std::vector<std::thread> workers;
  std::vector<dds_attach_t> triggered(64);
  std::vector<uint64_t> inline_run;
  try {
    {
      std::lock_guard lock(mutex_);
      if (threads_ > 1 && !workers_running_) {
        workers_running_ = true;
        for (size_t i = 0; i < threads_; ++i) {
          workers.emplace_back([this] { worker_loop(); });
        }
      }
    }
    while (!stop_.load()) {
      int64_t next = std::numeric_limits<int64_t>::max();
      {
        std::lock_guard lock(mutex_);
        for (const auto& [id, s] : sources_) {
          if (s.entity == 0 && s.strand->active_) {
            next = std::min(next, s.next_ns);
          }
        }
      }
      dds_duration_t timeout = DDS_INFINITY;
      if (next != std::numeric_limits<int64_t>::max()) {
        timeout = std::max<int64_t>(0, clock_.real_ns_until(next));
      }
      const size_t n = waitset_.wait(triggered.data(), triggered.size(), timeout);
      inline_run.clear();
      {
        std::lock_guard lock(mutex_);
        for (size_t i = 0; i < n; ++i) {
          if (triggered[i] == kWakeArg) {
            wake_.take();
            continue;
          }
          const auto it = sources_.find(static_cast<uint64_t>(triggered[i]));
          if (it != sources_.end() && it->second.attached && it->second.strand->active_) {
            ready_locked(it->first, it->second, inline_run);
          }
        }
        const int64_t now = clock_.now_ns();
        for (auto& [id, s] : sources_) {
          if (s.entity != 0 || !s.strand->active_ || s.next_ns > now) {
            continue;
          }
          ready_locked(id, s, inline_run);
          // Absolute deadlines: the k-th tick is due at start + k * period, whatever the
          // callback's duration; ticks already missed are skipped and counted.
          s.next_ns += s.period_ns;
          if (s.next_ns <= now) {
            const int64_t missed = (now - s.next_ns) / s.period_ns + 1;
            s.overruns += static_cast<uint64_t>(missed);
            s.next_ns += missed * s.period_ns;
          }
        }
      }
      for (const uint64_t id : inline_run) {
        run_source(id);
      }
    }
  } catch (...) {
    stop();
    for (auto& w : workers) w.join();
    throw;
  }
  {
    std::lock_guard lock(mutex_);
    work_cv_.notify_all();
  }
  for (auto& w : workers) {
    w.join();
  }
  std::lock_guard lock(mutex_);
  workers_running_ = false;
}

void Executor::stop() {
  {
    std::lock_guard lock(mutex_);
    stop_.store(true);
    work_cv_.notify_all();
  }
  wake();
}

}  // namespace airpath::core
