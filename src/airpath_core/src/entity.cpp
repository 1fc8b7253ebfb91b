// Copyright 2026 airpath developers. Apache-2.0.
#include "airpath_core/entity.hpp"

#include <cstdio>
#include <cstdlib>
#include <memory>

namespace airpath::core {

std::string retcode_text(dds_return_t rc) { return dds_strretcode(rc < 0 ? -rc : rc); }

DdsError::DdsError(const char* call, dds_return_t rc)
: ComponentError(std::string(call) + " failed: " + retcode_text(rc)), code_(rc) {}

CycloneLogCapture::CycloneLogCapture() { dds_set_log_sink(&CycloneLogCapture::collect, this); }

CycloneLogCapture::~CycloneLogCapture() {
  dds_set_log_sink(nullptr, nullptr);  // synchronous: no thread calls collect() after this
  if (!printed_.empty()) {
    std::fputs(printed_.c_str(), stderr);
  }
}

void CycloneLogCapture::collect(void* self, const dds_log_data_t* data) {
  auto* capture = static_cast<CycloneLogCapture*>(self);
  // 'message' follows Cyclone's header (time stamp, domain, thread) of 'hdrsize' characters,
  // which Cyclone's default sink prints too.
  const std::string whole(data->message - data->hdrsize, data->hdrsize + data->size);
  std::string message(data->message, data->size);
  for (auto& c : message) {
    c = c == '\n' ? ' ' : c;
  }
  while (!message.empty() && message.back() == ' ') {
    message.pop_back();
  }
  std::lock_guard lock(capture->mutex_);
  capture->printed_ += whole;
  if (!message.empty()) {
    capture->text_ += (capture->text_.empty() ? "" : "; ") + message;
  }
}

std::string CycloneLogCapture::text() const {
  std::lock_guard lock(mutex_);
  return text_;
}

void CycloneLogCapture::discard() {
  // From here on Cyclone's messages go nowhere (synchronous, like in the destructor).
  dds_set_log_sink([](void*, const dds_log_data_t*) {}, nullptr);
  std::lock_guard lock(mutex_);
  text_.clear();
  printed_.clear();
}

Participant::Participant(dds_domainid_t domain_id) : Participant(domain_id, nullptr) {}

Participant::Participant(dds_domainid_t domain_id, const SecurityFiles* security) {
  if (security == nullptr) {
    entity_ = Entity(dds_create_participant(domain_id, nullptr, nullptr), "dds_create_participant");
    return;
  }
  const std::unique_ptr<dds_qos_t, decltype(&dds_delete_qos)> qos(dds_create_qos(),
                                                                   &dds_delete_qos);
  // Property names and plugin entry points: dds/security/dds_security_api_defs.h and the
  // defaults of Cyclone's <Security> configuration (ddsi_cfgelems.h).
  const std::pair<const char*, std::string> properties[] = {
    {"dds.sec.auth.library.path", "dds_security_auth"},
    {"dds.sec.auth.library.init", "init_authentication"},
    {"dds.sec.auth.library.finalize", "finalize_authentication"},
    {"dds.sec.access.library.path", "dds_security_ac"},
    {"dds.sec.access.library.init", "init_access_control"},
    {"dds.sec.access.library.finalize", "finalize_access_control"},
    {"dds.sec.crypto.library.path", "dds_security_crypto"},
    {"dds.sec.crypto.library.init", "init_crypto"},
    {"dds.sec.crypto.library.finalize", "finalize_crypto"},
    {"dds.sec.auth.identity_ca", "file:" + security->identity_ca},
    {"dds.sec.auth.identity_certificate", "file:" + security->identity_certificate},
    {"dds.sec.auth.private_key", "file:" + security->private_key},
    {"dds.sec.access.permissions_ca", "file:" + security->permissions_ca},
    {"dds.sec.access.governance", "file:" + security->governance},
    {"dds.sec.access.permissions", "file:" + security->permissions},
  };
  for (const auto& [name, value] : properties) {
    dds_qset_prop(qos.get(), name, value.c_str());
  }
  CycloneLogCapture log;
  const dds_entity_t handle = dds_create_participant(domain_id, qos.get(), nullptr);
  if (handle < 0) {
    // The plugins' reason (which check, sometimes which file) is only in Cyclone's log.
    const std::string reason = log.text();
    log.discard();
    throw SecurityError("DDS Security refused the participant of identity " +
                        security->identity_certificate + " (permissions " +
                        security->permissions + "): " +
                        (reason.empty() ? retcode_text(handle) : reason));
  }
  entity_ = Entity(handle, "dds_create_participant");
}

dds_domainid_t Participant::domain_id() const {
  dds_domainid_t id = 0;
  check(dds_get_domainid(entity_.get(), &id), "dds_get_domainid");
  return id;
}

GuardCondition::GuardCondition(const Participant& participant)
: entity_(dds_create_guardcondition(participant.get()), "dds_create_guardcondition") {}

void GuardCondition::set(bool triggered) {
  check(dds_set_guardcondition(entity_.get(), triggered), "dds_set_guardcondition");
}

bool GuardCondition::take() {
  bool was = false;
  check(dds_take_guardcondition(entity_.get(), &was), "dds_take_guardcondition");
  return was;
}

WaitSet::WaitSet(const Participant& participant)
: entity_(dds_create_waitset(participant.get()), "dds_create_waitset") {}

void WaitSet::attach(dds_entity_t entity, dds_attach_t arg) {
  check(dds_waitset_attach(entity_.get(), entity, arg), "dds_waitset_attach");
}

void WaitSet::detach(dds_entity_t entity) {
  check(dds_waitset_detach(entity_.get(), entity), "dds_waitset_detach");
}

size_t WaitSet::wait(dds_attach_t* triggered, size_t capacity, dds_duration_t timeout) {
  const dds_return_t n = check(
    dds_waitset_wait(entity_.get(), triggered, capacity, timeout), "dds_waitset_wait");
  return static_cast<size_t>(n) < capacity ? static_cast<size_t>(n) : capacity;
}

}  // namespace airpath::core
