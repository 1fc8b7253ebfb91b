// Copyright 2026 airpath developers. Apache-2.0.
// libFuzzer target: the Kobuki packet finder over any byte stream in any chunking. The first
// byte picks the chunk sizes; the rest is the stream. The packets found must not depend on the
// chunking (compared with the stream fed in one piece), and every payload goes through the
// feedback decoder.
#include <cstdint>
#include <cstdlib>
#include <span>
#include <vector>

#include "airpath_kobuki/protocol_core.hpp"

namespace kb = airpath::kobuki;

namespace {

std::vector<std::vector<uint8_t>> find_all(std::span<const uint8_t> stream, uint8_t chunking) {
  kb::PacketFinder finder;
  std::vector<std::vector<uint8_t>> found;
  kb::Feedback feedback;
  kb::ErrorCounts counts;
  size_t at = 0;
  size_t k = 0;
  while (at < stream.size()) {
    // Chunk sizes 1..16, varied by the chunking byte and the position (0: one piece).
    const size_t n = chunking == 0 ? stream.size()
                                   : 1 + ((chunking * 31u + k++ * 7u) ^ (at * 13u)) % 16u;
    const auto chunk = stream.subspan(at, std::min(n, stream.size() - at));
    finder.feed(chunk, [&](std::span<const uint8_t> payload) {
      found.emplace_back(payload.begin(), payload.end());
      (void)kb::decode_feedback(payload, feedback, counts);
    });
    at += chunk.size();
  }
  return found;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) {
    return 0;
  }
  const std::span<const uint8_t> stream(data + 1, size - 1);
  if (find_all(stream, data[0]) != find_all(stream, 0)) {
    std::abort();  // the packets found depend on how the bytes were split
  }
  return 0;
}
