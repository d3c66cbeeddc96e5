#include "tt/servo/cycle_stats.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

namespace tt::servo {

SampleRing::Summary SampleRing::summary() const {
  Summary s;
  s.count = size();
  if (s.count == 0) return s;
  std::vector<Nanos> v(s.count);
  for (std::size_t i = 0; i < s.count; ++i) v[i] = samples_[i].load(std::memory_order_relaxed);
  std::sort(v.begin(), v.end());
  auto at = [&](double q) {
    return v[static_cast<std::size_t>(std::lround(q * static_cast<double>(v.size() - 1)))];
  };
  s.p50 = at(0.5);
  s.p99 = at(0.99);
  s.max = v.back();
  s.min = v.front();
  s.mean = static_cast<double>(std::accumulate(v.begin(), v.end(), Nanos{0})) /
           static_cast<double>(v.size());
  return s;
}

}  // namespace tt::servo
