// Copyright 2026 airpath developers. Apache-2.0.
// The DDS Security folder that tools/make_certs writes, and the checks that turn a bad file into
// one line naming it before Cyclone's plugins see it.
#ifndef AIRPATH_CLI__SECURITY_HPP_
#define AIRPATH_CLI__SECURITY_HPP_

#include <cstdint>
#include <string>

#include "airpath_core/entity.hpp"

namespace airpath::cli {

/// The files of identity 'name' in the secure folder 'dir' (tools/make_certs):
/// DIR/identity_ca.pem, DIR/permissions_ca.pem, DIR/governance.p7s, DIR/NAME/identity.pem,
/// DIR/NAME/key.pem and DIR/NAME/permissions.p7s.
core::SecurityFiles security_files(const std::string& dir, const std::string& name);

/// Checks 'files' of identity 'name' as Cyclone's builtin plugins will at 'now_s' (s since the
/// Unix epoch): every file is there and parses; the CA and the identity are within their
/// validity; the identity is signed by the CA and the key is its key; governance and
/// permissions carry a valid signature of the permissions CA; the permissions grant this
/// identity's subject and are within their validity. Throws DeployError naming the file at
/// fault, and how to fix it, on the first problem.
void check_security_files(const core::SecurityFiles& files, const std::string& dir,
                          const std::string& name, int64_t now_s);

}  // namespace airpath::cli

#endif  // AIRPATH_CLI__SECURITY_HPP_
