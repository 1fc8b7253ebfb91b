// Copyright 2026 airpath developers. Apache-2.0.
#include <gtest/gtest.h>

#include <random>

#include "airpath_kobuki/protocol_core.hpp"
#include "test_helpers.hpp"

using namespace airpath::kobuki;        // NOLINT
using namespace airpath::kobuki::test;  // NOLINT

namespace {

/// 'n' distinct feedback packets (stamps 20 ms apart, encoders counting).
std::vector<std::vector<uint8_t>> packets(size_t n) {
  std::vector<std::vector<uint8_t>> out;
  for (size_t i = 0; i < n; ++i) {
    out.push_back(encode_feedback(streamed_feedback(static_cast<uint16_t>(20 * i),
                                                    static_cast<uint16_t>(65500 + 7 * i),
                                                    static_cast<uint16_t>(3 * i))));
  }
  return out;
}

std::vector<uint8_t> concat(const std::vector<std::vector<uint8_t>>& parts) {
  std::vector<uint8_t> out;
  for (const auto& p : parts) out.insert(out.end(), p.begin(), p.end());
  return out;
}

/// Collects the payloads the finder reports, re-framed so they compare with the input.
struct Collector {
  PacketFinder finder;
  std::vector<std::vector<uint8_t>> found;
  void feed(std::span<const uint8_t> chunk) {
    finder.feed(chunk, [this](std::span<const uint8_t> payload) {
      found.push_back(frame_packet(payload));
    });
  }
};

}  // namespace

TEST(PacketFinder, finds_a_packet_fed_byte_by_byte_and_asks_only_for_missing_bytes) {
  const auto packet = encode_feedback(streamed_feedback(100, 1, 2));
  Collector c;
  for (size_t i = 0; i < packet.size(); ++i) {
    // Header and LEN come one byte at a time; then exactly the rest of the frame.
    const size_t expect = i < 3 ? 1 : packet.size() - i;
    EXPECT_EQ(c.finder.bytes_needed(), expect) << "at byte " << i;
    c.feed(std::span<const uint8_t>(&packet[i], 1));
  }
  ASSERT_EQ(c.found.size(), 1u);
  EXPECT_EQ(c.found[0], packet);
  EXPECT_EQ(c.finder.counts().errors(), 0u);
  EXPECT_EQ(c.finder.bytes_needed(), 1u);
}

TEST(PacketFinder, finds_every_packet_in_random_chunkings) {
  const auto sent = packets(20);
  const auto stream = concat(sent);
  std::mt19937 rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    Collector c;
    std::uniform_int_distribution<size_t> chunk(1, 300);
    for (size_t pos = 0; pos < stream.size();) {
      const size_t n = std::min(chunk(rng), stream.size() - pos);
      c.feed(std::span<const uint8_t>(stream.data() + pos, n));
      pos += n;
    }
    ASSERT_EQ(c.found, sent) << "trial " << trial;
    EXPECT_EQ(c.finder.counts().errors(), 0u);
    EXPECT_EQ(c.finder.counts().packets, 20u);
  }
}

TEST(PacketFinder, resynchronises_on_garbage_before_between_and_after_packets) {
  const auto sent = packets(10);
  std::mt19937 rng(11);
  // Garbage without 0xAA cannot start a header, so every byte of it must be discarded.
  std::uniform_int_distribution<int> byte(0, 0xA9);
  std::vector<uint8_t> stream;
  size_t garbage = 0;
  for (const auto& p : sent) {
    const size_t n = rng() % 40;
    for (size_t i = 0; i < n; ++i) stream.push_back(static_cast<uint8_t>(byte(rng)));
    garbage += n;
    stream.insert(stream.end(), p.begin(), p.end());
  }
  stream.insert(stream.end(), {0x12, 0x34, 0x55});
  garbage += 3;
  Collector c;
  c.feed(stream);
  EXPECT_EQ(c.found, sent);
  EXPECT_EQ(c.finder.counts().discarded_bytes, garbage);
  EXPECT_EQ(c.finder.counts().checksum_errors, 0u);
}

TEST(PacketFinder, drops_and_counts_a_corrupted_checksum_and_still_finds_the_next_packet) {
  auto sent = packets(3);
  auto broken = sent[1];
  broken.back() ^= 0x01;
  Collector c;
  c.feed(concat({sent[0], broken, sent[2]}));
  ASSERT_EQ(c.found.size(), 2u);
  EXPECT_EQ(c.found[0], sent[0]);
  EXPECT_EQ(c.found[1], sent[2]);
  EXPECT_EQ(c.finder.counts().checksum_errors, 1u);
  EXPECT_EQ(c.finder.counts().discarded_bytes, broken.size());
  // A flipped payload bit is caught the same way.
  auto flipped = sent[1];
  flipped[10] ^= 0x40;
  Collector d;
  d.feed(concat({flipped, sent[2]}));
  ASSERT_EQ(d.found.size(), 1u);
  EXPECT_EQ(d.found[0], sent[2]);
  EXPECT_EQ(d.finder.counts().checksum_errors, 1u);
}

