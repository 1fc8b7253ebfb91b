// Copyright 2026 airpath developers. Apache-2.0.
#include "airpath_core/entity.hpp"

#include <cstdlib>

namespace airpath::core {

std::string retcode_text(dds_return_t rc) { return dds_strretcode(rc < 0 ? -rc : rc); }

DdsError::DdsError(const char* call, dds_return_t rc)
: ComponentError(std::string(call) + " failed: " + retcode_text(rc)), code_(rc) {}

Participant::Participant(dds_domainid_t domain_id)
: entity_(dds_create_participant(domain_id, nullptr, nullptr), "dds_create_participant") {}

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
