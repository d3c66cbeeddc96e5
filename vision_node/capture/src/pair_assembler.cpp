#include "tt/capture/pair_assembler.hpp"

#include <algorithm>
#include <stdexcept>
#include <utility>

namespace tt::capture {

PairAssembler::PairAssembler(const PairingSettings& settings) : settings_(settings) {
  if (settings.tolerance < 0) {
    throw std::invalid_argument("pairing tolerance must not be negative");
  }
  if (settings.max_pending == 0) {
    throw std::invalid_argument("pairing max_pending must be at least 1");
  }
  for (auto& queue : queues_) {
    queue.slots.resize(settings.max_pending);
  }
}

bool PairAssembler::matches(const Frame& a, const Frame& b) const noexcept {
  if (settings_.mode == PairingMode::kFrameId) {
    return a.frame_id == b.frame_id;
  }
  const Nanos dt = a.capture_time - b.capture_time;
  return dt <= settings_.tolerance && -dt <= settings_.tolerance;
}

bool PairAssembler::isLate(const Frame& frame) const noexcept {
  if (!have_last_) {
    return false;
  }
  if (settings_.mode == PairingMode::kFrameId) {
    return frame.frame_id <= last_id_;
  }
  // Belongs to the last pair's trigger or an earlier one.
  return frame.capture_time <= last_time_ + settings_.tolerance;
}

void PairAssembler::emit(Frame& left, Frame& right, StereoPair& pair) noexcept {
  std::swap(pair.left, left);
  std::swap(pair.right, right);
  pair.capture_time =
      pair.left.capture_time + (pair.right.capture_time - pair.left.capture_time) / 2;
  pair.frame_id = pair.left.frame_id;
  ++stats_.pairs;
  have_last_ = true;
  last_id_ = std::max(pair.left.frame_id, pair.right.frame_id);
  last_time_ = std::max(pair.left.capture_time, pair.right.capture_time);
}

bool PairAssembler::push(Frame& frame, StereoPair& pair) noexcept {
  ++stats_.frames_in;
  const int side = static_cast<int>(frame.side);
  const int other_side = 1 - side;
  if (isLate(frame)) {
    ++stats_.late[side];
    return false;
  }
  Queue& other = queues_[other_side];
  for (std::size_t i = 0; i < other.size; ++i) {
    Frame& candidate = other.at(i);
    if (!matches(candidate, frame)) {
      continue;
    }
    // Older frames of the other camera before the match lost their partner.
    for (std::size_t j = 0; j < i; ++j) {
      other.popFront();
      ++stats_.unpaired[other_side];
    }
    Frame& partner = other.at(0);
    if (side == 0) {
      emit(frame, partner, pair);
    } else {
      emit(partner, frame, pair);
    }
    // The partner slot now holds the pair's old buffers; it is free again.
    other.popFront();
    // Whatever still waits and is not newer than this pair can never pair now.
    for (int s = 0; s < 2; ++s) {
      Queue& queue = queues_[s];
      while (queue.size > 0 && isLate(queue.at(0))) {
        queue.popFront();
        ++stats_.unpaired[s];
      }
    }
    return true;
  }
  Queue& own = queues_[side];
  if (own.size == own.slots.size()) {
    own.popFront();
    ++stats_.unpaired[side];
  }
  std::swap(own.at(own.size), frame);
  ++own.size;
  return false;
}

void PairAssembler::flush() noexcept {
  for (int s = 0; s < 2; ++s) {
    stats_.unpaired[s] += queues_[s].size;
    queues_[s].head = 0;
    queues_[s].size = 0;
  }
}

}  // namespace tt::capture
