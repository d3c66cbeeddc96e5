#include "tt/link/replay.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <thread>

namespace tt::link {

namespace {
bool waitReady(const Producer& producer, Nanos timeout, const std::atomic<bool>* stop) {
  const Nanos until = monotonicNow() + timeout;
  while (!producer.ready()) {
    if (monotonicNow() > until || (stop != nullptr && stop->load())) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return true;
}
}  // namespace

ReplayResult streamTrack(Producer& producer, const Clock& clock,
                         const std::vector<TrackSample>& track, const ReplayOptions& options,
                         std::ostream* progress, const std::atomic<bool>* stop) {
  ReplayResult result;
  if (track.empty()) return result;
  if (!waitReady(producer, options.wait_ready, stop)) {
    result.connected = false;
    return result;
  }
  const Nanos t0 = track.front().observation.capture_time;
  const Nanos span = track.back().observation.capture_time - t0;
  const std::uint64_t seq_span = track.back().observation.sequence;
  const double speed = options.speed > 0 ? options.speed : 1.0;
  // Clock of the producer and the monotonic clock run at the same rate; the
  // schedule is kept on the monotonic one (sleepUntil) and stamped in `clock`.
  const Nanos lead = 2 * kNanosPerMilli;
  const Nanos mono_start = monotonicNow() + lead;
  const Nanos clock_start = clock.now() + lead;
  Nanos last_stamp = INT64_MIN;
  for (int loop = 0; loop < std::max(options.loops, 1); ++loop) {
    // A pass starts one mean sample interval after the previous one ended.
    const Nanos gap = track.size() > 1 ? span / static_cast<Nanos>(track.size() - 1) : 0;
    const Nanos pass_offset = static_cast<Nanos>(loop) * (span + gap);
    for (const auto& sample : track) {
      if (stop != nullptr && stop->load()) return result;
      wire::Observation obs = sample.observation;
      obs.sequence += static_cast<std::uint64_t>(loop) * seq_span;
      if (options.as_fast_as_possible) {
        obs.capture_time = std::max(clock.now(), last_stamp + 1);
      } else {
        const auto rel =
            static_cast<Nanos>(static_cast<double>(obs.capture_time - t0 + pass_offset) / speed);
        sleepUntil(mono_start + rel);
        obs.capture_time = clock_start + rel;
      }
      last_stamp = obs.capture_time;
      while (true) {
        const auto r = producer.publish(obs);
        if (r == PublishResult::kQueued) {
          ++result.sent;
          break;
        }
        if (!options.as_fast_as_possible || r == PublishResult::kEncodeFailed) {
          ++result.dropped;  // real time: late data is useless, move on
          break;
        }
        // As fast as possible means as fast as the link takes it, losing nothing.
        if (r == PublishResult::kNotReady && !waitReady(producer, options.wait_ready, stop)) {
          result.connected = false;
          return result;
        }
        std::this_thread::yield();
      }
      if (progress != nullptr && options.print_every > 0 &&
          (result.sent + result.dropped - 1) % static_cast<std::uint64_t>(options.print_every) ==
              0) {
        *progress << fmt::format("sent seq {} t {:.6f} s pos ({:+.3f}, {:+.3f}, {:+.3f}) m\n",
                                 obs.sequence, toSeconds(obs.capture_time), obs.position_m[0],
                                 obs.position_m[1], obs.position_m[2]);
      }
    }
  }
  result.elapsed_s = toSeconds(monotonicNow() - mono_start + lead);
  return result;
}

bool waitUntilFlushed(const Producer& producer, Nanos timeout) {
  const Nanos until = monotonicNow() + timeout;
  while (producer.pendingBytes() > 0) {
    if (monotonicNow() > until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

}  // namespace tt::link
