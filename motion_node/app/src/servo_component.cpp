#include "tt/motion_app/servo_component.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <stdexcept>
#include <thread>

#include "tt/can/candump_log.hpp"
#include "tt/can/sim_bus.hpp"
#include "tt/can/socketcan_bus.hpp"
#include "tt/servo/servo_loop.hpp"
#ifdef TT_WITH_DRIVE_SIM
#include "tt/drive_sim/emulator.hpp"
#include "tt/drive_sim/emulator_config.hpp"
#endif

namespace tt::motion_app {
namespace {

class ServoComponent final : public Component {
 public:
  explicit ServoComponent(const ServoOptions& o)
      : options_(o), config_(servo::loadServoConfig(o.config_dir + "/can.yaml")) {
    if (!o.bus.empty()) {
      if (o.bus != "sim" && o.bus != "socketcan")
        throw std::invalid_argument("--can-bus " + o.bus + ": must be sim or socketcan");
      config_.bus = o.bus;
    }
    if (!o.interface.empty()) config_.interface = o.interface;
    if (!o.candump_log.empty()) config_.candump_log = o.candump_log;
    if (o.source != nullptr) {
      external_ = o.source;
    } else if (o.test_trajectory) {
      source_ = std::make_unique<servo::JointTrajectoryStreamer>(
          servo::JointTrajectoryStreamer::testTrajectory(config_));
    } else {  // hold where the arm is until the motion pipeline feeds references
      source_ = std::make_unique<servo::JointTrajectoryStreamer>(
          std::vector<servo::JointVector>(1), config_.period, config_.joint_count);
    }
  }

  [[nodiscard]] const char* name() const noexcept override { return "servo"; }

  void start() override {
    can::Bus* bus = nullptr;
    if (config_.bus == "socketcan") {
      socket_ = std::make_unique<can::SocketCanBus>();
      if (auto ec = socket_->open({.interface = config_.interface}))
        throw std::runtime_error(
            fmt::format("CAN interface {}: {}", config_.interface, ec.message()));
      bus = socket_.get();
    } else {
      bus = startSimBus();
    }
    loop_ = std::make_unique<servo::ServoLoop>(config_, *bus,
                                               external_ != nullptr ? *external_ : *source_);
    const servo::StartupResult r = loop_->configure();
    if (!r.ok) {
      stopDrives();
      throw std::runtime_error("servo start-up refused: " + r.error);
    }
    spdlog::info(
        "servo: {} drives configured on {} in {:.1f} ms; bus load {:.1f}% ({} bits per "
        "{:.0f} ms cycle, worst-case stuffing)",
        config_.joint_count, config_.bus == "sim" ? "the simulated bus" : config_.interface,
        toSeconds(r.duration) * 1e3, 100 * r.bus_load.load, r.bus_load.bits_per_cycle,
        toSeconds(config_.period) * 1e3);
    thread_ = std::thread([this] {
      if (config_.sched_fifo || config_.mlockall) {
        const std::string err =
            servo::applyRealtime(config_.sched_fifo, config_.priority, config_.mlockall);
        if (!err.empty()) spdlog::warn("servo: real-time settings not applied: {}", err);
      }
      loop_->run(stop_);
    });
  }

  void stop() noexcept override {
    if (thread_.joinable()) {
      // Decelerate to hold before leaving (at most 0.5 s).
      loop_->requestStop();
      for (int i = 0; i < 500; ++i) {
        const auto s = loop_->state();
        if (s != servo::ServoState::running && s != servo::ServoState::stopping &&
            s != servo::ServoState::enabling)
          break;
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
      stop_ = true;
      thread_.join();
    }
    stopDrives();
    if (candump_) candump_->close();
  }

  void report(std::ostream& out) const override {
    if (!loop_) return;
    const auto& c = loop_->stats().counters;
    const auto wake = loop_->stats().wake_latency.summary();
    const auto period = loop_->stats().period.summary();
    out << fmt::format(
        "servo: {} cycles, state {}, enabled after {:.1f} ms, missed TPDOs {}, late {}, overruns "
        "{}; period p50 {:.1f} us p99 {:.1f} us max {:.1f} us; wake latency p50 {:.1f} us p99 "
        "{:.1f} us max {:.1f} us\n",
        c.cycles, servo::toString(loop_->state()),
        loop_->enabledAt() ? toSeconds(loop_->enabledAt() - loop_->startupBegan()) * 1e3 : 0.0,
        c.missed_tpdos, c.late_tpdos, c.overruns, period.p50 * 1e-3, period.p99 * 1e-3,
        period.max * 1e-3, wake.p50 * 1e-3, wake.p99 * 1e-3, wake.max * 1e-3);
    if (loop_->stopReport().reason != servo::StopReason::none &&
        loop_->stopReport().reason != servo::StopReason::requested)
      out << loop_->describeStop() << "\n";
  }

 private:
  can::Bus* startSimBus() {
#ifdef TT_WITH_DRIVE_SIM
    sim_ = std::make_unique<can::SimBus>();
    if (!config_.candump_log.empty()) {
      candump_ = std::make_unique<can::CandumpWriter>();
      if (auto ec = candump_->open(config_.candump_log, "sim0"))
        throw std::runtime_error("candump log " + config_.candump_log + ": " + ec.message());
      sim_->setTap([this](const can::Frame& f) { candump_->write(f); });
    }
    master_ep_ = sim_->connect("master");
    drives_ep_ = sim_->connect("drives");
    auto emu_config = drive_sim::loadEmulatorConfig(options_.config_dir + "/drive_emulator.yaml");
    emulator_ = std::make_unique<drive_sim::DriveEmulator>(emu_config, *drives_ep_);
    emulator_->powerOn(monotonicNow());
    drives_thread_ = std::thread([this] {
      can::Frame f;
      while (!drives_stop_.load(std::memory_order_relaxed)) {
        const auto ec = drives_ep_->receive(f, 200 * kNanosPerMicro);
        const Nanos now = monotonicNow();
        if (!ec) emulator_->handle(f, now);
        emulator_->poll(now);
      }
    });
    return master_ep_.get();
#else
    throw std::runtime_error(
        "can.bus sim needs the drive emulator, which this build leaves out (TT_BUILD_TOOLS=OFF); "
        "use --can-bus socketcan");
#endif
  }

  void stopDrives() noexcept {
    drives_stop_ = true;
    if (drives_thread_.joinable()) drives_thread_.join();
  }

  ServoOptions options_;
  servo::ServoConfig config_;
  std::unique_ptr<servo::ReferenceSource> source_;
  servo::ReferenceSource* external_ = nullptr;
  std::unique_ptr<can::SocketCanBus> socket_;
  std::unique_ptr<can::SimBus> sim_;
  std::unique_ptr<can::SimBusEndpoint> master_ep_;
  std::unique_ptr<can::SimBusEndpoint> drives_ep_;
  std::unique_ptr<can::CandumpWriter> candump_;
#ifdef TT_WITH_DRIVE_SIM
  std::unique_ptr<drive_sim::DriveEmulator> emulator_;
#endif
  std::unique_ptr<servo::ServoLoop> loop_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> drives_stop_{false};
  std::thread thread_;
  std::thread drives_thread_;
};

}  // namespace

std::unique_ptr<Component> makeServoComponent(const ServoOptions& options) {
  return std::make_unique<ServoComponent>(options);
}

}  // namespace tt::motion_app
