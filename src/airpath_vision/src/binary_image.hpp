// Copyright 2026 airpath developers. Apache-2.0.
#ifndef AIRPATH_VISION__BINARY_IMAGE_HPP_
#define AIRPATH_VISION__BINARY_IMAGE_HPP_

#include <opencv2/core.hpp>

#include <utility>
#include <vector>

namespace airpath::vision::internal {

/// A structuring element whose rows are each one horizontal run (ellipses, rectangles,
/// crosses), as the column offsets [first, last] of every row relative to the centre.
struct RowRuns {
  int radius_x = 0;
  int radius_y = 0;
  std::vector<std::pair<int, int>> runs;  ///< one per kernel row, top to bottom
};

/// The runs of 'kernel' (CV_8U, odd size, anchor at the centre). Throws std::invalid_argument
/// if a row is empty or not contiguous.
RowRuns row_runs(const cv::Mat& kernel);

/// Binary opening (erode, then dilate) of the 0/255 image 'in' into 'out', equal pixel for
/// pixel to cv::morphologyEx(in, out, MORPH_OPEN, kernel) with its default constant border
/// (outside counts as 255 for the erosion and 0 for the dilation). Small images are the use:
/// this avoids OpenCV's per-call filter set-up. 'scratch' is reused between calls.
void open_binary(const cv::Mat& in, const RowRuns& kernel, std::vector<cv::Mat>& scratch,
                 cv::Mat& out);

/// One 8-connected group of non-zero pixels.
struct Blob {
  int area = 0;
  double sum_x = 0.0;  ///< sum of the pixels' x (column) coordinates
  double sum_y = 0.0;
  cv::Rect box;
};

/// A run of non-zero pixels in one row, [x0, x1].
struct Run {
  int y;
  int x0;
  int x1;
};

/// Buffers of find_blobs(), reused between calls.
struct BlobScratch {
  std::vector<Run> runs;
  std::vector<int> parent;
  std::vector<int> slot;
  std::vector<cv::Point> extent;
};

/// Every 8-connected blob of non-zero pixels of 'mask' (CV_8U), in raster order of their
/// first pixel, as cv::connectedComponentsWithStats numbers them.
void find_blobs(const cv::Mat& mask, BlobScratch& scratch, std::vector<Blob>& blobs);

}  // namespace airpath::vision::internal

#endif  // AIRPATH_VISION__BINARY_IMAGE_HPP_
