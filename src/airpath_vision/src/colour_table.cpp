// Copyright 2026 airpath developers. Apache-2.0.
#include "airpath_vision/colour_table.hpp"

#include <opencv2/imgproc.hpp>

#include <charconv>
#include <stdexcept>

namespace airpath::vision {
namespace {

int parse_int(std::string_view text, std::string_view whole) {
  int value = 0;
  const auto* end = text.data() + text.size();
  const auto res = std::from_chars(text.data(), end, value);
  if (text.empty() || res.ec != std::errc() || res.ptr != end) {
    throw std::invalid_argument("HSV range '" + std::string(whole) + "': '" + std::string(text) +
                                "' is not an integer (expected H_LO,S_LO,V_LO:H_HI,S_HI,V_HI)");
  }
  return value;
}

std::array<int, 3> parse_triple(std::string_view text, std::string_view whole) {
  std::array<int, 3> out{};
  size_t start = 0;
  for (size_t i = 0; i < 3; ++i) {
    const size_t comma = text.find(',', start);
    if ((i < 2) != (comma != std::string_view::npos)) {
      throw std::invalid_argument("HSV range '" + std::string(whole) +
                                  "': each bound needs exactly 3 values H,S,V "
                                  "(expected H_LO,S_LO,V_LO:H_HI,S_HI,V_HI)");
    }
    out[i] = parse_int(text.substr(start, comma == std::string_view::npos ? text.npos
                                                                           : comma - start),
                       whole);
    start = comma + 1;
  }
  return out;
}

}  // namespace

void HsvRange::validate() const {
  static constexpr std::array<const char*, 3> kNames{"H", "S", "V"};
  static constexpr std::array<int, 3> kMax{179, 255, 255};
  for (size_t i = 0; i < 3; ++i) {
    for (const int v : {lo[i], hi[i]}) {
      if (v < 0 || v > kMax[i]) {
        throw std::invalid_argument("HSV range " + to_string() + ": " + kNames[i] + " bound " +
                                    std::to_string(v) + " is outside [0, " +
                                    std::to_string(kMax[i]) + "] (OpenCV 8-bit HSV)");
      }
    }
  }
  for (size_t i = 1; i < 3; ++i) {
    if (lo[i] > hi[i]) {
      throw std::invalid_argument("HSV range " + to_string() + ": " + kNames[i] + " low " +
                                  std::to_string(lo[i]) + " is above high " +
                                  std::to_string(hi[i]) +
                                  " (only the hue may wrap, for red: H_LO > H_HI)");
    }
  }
}

std::string HsvRange::to_string() const {
  return std::to_string(lo[0]) + "," + std::to_string(lo[1]) + "," + std::to_string(lo[2]) + ":" +
         std::to_string(hi[0]) + "," + std::to_string(hi[1]) + "," + std::to_string(hi[2]);
}

HsvRange parse_hsv_range(std::string_view text) {
  const size_t colon = text.find(':');
  if (colon == std::string_view::npos || text.find(':', colon + 1) != std::string_view::npos) {
    throw std::invalid_argument("HSV range '" + std::string(text) +
                                "': expected H_LO,S_LO,V_LO:H_HI,S_HI,V_HI, e.g. 45,100,70:75,255,255");
  }
  HsvRange r;
  r.lo = parse_triple(text.substr(0, colon), text);
  r.hi = parse_triple(text.substr(colon + 1), text);
  r.validate();
  return r;
}

ColourTable::ColourTable(const HsvRange& range) : range_(range), cells_(32768, kAllOut) {
  range_.validate();
  // One 256x256 image per blue value: row = G, column = R.
  cv::Mat bgr(256, 256, CV_8UC3);
  for (int g = 0; g < 256; ++g) {
    auto* row = bgr.ptr<uint8_t>(g);
    for (int r = 0; r < 256; ++r) {
      row[3 * r + 1] = static_cast<uint8_t>(g);
      row[3 * r + 2] = static_cast<uint8_t>(r);
    }
  }
  std::vector<uint64_t> bits(32768 * 8, 0);  // every cell's 512-bit mask, compressed below
  cv::Mat hsv;
  for (int b = 0; b < 256; ++b) {
    for (int g = 0; g < 256; ++g) {
      auto* row = bgr.ptr<uint8_t>(g);
      for (int r = 0; r < 256; ++r) {
        row[3 * r] = static_cast<uint8_t>(b);
      }
    }
    cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
    for (int g = 0; g < 256; ++g) {
      const auto* row = hsv.ptr<uint8_t>(g);
      for (int r = 0; r < 256; ++r) {
        if (range_.contains_hsv(row[3 * r], row[3 * r + 1], row[3 * r + 2])) {
          const uint32_t cell = (static_cast<uint32_t>(b >> 3) << 10) |
                                (static_cast<uint32_t>(g >> 3) << 5) | static_cast<uint32_t>(r >> 3);
          bits[cell * 8 + (b & 7)] |= uint64_t{1} << (((g & 7) << 3) | (r & 7));
        }
      }
    }
  }
  for (uint32_t cell = 0; cell < 32768; ++cell) {
    const uint64_t* w = &bits[cell * 8];
    bool none = true;
    bool all = true;
    for (int i = 0; i < 8; ++i) {
      none = none && w[i] == 0;
      all = all && w[i] == ~uint64_t{0};
    }
    if (none) {
      cells_[cell] = kAllOut;
    } else if (all) {
      cells_[cell] = kAllIn;
    } else {
      cells_[cell] = static_cast<uint16_t>(kFirstMixed + mixed_.size() / 8);
      mixed_.insert(mixed_.end(), w, w + 8);
    }
  }
}

}  // namespace airpath::vision
