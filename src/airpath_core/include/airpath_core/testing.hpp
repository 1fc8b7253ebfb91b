// Copyright 2026 airpath developers. Apache-2.0.
#ifndef AIRPATH_CORE__TESTING_HPP_
#define AIRPATH_CORE__TESTING_HPP_

#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <atomic>
#include <memory>
#include <string>
#include <thread>

#include "airpath_core/component_index.hpp"
#include "airpath_core/error.hpp"
#include "airpath_core/host.hpp"

/// Helpers for the packages' tests and benchmarks: not used by the product itself.
namespace airpath::core::testing {

/// Whether this binary is built with a sanitizer (tools/test --sanitize; gcc defines
/// __SANITIZE_ADDRESS__ and __SANITIZE_THREAD__, clang answers __has_feature). Instrumented code
/// runs several times slower (ASan about 2x, TSan 5-15x: the clang and gcc sanitizer manuals), and
/// on 2 cores the processes of a system test then miss real-time deadlines the product meets. A
/// test that asserts a real-time number (tracking accuracy, every frame at 360 Hz, a steady
/// command stream) widens that one bound when kSanitized; the normal suite holds the product's
/// numbers, the sanitizer suites hold memory, undefined-behaviour and race freedom.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
inline constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
inline constexpr bool kSanitized = true;
#else
inline constexpr bool kSanitized = false;
#endif
#else
inline constexpr bool kSanitized = false;
#endif

/// A DDS domain for one test binary, 30..179 by process id, clear of the deploys' 42..46 only by
/// chance: each binary's tests run one at a time (ctest without -j).
inline dds_domainid_t test_domain() { return static_cast<dds_domainid_t>(30 + getpid() % 150); }

/// The ConfigError message of validating 'yaml' as parameters of component 'type', or
/// "(no error)".
inline std::string validate_error(const std::string& type, const std::string& yaml) {
  try {
    ComponentIndex().load(type).validate(YAML::Load(yaml));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

/// A host running one instance 'name' of component 'type' on a thread, on test_domain(),
/// until destroyed (or 60 s).
class OneComponentHost {
 public:
  OneComponentHost(const std::string& name, const std::string& type, const std::string& params) {
    ProcessSpec spec;
    spec.name = name + "_test";
    spec.domain_id = test_domain();
    spec.instances.push_back({name, type, YAML::Load(params), {}, {}, 1});
    host_ = std::make_unique<Host>(spec, ComponentIndex());
    thread_ = std::thread([this] { exit_code_ = host_->run(60.0); });
  }
  OneComponentHost(const OneComponentHost&) = delete;
  OneComponentHost& operator=(const OneComponentHost&) = delete;
  ~OneComponentHost() {
    host_->stop(0);
    thread_.join();
  }
  /// The host's exit code once it has stopped (-1 while it runs).
  int exit_code() const { return exit_code_; }

 private:
  std::unique_ptr<Host> host_;
  std::thread thread_;
  std::atomic<int> exit_code_{-1};
};

}  // namespace airpath::core::testing

#endif  // AIRPATH_CORE__TESTING_HPP_
