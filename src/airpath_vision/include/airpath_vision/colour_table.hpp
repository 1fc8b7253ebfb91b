// Copyright 2026 airpath developers. Apache-2.0.
#ifndef AIRPATH_VISION__COLOUR_TABLE_HPP_
#define AIRPATH_VISION__COLOUR_TABLE_HPP_

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace airpath::vision {

/// A box in OpenCV's 8-bit HSV space, bounds inclusive: H in [0, 179] (degrees / 2), S and V
/// in [0, 255] (../shared/reference/control_spline_vision.md §3.1).
///
/// Red straddles H = 0, so lo[0] > hi[0] means the hue range wraps: H >= lo[0] or H <= hi[0].
struct HsvRange {
  std::array<int, 3> lo{0, 0, 0};
  std::array<int, 3> hi{179, 255, 255};

  /// True when the hue interval wraps through 0 (lo[0] > hi[0]).
  bool wraps() const noexcept { return lo[0] > hi[0]; }
  /// Whether the 8-bit HSV triple is inside the box.
  bool contains_hsv(int h, int s, int v) const noexcept {
    const bool hue = wraps() ? (h >= lo[0] || h <= hi[0]) : (h >= lo[0] && h <= hi[0]);
    return hue && s >= lo[1] && s <= hi[1] && v >= lo[2] && v <= hi[2];
  }
  /// Throws std::invalid_argument naming the first bound out of range.
  void validate() const;
  /// "H_LO,S_LO,V_LO:H_HI,S_HI,V_HI".
  std::string to_string() const;

  bool operator==(const HsvRange&) const = default;
};

/// Parses "H_LO,S_LO,V_LO:H_HI,S_HI,V_HI" (the `airpath detect --hsv` syntax) and validates it.
/// Throws std::invalid_argument saying what is wrong.
HsvRange parse_hsv_range(std::string_view text);

/// Exact membership of an HsvRange for every 8-bit BGR colour, at the cost of a table lookup.
///
/// A pixel is "in" exactly when cv::cvtColor(COLOR_BGR2HSV) followed by cv::inRange (two for a
/// wrapping hue) would say so: the table is built by running OpenCV's own conversion over all
/// 2^24 colours once. Two levels keep it cache-sized: the 32768 cells of 8x8x8 colours are
/// each all out, all in, or "mixed" with a 512-bit mask; only cells cut by the box surface are
/// mixed, so the table is tens of kB instead of 2 MB.
class ColourTable {
 public:
  /// Builds the table for 'range' (tens of ms: one cvtColor over 16.7 M colours).
  explicit ColourTable(const HsvRange& range);

  /// Whether the pixel at 'bgr' (3 bytes B, G, R) is inside the range.
  bool contains(const uint8_t* bgr) const noexcept {
    const uint32_t cell = (static_cast<uint32_t>(bgr[0] >> 3) << 10) |
                          (static_cast<uint32_t>(bgr[1] >> 3) << 5) | (bgr[2] >> 3);
    const uint16_t e = cells_[cell];
    if (e < kFirstMixed) {
      return e == kAllIn;
    }
    const uint64_t word = mixed_[(e - kFirstMixed) * 8u + (bgr[0] & 7u)];
    return ((word >> (((bgr[1] & 7u) << 3) | (bgr[2] & 7u))) & 1u) != 0;
  }

  const HsvRange& range() const noexcept { return range_; }
  /// Cells that need the second level (out of 32768).
  size_t mixed_cells() const noexcept { return mixed_.size() / 8; }

 private:
  static constexpr uint16_t kAllOut = 0;
  static constexpr uint16_t kAllIn = 1;
  static constexpr uint16_t kFirstMixed = 2;

  HsvRange range_;
  std::vector<uint16_t> cells_;  // 32768 entries: kAllOut, kAllIn or kFirstMixed + mixed index
  std::vector<uint64_t> mixed_;  // 8 words per mixed cell; word = B & 7, bit = (G & 7) * 8 + (R & 7)
};

}  // namespace airpath::vision

#endif  // AIRPATH_VISION__COLOUR_TABLE_HPP_
