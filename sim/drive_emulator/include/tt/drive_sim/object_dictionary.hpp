// The object dictionary of one emulated CiA 301/402 drive: a fixed table of
// entries built at start-up, then read and written without allocating.
//
// Two access paths: `read`/`write` apply the CANopen rules a remote client
// (SDO, PDO) is subject to and answer with an abort code; `get`/`set` are the
// drive's own access to its variables and bypass access rights.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

namespace tt::drive_sim {

/// SDO abort codes of CiA 301 (table 22) that the server uses.
enum class SdoAbort : std::uint32_t {
  none = 0,
  toggle_not_alternated = 0x05030000,
  timed_out = 0x05040000,
  bad_command = 0x05040001,
  unsupported_access = 0x06010000,
  read_of_write_only = 0x06010001,
  write_of_read_only = 0x06010002,
  no_object = 0x06020000,
  not_mappable = 0x06040041,
  pdo_length_exceeded = 0x06040042,
  length_mismatch = 0x06070010,
  length_too_high = 0x06070012,
  length_too_low = 0x06070013,
  no_subindex = 0x06090011,
  invalid_value = 0x06090030,
  value_too_high = 0x06090031,
  value_too_low = 0x06090032,
  general_error = 0x08000000,
  device_state = 0x08000022,
};

/// A short English description of an abort code (for logs and tests).
std::string_view describe(SdoAbort code) noexcept;

enum class DataType : std::uint8_t { u8, i8, u16, i16, u32, i32, visible_string };

/// Size in bytes of a numeric type; 0 for strings.
constexpr std::size_t sizeOf(DataType t) noexcept {
  switch (t) {
    case DataType::u8:
    case DataType::i8:
      return 1;
    case DataType::u16:
    case DataType::i16:
      return 2;
    case DataType::u32:
    case DataType::i32:
      return 4;
    case DataType::visible_string:
      return 0;
  }
  return 0;
}

enum class Access : std::uint8_t { ro, wo, rw, constant };

/// Whether an object may appear in a receive PDO (written by the master), a
/// transmit PDO (read by the master), or neither.
enum class PdoMapping : std::uint8_t { none, rx, tx };

/// Largest value of one entry (visible strings included).
constexpr std::size_t kMaxEntryBytes = 32;

struct ObjectEntry {
  std::uint16_t index = 0;
  std::uint8_t subindex = 0;
  DataType type = DataType::u32;
  Access access = Access::ro;
  PdoMapping pdo = PdoMapping::none;
  std::int64_t min = 0;  // numeric range accepted from remote writes
  std::int64_t max = 0;
  std::uint8_t size = 0;      // current length in bytes
  std::uint8_t capacity = 0;  // maximum length in bytes
  std::array<std::uint8_t, kMaxEntryBytes> value{};
  std::array<std::uint8_t, kMaxEntryBytes> initial{};
  std::uint8_t initial_size = 0;
  std::string_view name;
};

/// Lets the owner veto or react to remote writes (PDO mapping rules, NMT
/// dependent objects). Both calls run on the bus path: noexcept, no allocation.
class WriteObserver {
 public:
  virtual ~WriteObserver() = default;
  /// Called before a remote write that passed the type, size and range
  /// checks; a non-`none` result rejects it.
  virtual SdoAbort validateWrite(const ObjectEntry& entry,
                                 std::span<const std::uint8_t> data) noexcept = 0;
  /// Called after a remote write took effect.
  virtual void afterWrite(const ObjectEntry& entry) noexcept = 0;
};

class ObjectDictionary {
 public:
  /// Adds a numeric entry (start-up only). Throws std::invalid_argument on a
  /// duplicate or a string type.
  void addNumber(std::uint16_t index, std::uint8_t subindex, DataType type, Access access,
                 std::int64_t initial, std::string_view name, PdoMapping pdo = PdoMapping::none,
                 std::int64_t min = INT64_MIN, std::int64_t max = INT64_MAX);
  /// Adds a visible string entry of at most `capacity` bytes (start-up only).
  void addString(std::uint16_t index, std::uint8_t subindex, Access access,
                 std::string_view initial, std::size_t capacity, std::string_view name);

  void setObserver(WriteObserver* observer) noexcept { observer_ = observer; }

  /// The entry, or nullptr.
  [[nodiscard]] const ObjectEntry* find(std::uint16_t index, std::uint8_t subindex) const noexcept;
  /// no_object if the index is absent, no_subindex if only the subindex is.
  [[nodiscard]] SdoAbort locate(std::uint16_t index, std::uint8_t subindex) const noexcept;

  /// Remote read: copies the value into `out` (at most out.size() bytes) and
  /// sets `size` to the value's full length.
  SdoAbort read(std::uint16_t index, std::uint8_t subindex, std::span<std::uint8_t> out,
                std::size_t& size) const noexcept;
  /// Remote write with access, length, range and observer checks.
  SdoAbort write(std::uint16_t index, std::uint8_t subindex,
                 std::span<const std::uint8_t> data) noexcept;
  /// The checks of `write` without the write (for PDO mapping validation).
  SdoAbort checkWrite(const ObjectEntry& entry, std::span<const std::uint8_t> data) const noexcept;

  /// The drive's own access: the value as a sign-extended integer (0 if the
  /// entry does not exist, which is a programming error caught by tests).
  [[nodiscard]] std::int64_t get(std::uint16_t index, std::uint8_t subindex = 0) const noexcept;
  /// Stores `value` truncated to the entry's size; ignores access rights.
  void set(std::uint16_t index, std::uint8_t subindex, std::int64_t value) noexcept;
  /// Writes raw little-endian bytes of a PDO into an entry (no observer).
  void setRaw(ObjectEntry& entry, std::span<const std::uint8_t> data) noexcept;
  [[nodiscard]] ObjectEntry* findMutable(std::uint16_t index, std::uint8_t subindex) noexcept;

  /// Restores initial values of every entry with index in [first, last]
  /// (CiA 301 reset node: all; reset communication: 0x1000-0x1FFF).
  void restoreDefaults(std::uint16_t first = 0x0000, std::uint16_t last = 0xFFFF) noexcept;

  [[nodiscard]] const std::vector<ObjectEntry>& entries() const noexcept { return entries_; }

 private:
  ObjectEntry& insert(ObjectEntry entry);

  std::vector<ObjectEntry> entries_;  // sorted by (index, subindex)
  WriteObserver* observer_ = nullptr;
};

/// Sign-extends the little-endian value of a numeric entry.
std::int64_t decodeNumber(DataType type, std::span<const std::uint8_t> bytes) noexcept;

}  // namespace tt::drive_sim
