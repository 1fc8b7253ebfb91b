// Copyright 2026 airpath developers. Apache-2.0.
#include <memory>

#include "airpath_core/component.hpp"

namespace airpath::bench {

/// The far end of airpath_bench_hop: writes every Chatter heard on `ping` back, unchanged, on
/// `pong` (both "command" QoS), from its reader callback.
class Pong : public core::Component {
 public:
  /// No parameters.
  struct Config {
    template <class A>
    void visit(A& /*a*/) {}
  };

  void configure(core::Context& ctx) override {
    writer_ = ctx.create_writer<msg::Chatter>("pong", "command");
    reader_ = ctx.create_reader<msg::Chatter>(
      "ping", "command",
      [this](const msg::Chatter& m, const dds_sample_info_t&) { writer_->write(m); });
  }

  void cleanup() override {
    reader_.reset();
    writer_.reset();
  }

 private:
  std::unique_ptr<core::Writer<msg::Chatter>> writer_;
  std::unique_ptr<core::Reader<msg::Chatter>> reader_;
};

}  // namespace airpath::bench

AIRPATH_REGISTER_COMPONENT(airpath::bench::Pong, "airpath_bench::Pong")
