// Copyright 2026 airpath developers. Apache-2.0.
#ifndef AIRPATH_CORE__ENTITY_HPP_
#define AIRPATH_CORE__ENTITY_HPP_

#include <dds/dds.h>

#include <mutex>
#include <string>
#include <utility>

#include "airpath_core/error.hpp"

namespace airpath::core {

/// Owns one Cyclone entity handle and deletes it (with its children) on destruction.
///
/// Move-only. A default-constructed Entity owns nothing.
class Entity {
 public:
  Entity() = default;
  /// Takes ownership of the handle returned by 'call'; throws DdsError if it is an error code.
  Entity(dds_entity_t handle, const char* call) : handle_(check(handle, call)) {}
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;
  Entity(Entity&& other) noexcept : handle_(std::exchange(other.handle_, 0)) {}
  Entity& operator=(Entity&& other) noexcept {
    if (this != &other) {
      reset();
      handle_ = std::exchange(other.handle_, 0);
    }
    return *this;
  }
  ~Entity() { reset(); }

  /// The raw handle (0 when empty), still owned by this object.
  dds_entity_t get() const noexcept { return handle_; }
  explicit operator bool() const noexcept { return handle_ > 0; }

  /// Deletes the entity now. Never throws: deletion errors at teardown cannot be acted on.
  void reset() noexcept {
    if (handle_ > 0) {
      (void)dds_delete(handle_);
    }
    handle_ = 0;
  }

 private:
  dds_entity_t handle_ = 0;
};

/// The DDS Security files of one participant, as paths: OMG DDS Security 1.1 builtin plugins
/// (PKI-DH authentication, permissions access control, AES-GCM-GMAC crypto), which Cyclone
/// loads by name (dds_security_auth, _ac, _crypto; in Debian's libddsc0debian).
struct SecurityFiles {
  std::string identity_ca;           ///< CA certificate that signed the identities (PEM)
  std::string identity_certificate;  ///< this participant's certificate (PEM)
  std::string private_key;           ///< its private key (PEM, not password protected)
  std::string permissions_ca;        ///< CA certificate that signed the two documents (PEM)
  std::string governance;            ///< signed governance document (S/MIME)
  std::string permissions;           ///< signed permissions of this identity (S/MIME)
};

/// Collects Cyclone's log messages (fatal, error, warning, info) instead of letting Cyclone print
/// them, from construction to destruction; then prints what it collected to stderr unless
/// discard() was called. DDS Security's plugins say why they refuse something only in that log:
/// the host turns the reason into its own one-line error. Cyclone's log sink is process-wide:
/// only one capture may exist at a time.
class CycloneLogCapture {
 public:
  CycloneLogCapture();
  CycloneLogCapture(const CycloneLogCapture&) = delete;
  CycloneLogCapture& operator=(const CycloneLogCapture&) = delete;
  ~CycloneLogCapture();
  /// The messages so far on one line ("; " between messages and their lines).
  std::string text() const;
  /// Forgets the messages so far and drops those that follow: text() stays empty and nothing is
  /// printed at the end.
  void discard();

 private:
  static void collect(void* self, const dds_log_data_t* data);
  mutable std::mutex mutex_;  ///< Cyclone's threads may log concurrently
  std::string text_;
  std::string printed_;       ///< the messages as Cyclone would have printed them
};

/// A domain participant.
class Participant {
 public:
  /// Creates a participant on 'domain_id' (DDS_DOMAIN_DEFAULT: from the Cyclone config).
  explicit Participant(dds_domainid_t domain_id = DDS_DOMAIN_DEFAULT);
  /// Creates a participant that authenticates and encrypts with 'security' (none if null).
  /// Throws SecurityError if Cyclone's security plugins refuse the files.
  Participant(dds_domainid_t domain_id, const SecurityFiles* security);
  dds_entity_t get() const noexcept { return entity_.get(); }
  /// The domain id actually used.
  dds_domainid_t domain_id() const;

 private:
  Entity entity_;
};

/// A guard condition: a flag another thread sets to wake a waitset.
class GuardCondition {
 public:
  explicit GuardCondition(const Participant& participant);
  dds_entity_t get() const noexcept { return entity_.get(); }
  /// Sets ('triggered' true) or clears the condition.
  void set(bool triggered);
  /// Reads and clears the condition; returns whether it was set.
  bool take();

 private:
  Entity entity_;
};

/// A waitset; entities are attached with an opaque argument that dds_waitset_wait returns.
class WaitSet {
 public:
  explicit WaitSet(const Participant& participant);
  dds_entity_t get() const noexcept { return entity_.get(); }
  void attach(dds_entity_t entity, dds_attach_t arg);
  void detach(dds_entity_t entity);
  /// Blocks until an attached entity triggers or 'timeout' passes; fills 'triggered' and returns
  /// how many were written (0 on time-out).
  size_t wait(dds_attach_t* triggered, size_t capacity, dds_duration_t timeout);

 private:
  Entity entity_;
};

/// Returns the Cyclone return-code text for 'rc' (negative or positive).
std::string retcode_text(dds_return_t rc);

}  // namespace airpath::core

#endif  // AIRPATH_CORE__ENTITY_HPP_
