// Copyright 2026 airpath developers. Apache-2.0.
// libFuzzer target: the deploy and params file loaders on any text. A bad file must end in
// DeployError (one "file:line: message" line for the user), never in another exception, a crash
// or UB.
#include <cstdint>
#include <string>

#include "airpath_cli/deploy.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)airpath::cli::parse_deploy(text, "fuzz.yaml");
  } catch (const airpath::cli::DeployError&) {
    // the expected outcome for most inputs
  }
  // The same text as a params file (`airpath run --params-file`).
  try {
    (void)airpath::cli::parse_params_file(text, "fuzz.yaml");
  } catch (const airpath::cli::DeployError&) {
  }
  // Any other exception escapes: libFuzzer reports it as a finding.
  return 0;
}
