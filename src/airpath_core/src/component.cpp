// Copyright 2026 airpath developers. Apache-2.0.
#include "airpath_core/component.hpp"

#include <cmath>
#include <mutex>

#include "airpath_core/log.hpp"

namespace airpath::core {
namespace {

struct Registry {
  std::mutex mutex;
  std::map<std::string, ComponentFactory, std::less<>> factories;
};

Registry& registry() {
  static Registry r;
  return r;
}

}  // namespace

void ComponentRegistry::add(ComponentFactory factory) {
  Registry& r = registry();
  std::lock_guard lock(r.mutex);
  const std::string type = factory.type;
  r.factories.insert_or_assign(type, std::move(factory));
}

const ComponentFactory* ComponentRegistry::find(std::string_view type) {
  Registry& r = registry();
  std::lock_guard lock(r.mutex);
  const auto it = r.factories.find(type);
  return it == r.factories.end() ? nullptr : &it->second;
}

std::vector<std::string> ComponentRegistry::types() {
  Registry& r = registry();
  std::lock_guard lock(r.mutex);
  std::vector<std::string> out;
  for (const auto& [type, f] : r.factories) {
    out.push_back(type);
  }
  return out;
}

Context::Context(InstanceSpec spec, const Participant& participant, Executor& exec,
                 Strand& strand, std::function<void(int)> request_shutdown)
: spec_(std::move(spec)), participant_(participant), exec_(exec), strand_(strand),
  request_shutdown_(std::move(request_shutdown)), logger_(make_logger(spec_.name)) {}

std::string Context::topic(std::string_view name) {
  const std::string key(name);
  used_.insert(key);
  const auto it = spec_.remap.find(key);
  return it == spec_.remap.end() ? key : it->second;
}

QosSpec Context::qos(std::string_view name, std::string_view profile) {
  const std::string key(name);
  used_.insert(key);
  QosSpec base = qos_profile(profile);
  const auto it = spec_.qos.find(key);
  if (it == spec_.qos.end()) {
    return base;
  }
  try {
    return apply_qos_overrides(base, it->second);
  } catch (const ConfigError& e) {
    throw ConfigError("instance '" + spec_.name + "', qos of '" + key + "': " + e.what(), e.line());
  }
}

std::unique_ptr<Timer> Context::create_timer(double period_s, std::function<void()> callback) {
  if (!(period_s > 0.0) || !std::isfinite(period_s)) {
    throw ConfigError("instance '" + spec_.name + "': timer period must be > 0 s");
  }
  return std::make_unique<Timer>(exec_, strand_, static_cast<int64_t>(std::llround(period_s * 1e9)),
                                 std::move(callback));
}

void Context::check_all_used() const {
  for (const auto& [from, to] : spec_.remap) {
    if (used_.count(from) == 0) {
      throw ConfigError("instance '" + spec_.name + "': remap of '" + from +
                        "' matches no topic of type " + spec_.type, spec_.line);
    }
  }
  for (const auto& [topic, node] : spec_.qos) {
    if (used_.count(topic) == 0) {
      throw ConfigError("instance '" + spec_.name + "': qos for '" + topic +
                        "' matches no topic of type " + spec_.type, line_of(node));
    }
  }
}

}  // namespace airpath::core
