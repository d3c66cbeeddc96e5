// One emulated CiA 402 servo drive on a CAN bus: object dictionary, SDO
// server, NMT slave with boot-up and heartbeat, SYNC-triggered TPDOs and
// RPDOs with mappings configurable by SDO, the power state machine, cyclic
// synchronous position mode with linear interpolation, the joint dynamics,
// and EMCY on faults.
//
// Time is given, never read: handle(frame, now) for each received frame and
// step(now) to advance (dynamics, heartbeat, delayed frames), so a test can
// run it deterministically with a ManualClock. Frames go out through the
// Bus passed in. Nothing here allocates, logs or throws after construction.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "tt/can/bus.hpp"
#include "tt/can/frame.hpp"
#include "tt/core/time.hpp"
#include "tt/drive_sim/joint_dynamics.hpp"
#include "tt/drive_sim/object_dictionary.hpp"
#include "tt/drive_sim/power_state_machine.hpp"
#include "tt/drive_sim/sdo_server.hpp"

namespace tt::drive_sim {

/// NMT states with their heartbeat codes (CiA 301 table 49).
enum class NmtState : std::uint8_t {
  initialising = 0x00,
  stopped = 0x04,
  operational = 0x05,
  pre_operational = 0x7F,
};
std::string_view toString(NmtState s) noexcept;

// NMT command specifiers.
constexpr std::uint8_t kNmtStart = 0x01;
constexpr std::uint8_t kNmtStop = 0x02;
constexpr std::uint8_t kNmtEnterPreOperational = 0x80;
constexpr std::uint8_t kNmtResetNode = 0x81;
constexpr std::uint8_t kNmtResetCommunication = 0x82;

// EMCY error codes used (CiA 301 table 21, CiA 402 table 2).
constexpr std::uint16_t kEmcyNoError = 0x0000;
constexpr std::uint16_t kEmcyGeneric = 0x1000;
constexpr std::uint16_t kEmcyOverCurrent = 0x2310;  // continuous over-current (i^2 t)
constexpr std::uint16_t kEmcyCommunication = 0x8100;
constexpr std::uint16_t kEmcyPdoLength = 0x8210;  // PDO not processed: length error
constexpr std::uint16_t kEmcyFollowingError = 0x8611;

/// Error register 0x1001 bits for an error code (bit 0 generic always).
std::uint8_t errorRegisterFor(std::uint16_t emcy_code) noexcept;

// Modes of operation 0x6060.
constexpr std::int8_t kModeNone = 0;
constexpr std::int8_t kModeCyclicSyncPosition = 8;

struct DriveConfig {
  std::uint8_t node_id = 1;
  JointParams joint;
  double initial_joint_angle_rad = 0;
  std::uint32_t following_error_window = 20000;   // 0x6065, counts (0xFFFFFFFF: off)
  std::uint16_t following_error_timeout_ms = 10;  // 0x6066
  std::uint32_t quick_stop_deceleration = 0;      // 0x6085, counts/s^2 (0: from the limits)
  Nanos sdo_timeout = kNanosPerSecond;
  std::string device_name = "tt drive emulator";  // 0x1008 (at most 32 bytes)
};

struct DriveCounters {
  std::uint64_t frames_sent = 0;
  std::uint64_t send_errors = 0;
  std::uint64_t syncs = 0;
  std::uint64_t rpdos = 0;
  std::uint64_t rpdo_length_errors = 0;
  std::uint64_t tpdos_sent = 0;
  std::uint64_t tpdos_dropped = 0;  // by fault injection
  std::uint64_t emcys_sent = 0;
  std::uint64_t sdo_requests = 0;
  std::uint64_t ignored_while_silent = 0;
};

constexpr std::size_t kPdoCount = 4;  // RPDO1-4 and TPDO1-4

class Drive final : private WriteObserver {
 public:
  /// Builds the object dictionary. Throws std::invalid_argument on a node id
  /// outside 1-127 or bad parameters.
  Drive(const DriveConfig& config, can::Bus& bus);
  Drive(const Drive&) = delete;
  Drive& operator=(const Drive&) = delete;

  /// Power on: initialisation, boot-up message, pre-operational.
  void powerOn(Nanos now) noexcept;
  /// One frame from the bus (every node sees every frame).
  void handle(const can::Frame& frame, Nanos now) noexcept;
  /// Advances to `now`: dynamics, fault checks, heartbeat, event TPDOs,
  /// delayed TPDOs, SDO timeouts.
  void step(Nanos now) noexcept;

  // Fault injection.
  /// A silent node neither receives nor sends (a cut cable); physics go on.
  void setSilent(bool silent) noexcept { silent_ = silent; }
  /// Sends synchronous TPDOs `delay` after the SYNC instead of at once.
  void setTpdoDelay(Nanos delay) noexcept { tpdo_delay_ = delay; }
  /// Suppresses synchronous TPDOs (counted in tpdos_dropped).
  void setTpdoDrop(bool drop) noexcept { tpdo_drop_ = drop; }
  /// Raises a fault with `code` as the drive would on detecting it.
  void injectFault(std::uint16_t code, Nanos now) noexcept;

