#include "tt/drive_sim/emulator.hpp"

#include <set>
#include <stdexcept>

namespace tt::drive_sim {

std::string_view toString(FaultKind k) noexcept {
  switch (k) {
    case FaultKind::silent:
      return "silent";
    case FaultKind::tpdo_delay:
      return "tpdo_delay";
    case FaultKind::tpdo_drop:
      return "tpdo_drop";
    case FaultKind::fault:
      return "fault";
  }
  return "?";
}

DriveEmulator::DriveEmulator(const EmulatorConfig& config, can::Bus& bus) : bus_(bus) {
  std::set<int> nodes;
  for (const DriveConfig& d : config.drives) {
    if (!nodes.insert(d.node_id).second) {
      throw std::invalid_argument("drive emulator: node id " + std::to_string(d.node_id) +
                                  " appears twice");
    }
    drives_.push_back(std::make_unique<Drive>(d, bus));
  }
  for (const FaultInjection& f : config.faults) {
    if (!nodes.count(f.node)) {
      throw std::invalid_argument("drive emulator: fault injection '" +
                                  std::string(toString(f.kind)) + "' names node " +
                                  std::to_string(f.node) + ", which is not emulated");
    }
    schedule_.push_back(Scheduled{f});
  }
}

Drive* DriveEmulator::find(std::uint8_t node) noexcept {
  for (auto& d : drives_) {
    if (d->nodeId() == node) return d.get();
  }
  return nullptr;
}

const Drive* DriveEmulator::find(std::uint8_t node) const noexcept {
  for (const auto& d : drives_) {
    if (d->nodeId() == node) return d.get();
  }
  return nullptr;
}

void DriveEmulator::powerOn(Nanos now) noexcept {
  start_ = now;
  powered_ = true;
  for (auto& d : drives_) d->powerOn(now);
  applySchedule(now);
}

void DriveEmulator::applySchedule(Nanos now) noexcept {
  if (!powered_) return;
  for (Scheduled& s : schedule_) {
    const FaultInjection& f = s.fault;
    Drive* d = find(f.node);
    if (!d) continue;
    const Nanos begin = start_ + f.at;
    if (!s.started && now >= begin) {
      s.started = true;
      switch (f.kind) {
        case FaultKind::silent:
          d->setSilent(true);
          break;
        case FaultKind::tpdo_delay:
          d->setTpdoDelay(f.delay);
          break;
        case FaultKind::tpdo_drop:
          d->setTpdoDrop(true);
          break;
        case FaultKind::fault:
          d->injectFault(f.code, now);
          s.ended = true;  // one-shot
          break;
      }
    }
    if (s.started && !s.ended && f.duration > 0 && now >= begin + f.duration) {
      s.ended = true;
      switch (f.kind) {
        case FaultKind::silent:
          d->setSilent(false);
          break;
        case FaultKind::tpdo_delay:
          d->setTpdoDelay(0);
          break;
        case FaultKind::tpdo_drop:
          d->setTpdoDrop(false);
          break;
        case FaultKind::fault:
          break;
      }
    }
  }
}

void DriveEmulator::handle(const can::Frame& frame, Nanos now) noexcept {
  applySchedule(now);
  for (auto& d : drives_) d->handle(frame, now);
}

void DriveEmulator::step(Nanos now) noexcept {
  applySchedule(now);
  for (auto& d : drives_) d->step(now);
}

std::size_t DriveEmulator::poll(Nanos now) noexcept {
  std::size_t handled = 0;
  can::Frame frame;
  for (;;) {
    const std::error_code ec = bus_.receive(frame, 0);
    if (ec == can::BusErrc::timeout) break;
    if (ec == can::BusErrc::error_frame) continue;  // controller state: nothing to answer
    if (ec) {
      ++receive_errors_;
      break;
    }
    handle(frame, now);
    ++handled;
  }
  step(now);
  return handled;
}

}  // namespace tt::drive_sim
