// Copyright 2026 airpath developers. Apache-2.0.
// libFuzzer target: the points CSV reader (airpath detect --out, the replayed gestures) on any
// bytes. A bad file must end in CsvError ("SOURCE:LINE: ..."), never in another exception, a
// crash or UB.
#include <cstdint>
#include <sstream>
#include <string>

#include "airpath_planning/point_csv.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  try {
    (void)airpath::planning::read_points_csv(in, "fuzz.csv");
  } catch (const airpath::planning::CsvError&) {
    // the expected outcome for a malformed file
  }
  return 0;
}
