// Copyright 2026 airpath developers. Apache-2.0.
#include "airpath_examples/listener.hpp"

namespace airpath::examples {

void Listener::configure(core::Context& ctx) {
  ctx_ = &ctx;
  config_ = ctx.params<Config>();
  reader_ = ctx.create_reader<msg::Chatter>(
    "chatter", "events", [this](const msg::Chatter& m, const dds_sample_info_t&) { on_chatter(m); });
}

void Listener::on_chatter(const msg::Chatter& m) {
  ++heard_;
  const double latency_ms = static_cast<double>(ctx_->clock().now_ns() - m.sent_ns) * 1e-6;
  ctx_->log().info("heard '{}' #{} ({:.3f} ms after it was sent)", m.text, m.seq, latency_ms);
  if (config_.expected_count != 0 && heard_ == config_.expected_count) {
    ctx_->log().info("heard all {} messages", heard_);
    ctx_->request_shutdown(0);
  }
}

void Listener::deactivate() { ctx_->log().info("heard {} message(s) in all", heard_); }

}  // namespace airpath::examples

AIRPATH_REGISTER_COMPONENT(airpath::examples::Listener, "airpath_examples::Listener")
