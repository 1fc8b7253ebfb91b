// Copyright 2026 airpath developers. Apache-2.0.
#ifndef AIRPATH_CORE__COMPONENT_HPP_
#define AIRPATH_CORE__COMPONENT_HPP_

#include <spdlog/spdlog.h>
#include <yaml-cpp/yaml.h>

#include <functional>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "airpath_core/clock.hpp"
#include "airpath_core/endpoint.hpp"
#include "airpath_core/executor.hpp"
#include "airpath_core/params.hpp"
#include "airpath_core/qos.hpp"

/// Version of the component binary interface; a library built against another one is refused.
#define AIRPATH_COMPONENT_ABI 1

namespace airpath::core {

/// How one component instance is placed in a process (from the deploy file).
struct InstanceSpec {
  std::string name;
  std::string type;
  YAML::Node params;                        ///< map, or null for all defaults
  std::map<std::string, std::string> remap; ///< topic as the component names it -> topic used
  std::map<std::string, YAML::Node> qos;    ///< topic as the component names it -> overrides
  int line = 0;                             ///< line of the instance in the deploy file
};

/// A periodic callback on the component's strand; stops when destroyed.
class Timer {
 public:
  Timer(Executor& exec, Strand& strand, int64_t period_ns, std::function<void()> callback)
  : exec_(exec), registration_(exec.add_timer(strand, period_ns, std::move(callback))) {}
  /// Ticks skipped because a callback of this component overran.
  uint64_t overruns() const { return exec_.timer_overruns(registration_.id()); }

 private:
  Executor& exec_;
  Executor::Registration registration_;
};

/// What a component gets from its host: name, parameters, logger, clock, and factories for
/// readers, writers and timers, all bound to the component's own strand.
///
/// Topic names passed to the factories are the component's own; the deploy's `remap` turns
/// them into the names used on the bus, and its `qos` entries override the named profile.
class Context {
 public:
  Context(InstanceSpec spec, const Participant& participant, Executor& exec, Strand& strand,
          std::function<void(int)> request_shutdown);
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  const std::string& name() const noexcept { return spec_.name; }
  const std::string& type() const noexcept { return spec_.type; }
  spdlog::logger& log() const noexcept { return *logger_; }
  const Clock& clock() const noexcept { return exec_.clock(); }
  Executor& executor() const noexcept { return exec_; }
  Strand& strand() const noexcept { return strand_; }
  const Participant& participant() const noexcept { return participant_; }

  /// The component's parameters parsed into Config (see parse_params()). Throws ConfigError.
  template <class Config>
  Config params() const {
    return parse_params<Config>(spec_.params);
  }

  /// The bus name of the component's topic 'name' after remapping.
  std::string topic(std::string_view name);
  /// The QoS for the component's topic 'name': profile 'profile' plus the deploy's overrides.
  QosSpec qos(std::string_view name, std::string_view profile);

  /// A reader whose 'callback' runs on this component's strand for each valid sample.
  template <class T>
  std::unique_ptr<Reader<T>> create_reader(std::string_view topic_name, std::string_view profile,
                                           typename Reader<T>::Callback callback) {
    return std::make_unique<Reader<T>>(participant_, topic(topic_name), qos(topic_name, profile),
                                       exec_, strand_, std::move(callback));
  }
  /// A reader the component takes from itself (for instance keep-last 1 read on its timer).
  template <class T>
  std::unique_ptr<Reader<T>> create_reader(std::string_view topic_name, std::string_view profile) {
    return std::make_unique<Reader<T>>(participant_, topic(topic_name), qos(topic_name, profile));
  }
  /// A writer stamping samples with the host clock.
  template <class T>
  std::unique_ptr<Writer<T>> create_writer(std::string_view topic_name, std::string_view profile) {
    return std::make_unique<Writer<T>>(participant_, topic(topic_name), qos(topic_name, profile),
                                       &exec_.clock());
  }
  /// A timer calling 'callback' every 'period_s' seconds of clock time while active.
  std::unique_ptr<Timer> create_timer(double period_s, std::function<void()> callback);

  /// Asks the host to stop the process with 'exit_code' (e.g. a simulated run has finished).
  void request_shutdown(int exit_code = 0) const { request_shutdown_(exit_code); }

  /// Throws ConfigError if a remap or qos entry of the deploy named a topic the component never
  /// used (a typo would otherwise be silently ignored).
  void check_all_used() const;

 private:
  InstanceSpec spec_;
  const Participant& participant_;
  Executor& exec_;
  Strand& strand_;
  std::function<void(int)> request_shutdown_;
  std::shared_ptr<spdlog::logger> logger_;
  std::set<std::string> used_;
};

/// Base class of every component.
///
/// Lifecycle, driven by the host, in this order only:
/// - constructed: no DDS entities, nothing runs.
/// - configure(ctx): read parameters, create readers, writers and timers; throw ConfigError or
///   DeviceError on bad input. Callbacks are not delivered yet.
/// - activate(): callbacks start; timers start their phase now.
/// - deactivate(): called after callbacks have stopped (at shutdown, in reverse order) or by the
///   host after a callback threw; must leave hardware safe (e.g. command zero velocity).
/// - cleanup(): release what configure() created; the context dies after it.
/// Callbacks of one component never run concurrently, so components hold no locks.
class Component {
 public:
  Component() = default;
  Component(const Component&) = delete;
  Component& operator=(const Component&) = delete;
  virtual ~Component() = default;

  virtual void configure(Context& ctx) = 0;
  virtual void activate() {}
  virtual void deactivate() {}
  virtual void cleanup() {}
};

/// What a component library registers for one type.
struct ComponentFactory {
  int abi = AIRPATH_COMPONENT_ABI;
  std::string type;
  std::function<std::vector<ParamInfo>()> describe;
  /// Parses the parameters without creating anything; throws ConfigError.
  std::function<void(const YAML::Node&)> validate;
  std::function<std::unique_ptr<Component>()> create;
};

/// Factories registered by the libraries loaded into this process.
///
/// Libraries register at load time (static initialisers of AIRPATH_REGISTER_COMPONENT), as
/// class_loader does for rclcpp components.
class ComponentRegistry {
 public:
  static void add(ComponentFactory factory);
  /// The factory for 'type', or nullptr.
  static const ComponentFactory* find(std::string_view type);
  static std::vector<std::string> types();
};

namespace internal {
template <class C>
struct Registrar {
  explicit Registrar(const char* type) {
    ComponentRegistry::add(ComponentFactory{
      AIRPATH_COMPONENT_ABI, type, [] { return describe_params<typename C::Config>(); },
      [](const YAML::Node& p) { (void)parse_params<typename C::Config>(p); },
      [] { return std::make_unique<C>(); }});
  }
};
}  // namespace internal

}  // namespace airpath::core

#define AIRPATH_INTERNAL_CAT2(a, b) a##b
#define AIRPATH_INTERNAL_CAT(a, b) AIRPATH_INTERNAL_CAT2(a, b)

/// Registers component class 'Class' (with a nested 'Config' struct) under 'type_name'.
/// One line at the end of the component's .cpp, outside any namespace.
#define AIRPATH_REGISTER_COMPONENT(Class, type_name)                                        \
  extern "C" __attribute__((weak, visibility("default"))) int airpath_component_abi() {    \
    return AIRPATH_COMPONENT_ABI;                                                           \
  }                                                                                         \
  namespace {                                                                               \
  const ::airpath::core::internal::Registrar<Class> AIRPATH_INTERNAL_CAT(                  \
    airpath_registrar_, __LINE__){type_name};                                               \
  }

#endif  // AIRPATH_CORE__COMPONENT_HPP_
