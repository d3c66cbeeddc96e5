// The SDO server of one node (CiA 301 section 7.2.4): expedited and segmented
// upload and download over the object dictionary, and abort transfer. Works
// on the 8 data bytes of the request and response frames, so tests can feed
// the byte sequences of the standard. Block transfer is not offered: its
// command specifiers are answered with abort 0x05040001.
#pragma once

#include <array>
#include <cstdint>
#include <span>

#include "tt/core/time.hpp"
#include "tt/drive_sim/object_dictionary.hpp"

namespace tt::drive_sim {

using SdoData = std::array<std::uint8_t, 8>;

class SdoServer {
 public:
  /// `timeout`: a segmented transfer with no request for this long is
  /// aborted with 0x05040000.
  explicit SdoServer(ObjectDictionary& od, Nanos timeout = kNanosPerSecond) noexcept
      : od_(od), timeout_(timeout) {}

  /// Handles one request (the data bytes of a 0x600+id frame). Returns true
  /// and fills `response` when the server answers (everything but an abort
  /// from the client).
  bool handle(std::span<const std::uint8_t> request, Nanos now, SdoData& response) noexcept;

  /// Aborts a stalled segmented transfer; true and `response` holds the abort.
  bool poll(Nanos now, SdoData& response) noexcept;

  /// Drops any transfer in progress (NMT reset).
  void reset() noexcept { mode_ = Mode::idle; }
  [[nodiscard]] bool busy() const noexcept { return mode_ != Mode::idle; }

  /// Builds an abort response.
  static SdoData abortFrame(std::uint16_t index, std::uint8_t subindex, SdoAbort code) noexcept;

 private:
  enum class Mode : std::uint8_t { idle, downloading, uploading };

  bool downloadInitiate(const SdoData& req, SdoData& resp) noexcept;
  bool downloadSegment(const SdoData& req, SdoData& resp) noexcept;
  bool uploadInitiate(const SdoData& req, SdoData& resp) noexcept;
  bool uploadSegment(const SdoData& req, SdoData& resp) noexcept;
  bool abort(SdoAbort code, SdoData& resp) noexcept;

  ObjectDictionary& od_;
  Nanos timeout_;
  Mode mode_ = Mode::idle;
  std::uint16_t index_ = 0;
  std::uint8_t subindex_ = 0;
  bool size_indicated_ = false;
  std::size_t size_ = 0;    // total bytes of the transfer
  std::size_t offset_ = 0;  // bytes moved so far
  std::uint8_t toggle_ = 0;
  Nanos last_request_ = 0;
  std::array<std::uint8_t, kMaxEntryBytes> buffer_{};
};

}  // namespace tt::drive_sim
