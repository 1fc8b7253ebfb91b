// Copyright 2026 airpath developers. Apache-2.0.
#include "binary_image.hpp"

#include <algorithm>
#include <stdexcept>

namespace airpath::vision::internal {
namespace {

// dst(x, y) = op over the kernel's offsets (dx, dy) of src(x + dx, y + dy), samples outside
// the image replaced by 'outside': OpenCV's erode/dilate with a constant border (same
// offsets for both; see cv::erode and cv::dilate).
template <class Op>
void morph(const cv::Mat& src, const RowRuns& k, uint8_t outside, Op op,
           std::vector<cv::Mat>& scratch, cv::Mat& dst) {
  const int w = src.cols;
  const int h = src.rows;
  const int rx = k.radius_x;
  // Distinct runs: an ellipse has only a few different row widths.
  std::vector<std::pair<int, int>> distinct;
  std::vector<size_t> row_run(k.runs.size());
  for (size_t i = 0; i < k.runs.size(); ++i) {
    auto it = std::find(distinct.begin(), distinct.end(), k.runs[i]);
    if (it == distinct.end()) {
      distinct.push_back(k.runs[i]);
      it = distinct.end() - 1;
    }
    row_run[i] = static_cast<size_t>(it - distinct.begin());
  }
  scratch.resize(distinct.size() + 1);
  cv::Mat& padded = scratch.back();
  padded.create(1, w + 2 * rx, CV_8U);
  for (size_t r = 0; r < distinct.size(); ++r) {
    scratch[r].create(h, w, CV_8U);
  }
  uint8_t* pad = padded.ptr<uint8_t>(0);
  std::fill(pad, pad + rx, outside);
  std::fill(pad + rx + w, pad + 2 * rx + w, outside);
  // Horizontal pass per distinct run.
  for (int y = 0; y < h; ++y) {
    std::copy(src.ptr<uint8_t>(y), src.ptr<uint8_t>(y) + w, pad + rx);
    for (size_t r = 0; r < distinct.size(); ++r) {
      uint8_t* __restrict out = scratch[r].ptr<uint8_t>(y);
      const auto [first, last] = distinct[r];
      const uint8_t* base = pad + rx + first;
      std::copy(base, base + w, out);
      for (int dx = first + 1; dx <= last; ++dx) {
        const uint8_t* __restrict s = pad + rx + dx;
        for (int x = 0; x < w; ++x) {
          out[x] = op(out[x], s[x]);
        }
      }
    }
  }
  // Vertical pass: rows outside the image are 'outside', the identity of op.
  dst.create(h, w, CV_8U);
  for (int y = 0; y < h; ++y) {
    uint8_t* __restrict out = dst.ptr<uint8_t>(y);
    std::fill(out, out + w, outside);
    for (size_t i = 0; i < k.runs.size(); ++i) {
      const int yy = y + static_cast<int>(i) - k.radius_y;
      if (yy < 0 || yy >= h) {
        continue;
      }
      const uint8_t* __restrict s = scratch[row_run[i]].ptr<uint8_t>(yy);
      for (int x = 0; x < w; ++x) {
        out[x] = op(out[x], s[x]);
      }
    }
  }
}

}  // namespace

RowRuns row_runs(const cv::Mat& kernel) {
  if (kernel.type() != CV_8U || kernel.cols % 2 == 0 || kernel.rows % 2 == 0) {
    throw std::invalid_argument("structuring element must be CV_8U with odd sides");
  }
  RowRuns k;
  k.radius_x = kernel.cols / 2;
  k.radius_y = kernel.rows / 2;
  for (int y = 0; y < kernel.rows; ++y) {
    const uint8_t* row = kernel.ptr<uint8_t>(y);
    int first = -1;
    int last = -1;
    for (int x = 0; x < kernel.cols; ++x) {
      if (row[x] != 0) {
        if (first < 0) {
          first = x;
        } else if (last != x - 1) {
          throw std::invalid_argument("structuring element rows must be contiguous runs");
        }
        last = x;
      }
    }
    if (first < 0) {
      throw std::invalid_argument("structuring element has an empty row");
    }
    k.runs.emplace_back(first - k.radius_x, last - k.radius_x);
  }
  return k;
}

void open_binary(const cv::Mat& in, const RowRuns& kernel, std::vector<cv::Mat>& scratch,
                 cv::Mat& out) {
  CV_Assert(in.type() == CV_8U && !in.empty());
  auto min_op = [](uint8_t a, uint8_t b) { return std::min(a, b); };
  auto max_op = [](uint8_t a, uint8_t b) { return std::max(a, b); };
  cv::Mat eroded;
  morph(in, kernel, 255, min_op, scratch, eroded);
  morph(eroded, kernel, 0, max_op, scratch, out);
}

void find_blobs(const cv::Mat& mask, BlobScratch& scratch, std::vector<Blob>& blobs) {
  CV_Assert(mask.type() == CV_8U);
  // Runs of non-zero pixels per row, joined with union-find when they touch a run of the row
  // above (8-connected: the runs overlap once widened by one pixel). One pass, no per-pixel
  // neighbour checks.
  auto& runs = scratch.runs;
  auto& parent = scratch.parent;
  runs.clear();
  parent.clear();
  auto find = [&](int i) {
    while (parent[i] != i) {
      parent[i] = parent[parent[i]];
      i = parent[i];
    }
    return i;
  };
  size_t prev_begin = 0;
  size_t prev_end = 0;
  for (int y = 0; y < mask.rows; ++y) {
    const uint8_t* row = mask.ptr<uint8_t>(y);
    const size_t row_begin = runs.size();
    size_t p = prev_begin;
    for (int x = 0; x < mask.cols;) {
      if (row[x] == 0) {
        ++x;
        continue;
      }
      const int x0 = x;
      while (x < mask.cols && row[x] != 0) {
        ++x;
      }
      const int x1 = x - 1;
      const int id = static_cast<int>(runs.size());
      runs.push_back({y, x0, x1});
      parent.push_back(id);
      // Runs above that end before this one could touch are behind us for good.
      while (p < prev_end && runs[p].x1 + 1 < x0) {
        ++p;
      }
      for (size_t q = p; q < prev_end && runs[q].x0 <= x1 + 1; ++q) {
        const int a = find(id);
        const int b = find(static_cast<int>(q));
        if (a != b) {
          parent[std::max(a, b)] = std::min(a, b);  // the root is the set's first run
        }
      }
    }
    prev_begin = row_begin;
    prev_end = runs.size();
  }
  // The root of a set is its earliest run, i.e. its first pixel in raster order.
  blobs.clear();
  auto& slot = scratch.slot;
  slot.assign(runs.size(), -1);
  for (size_t i = 0; i < runs.size(); ++i) {
    const int r = find(static_cast<int>(i));
    if (slot[r] < 0) {
      slot[r] = static_cast<int>(blobs.size());
      blobs.push_back(Blob{0, 0.0, 0.0, cv::Rect(runs[i].x0, runs[i].y, 0, 0)});
    }
  }
  auto& x1s = scratch.extent;
  x1s.assign(blobs.size(), cv::Point(-1, -1));
  for (size_t i = 0; i < runs.size(); ++i) {
    const Run& run = runs[i];
    Blob& b = blobs[static_cast<size_t>(slot[find(static_cast<int>(i))])];
    const int len = run.x1 - run.x0 + 1;
    b.area += len;
    b.sum_x += 0.5 * len * (run.x0 + run.x1);
    b.sum_y += static_cast<double>(len) * run.y;
    cv::Point& far = x1s[static_cast<size_t>(&b - blobs.data())];
    b.box.x = std::min(b.box.x, run.x0);
    far.x = std::max(far.x, run.x1);
    far.y = std::max(far.y, run.y);
  }
  for (size_t i = 0; i < blobs.size(); ++i) {
    blobs[i].box.width = x1s[i].x - blobs[i].box.x + 1;
    blobs[i].box.height = x1s[i].y - blobs[i].box.y + 1;
  }
}

}  // namespace airpath::vision::internal
