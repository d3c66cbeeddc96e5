// Connected components of a binary grid mask with their moments, into
// preallocated buffers (cv::findContours / connectedComponents allocate on
// every call, which the per-frame path must not).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace tt::detection {

/// Moments of one 4-connected blob, in image pixel coordinates (grid cells
/// mapped back through origin and stride; each cell weighs stride^2 px).
struct Blob {
  double area_px = 0.0;
  double cx = 0.0, cy = 0.0;
  double cxx = 0.0, cxy = 0.0, cyy = 0.0;  // central second moments (px^2)
  int min_x = 0, min_y = 0, max_x = 0, max_y = 0;
  int cells = 0;
};

class BlobFinder {
 public:
  /// `max_cells` is the largest mask handled; `max_blobs` caps the output.
  BlobFinder(int max_cells, int max_blobs);

  /// Labels `mask` (cols x rows cells, consumed: set to 0 while labelling).
  /// Blobs with fewer than `min_cells` cells are skipped. Cell (i, j) is the
  /// pixel (origin_x + i * stride, origin_y + j * stride).
  std::span<const Blob> find(std::uint8_t* mask, int cols, int rows, int origin_x, int origin_y,
                             int stride, int min_cells) noexcept;

 private:
  std::vector<std::int32_t> stack_;
  std::vector<Blob> blobs_;
  int max_blobs_;
};

}  // namespace tt::detection