TEST(PacketFinder, false_header_in_garbage_does_not_swallow_the_packet_behind_it) {
  // "AA 55 40" claims a 64-byte payload that covers the first real packet; its checksum fails,
  // and the search resumes right after the false header (kobuki_core would lose the packet).
  const auto sent = packets(2);
  const std::vector<uint8_t> false_header = {0xAA, 0x55, 0x40};
  Collector c;
  c.feed(concat({false_header, sent[0], sent[1]}));
  EXPECT_EQ(c.found, sent);
  EXPECT_EQ(c.finder.counts().checksum_errors, 1u);
  EXPECT_EQ(c.finder.counts().discarded_bytes, 3u);
}

TEST(PacketFinder, syncs_on_aa_aa_55_and_rejects_len_below_two) {
  const auto sent = packets(2);
  Collector c;
  // "AA AA 55 ...": the second AA starts the header. "AA 55 00": LEN 0 is no packet.
  std::vector<uint8_t> stream = {0xAA};
  stream.insert(stream.end(), sent[0].begin(), sent[0].end());
  stream.insert(stream.end(), {0xAA, 0x55, 0x00});
  stream.insert(stream.end(), sent[1].begin(), sent[1].end());
  c.feed(stream);
  EXPECT_EQ(c.found, sent);
  EXPECT_EQ(c.finder.counts().bad_length, 1u);
  // The lone AA, then AA 55 00 (AA dropped for the length, then 55 and 00).
  EXPECT_EQ(c.finder.counts().discarded_bytes, 4u);
}

TEST(PacketFinder, reports_a_packet_before_looking_at_the_bytes_behind_it) {
  const auto sent = packets(2);
  Collector c;
  c.feed(std::span<const uint8_t>(sent[0].data(), sent[0].size() - 1));
  EXPECT_TRUE(c.found.empty());
  EXPECT_EQ(c.finder.bytes_needed(), 1u);
  // The last byte of packet 0 and the first five of packet 1 in one chunk.
  std::vector<uint8_t> chunk = {sent[0].back()};
  chunk.insert(chunk.end(), sent[1].begin(), sent[1].begin() + 5);
  c.feed(chunk);
  ASSERT_EQ(c.found.size(), 1u);
  EXPECT_EQ(c.found[0], sent[0]);
  EXPECT_EQ(c.finder.bytes_needed(), sent[1].size() - 5);
  c.feed(std::span<const uint8_t>(sent[1].data() + 5, sent[1].size() - 5));
  EXPECT_EQ(c.found, sent);
}

// A device reader that asks for bytes_needed() never reads into the next packet, so a short
// read cannot make it swallow (and lose) the start of the next frame.
TEST(PacketFinder, pull_reader_asking_for_bytes_needed_never_reads_past_a_packet) {
  const auto sent = packets(5);
  const auto stream = concat(sent);
  PacketFinder finder;
  size_t pos = 0;
  std::vector<size_t> ends;
  std::mt19937 rng(3);
  while (pos < stream.size()) {
    // A short read returns between 1 and the requested number of bytes.
    const size_t ask = finder.bytes_needed();
    const size_t got = std::min<size_t>(1 + rng() % ask, stream.size() - pos);
    finder.feed(std::span<const uint8_t>(stream.data() + pos, got),
                [&](std::span<const uint8_t>) { ends.push_back(pos + got); });
    pos += got;
  }
  size_t expected_end = 0;
  ASSERT_EQ(ends.size(), sent.size());
  for (size_t i = 0; i < sent.size(); ++i) {
    expected_end += sent[i].size();
    EXPECT_EQ(ends[i], expected_end) << "packet " << i;
  }
}

TEST(PacketFinder, finds_nearly_all_packets_in_a_stream_with_ten_percent_random_garbage) {
  const auto sent = packets(1000);
  std::mt19937 rng(5);
  std::vector<uint8_t> stream;
  for (const auto& p : sent) {
    // About 9 random bytes (any value, 0xAA and 0x55 included) per 81-byte packet.
    const size_t n = rng() % 19;
    for (size_t i = 0; i < n; ++i) stream.push_back(static_cast<uint8_t>(rng()));
    stream.insert(stream.end(), p.begin(), p.end());
  }
  Collector c;
  c.feed(stream);
  size_t matched = 0;
  for (size_t i = 0, j = 0; i < c.found.size(); ++i) {
    while (j < sent.size() && sent[j] != c.found[i]) ++j;
    if (j < sent.size()) {
      ++matched;
      ++j;
    }
  }
  // A false header passes the 8-bit XOR once in 256 tries; losses stay well below 1 %.
  EXPECT_GE(matched, 990u);
  EXPECT_LE(c.found.size() - matched, 10u);
  EXPECT_GT(c.finder.counts().discarded_bytes, 0u);
}