  [[nodiscard]] std::uint8_t nodeId() const noexcept { return node_id_; }
  [[nodiscard]] NmtState nmtState() const noexcept { return nmt_; }
  [[nodiscard]] PowerState powerState() const noexcept { return power_.state(); }
  [[nodiscard]] std::uint16_t statusword() const noexcept;
  [[nodiscard]] const ObjectDictionary& objects() const noexcept { return od_; }
  /// For tests that set objects directly (as if by a local operator panel).
  [[nodiscard]] ObjectDictionary& objects() noexcept { return od_; }
  [[nodiscard]] const JointDynamics& joint() const noexcept { return joint_; }
  [[nodiscard]] const DriveCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] bool silent() const noexcept { return silent_; }
  /// Position demand (counts) the controller tracks now.
  [[nodiscard]] double demandCounts() const noexcept { return demand_; }

 private:
  struct Pdo {
    std::uint32_t cob_id = 0;
    bool valid = false;
    std::uint8_t transmission = 0;
    std::uint8_t count = 0;  // mapped objects
    std::array<ObjectEntry*, 8> objects{};
    std::uint8_t bytes = 0;
    std::uint8_t sync_counter = 0;
    bool buffered = false;  // synchronous RPDO waiting for the next SYNC
    std::array<std::uint8_t, 8> data{};
    std::array<std::uint8_t, 8> last_sent{};
    bool sent_once = false;
    Nanos next_event = 0;
    Nanos last_sent_time = 0;
    std::uint16_t inhibit_100us = 0;
    std::uint16_t event_timer_ms = 0;
  };
  struct Delayed {
    can::Frame frame;
    Nanos due = 0;
  };

  void buildDictionary(const DriveConfig& config);
  SdoAbort validateWrite(const ObjectEntry& entry,
                         std::span<const std::uint8_t> data) noexcept override;
  void afterWrite(const ObjectEntry& entry) noexcept override;
  SdoAbort validateMapping(std::uint16_t mapping_index, std::uint8_t count) const noexcept;
  SdoAbort validateMappingEntry(std::uint16_t mapping_index, std::uint32_t value) const noexcept;

  void rebuildPdos() noexcept;
  void advanceTo(Nanos now) noexcept;
  void controlTick(double h, Nanos t) noexcept;
  void updateMeasuredObjects() noexcept;
  void onControlword() noexcept;
  void onTarget() noexcept;
  void enterState(PowerState before) noexcept;
  void raiseFault(std::uint16_t code) noexcept;
  void applyRpdo(Pdo& pdo, const std::uint8_t* data) noexcept;
  void handleNmt(const can::Frame& frame) noexcept;
  void handleSync() noexcept;
  void handleSdo(const can::Frame& frame) noexcept;
  void sendTpdo(Pdo& pdo, bool synchronous) noexcept;
  can::Frame buildTpdo(const Pdo& pdo) noexcept;
  void boot() noexcept;
  void communicationLost() noexcept;
  void serviceEventTpdos() noexcept;
  [[nodiscard]] Nanos interpolationPeriod() const noexcept;
  void resetApplication() noexcept;
  void resetCommunication() noexcept;
  void enterNmt(NmtState next) noexcept;
  void sendEmcy(std::uint16_t code) noexcept;
  void send(const can::Frame& frame) noexcept;
  [[nodiscard]] bool commActive() const noexcept {
    return nmt_ == NmtState::pre_operational || nmt_ == NmtState::operational;
  }

  std::uint8_t node_id_;
  can::Bus& bus_;
  ObjectDictionary od_;
  SdoServer sdo_;
  PowerStateMachine power_;
  JointDynamics joint_;
  JointParams joint_params_;
  NmtState nmt_ = NmtState::initialising;
  std::array<Pdo, kPdoCount> rpdo_{};
  std::array<Pdo, kPdoCount> tpdo_{};

  Nanos now_ = 0;
  Nanos last_advance_ = 0;
  Nanos next_heartbeat_ = 0;
  bool powered_on_ = false;

  // CSP interpolation: a linear segment from `segment_from_` to `target_`
  // over one interpolation period, started at `segment_start_`.
  double demand_ = 0;
  double demand_velocity_ = 0;
  double segment_from_ = 0;
  double target_ = 0;
  Nanos segment_start_ = 0;
  double following_error_time_s_ = 0;
  bool following_error_ = false;
  std::uint16_t active_fault_ = 0;

  bool silent_ = false;
  bool tpdo_drop_ = false;
  Nanos tpdo_delay_ = 0;
  std::array<Delayed, 32> delayed_{};
  std::size_t delayed_count_ = 0;

  DriveCounters counters_;
};

}  // namespace tt::drive_sim
