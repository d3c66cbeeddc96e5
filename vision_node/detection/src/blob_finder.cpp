#include "tt/detection/blob_finder.hpp"

#include <algorithm>

namespace tt::detection {

BlobFinder::BlobFinder(int max_cells, int max_blobs)
    : stack_(static_cast<std::size_t>(std::max(max_cells, 1))), max_blobs_(std::max(max_blobs, 1)) {
  blobs_.reserve(static_cast<std::size_t>(max_blobs_));
}

std::span<const Blob> BlobFinder::find(std::uint8_t* mask, int cols, int rows, int origin_x,
                                       int origin_y, int stride, int min_cells) noexcept {
  blobs_.clear();  // keeps capacity: no allocation below
  const int total = cols * rows;
  if (total > static_cast<int>(stack_.size()) || total <= 0) return {};
  const double cell_area = static_cast<double>(stride) * stride;
  for (int start = 0; start < total; ++start) {
    if (mask[start] == 0) continue;
    // Iterative flood fill; each cell is pushed once (cleared when pushed),
    // so the stack never exceeds the mask size.
    int top = 0;
    stack_[static_cast<std::size_t>(top++)] = start;
    mask[start] = 0;
    double n = 0.0, sx = 0.0, sy = 0.0, sxx = 0.0, sxy = 0.0, syy = 0.0;
    int min_i = cols, max_i = -1, min_j = rows, max_j = -1;
    while (top > 0) {
      const int cell = stack_[static_cast<std::size_t>(--top)];
      const int i = cell % cols;
      const int j = cell / cols;
      const double x = i, y = j;
      n += 1.0;
      sx += x;
      sy += y;
      sxx += x * x;
      sxy += x * y;
      syy += y * y;
      min_i = std::min(min_i, i);
      max_i = std::max(max_i, i);
      min_j = std::min(min_j, j);
      max_j = std::max(max_j, j);
      const auto push = [&](int c) {
        if (mask[c] != 0) {
          mask[c] = 0;
          stack_[static_cast<std::size_t>(top++)] = c;
        }
      };
      if (i > 0) push(cell - 1);
      if (i + 1 < cols) push(cell + 1);
      if (j > 0) push(cell - cols);
      if (j + 1 < rows) push(cell + cols);
    }
    if (n < min_cells || static_cast<int>(blobs_.size()) >= max_blobs_) continue;
    Blob b;
    b.cells = static_cast<int>(n);
    b.area_px = n * cell_area;
    const double mx = sx / n, my = sy / n;
    const double s2 = static_cast<double>(stride) * stride;
    // A cell stands for a stride x stride square: add its own variance so a
    // coarse grid does not understate the spread.
    b.cxx = (sxx / n - mx * mx) * s2 + s2 / 12.0;
    b.cxy = (sxy / n - mx * my) * s2;
    b.cyy = (syy / n - my * my) * s2 + s2 / 12.0;
    b.cx = origin_x + mx * stride;
    b.cy = origin_y + my * stride;
    b.min_x = origin_x + min_i * stride;
    b.max_x = origin_x + max_i * stride;
    b.min_y = origin_y + min_j * stride;
    b.max_y = origin_y + max_j * stride;
    blobs_.push_back(b);
  }
  return {blobs_.data(), blobs_.size()};
}

}  // namespace tt::detection
