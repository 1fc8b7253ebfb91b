// Copyright 2026 airpath developers. Apache-2.0.
#include "airpath_examples/talker.hpp"

namespace airpath::examples {

void Talker::configure(core::Context& ctx) {
  ctx_ = &ctx;
  config_ = ctx.params<Config>();
  writer_ = ctx.create_writer<msg::Chatter>("chatter", "events");
  timer_ = ctx.create_timer(config_.period_s, [this] { tick(); });
}

void Talker::tick() {
  if (config_.count != 0 && seq_ >= config_.count) {
    return;
  }
  msg::Chatter m{};
  m.header.stamp_ns = ctx_->clock().now_ns();
  m.header.frame_id = const_cast<char*>("");
  m.seq = ++seq_;
  m.sent_ns = m.header.stamp_ns;
  m.text = const_cast<char*>(config_.text.c_str());
  writer_->write(m);
  ctx_->log().info("said '{}' #{}", config_.text, m.seq);
}

void Talker::cleanup() {
  timer_.reset();
  writer_.reset();
}

}  // namespace airpath::examples

AIRPATH_REGISTER_COMPONENT(airpath::examples::Talker, "airpath_examples::Talker")
