#include "tt/servo/cycle_stats.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace tt::servo {

SampleRing::Summary SampleRing::summary() const {
  Summary s;
  s.count = count_;
  if (count_ == 0) return s;
  std::vector<Nanos> v(samples_.begin(), samples_.begin() + static_cast<std::ptrdiff_t>(count_));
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
