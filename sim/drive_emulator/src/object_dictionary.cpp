#include "tt/drive_sim/object_dictionary.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>

namespace tt::drive_sim {

std::string_view describe(SdoAbort code) noexcept {
  switch (code) {
    case SdoAbort::none:
      return "no error";
    case SdoAbort::toggle_not_alternated:
      return "toggle bit not alternated";
    case SdoAbort::timed_out:
      return "SDO protocol timed out";
    case SdoAbort::bad_command:
      return "client/server command specifier not valid or unknown";
    case SdoAbort::unsupported_access:
      return "unsupported access to an object";
    case SdoAbort::read_of_write_only:
      return "attempt to read a write only object";
    case SdoAbort::write_of_read_only:
      return "attempt to write a read only object";
    case SdoAbort::no_object:
      return "object does not exist in the object dictionary";
    case SdoAbort::not_mappable:
      return "object cannot be mapped to the PDO";
    case SdoAbort::pdo_length_exceeded:
      return "number and length of the objects to be mapped would exceed PDO length";
    case SdoAbort::length_mismatch:
      return "data type does not match, length of service parameter does not match";
    case SdoAbort::length_too_high:
      return "data type does not match, length of service parameter too high";
    case SdoAbort::length_too_low:
      return "data type does not match, length of service parameter too low";
    case SdoAbort::no_subindex:
      return "sub-index does not exist";
    case SdoAbort::invalid_value:
      return "invalid value for parameter";
    case SdoAbort::value_too_high:
      return "value of parameter written too high";
    case SdoAbort::value_too_low:
      return "value of parameter written too low";
    case SdoAbort::general_error:
      return "general error";
    case SdoAbort::device_state:
      return "data cannot be transferred because of the present device state";
  }
  return "unknown abort code";
}

namespace {

std::uint32_t key(std::uint16_t index, std::uint8_t subindex) noexcept {
  return (static_cast<std::uint32_t>(index) << 8) | subindex;
}
std::uint32_t key(const ObjectEntry& e) noexcept {
  return key(e.index, e.subindex);
}

void encodeNumber(std::int64_t value, std::size_t size, std::uint8_t* out) noexcept {
  auto u = static_cast<std::uint64_t>(value);
  for (std::size_t i = 0; i < size; ++i) out[i] = static_cast<std::uint8_t>(u >> (8 * i));
}

bool readable(Access a) noexcept {
  return a != Access::wo;
}
bool writable(Access a) noexcept {
  return a == Access::rw || a == Access::wo;
}

}  // namespace

std::int64_t decodeNumber(DataType type, std::span<const std::uint8_t> bytes) noexcept {
  std::uint64_t u = 0;
  const std::size_t n = std::min<std::size_t>(sizeOf(type), bytes.size());
  for (std::size_t i = 0; i < n; ++i) u |= static_cast<std::uint64_t>(bytes[i]) << (8 * i);
  switch (type) {
    case DataType::i8:
      return static_cast<std::int8_t>(u);
    case DataType::i16:
      return static_cast<std::int16_t>(u);
    case DataType::i32:
      return static_cast<std::int32_t>(u);
    default:
      return static_cast<std::int64_t>(u);
  }
}

ObjectEntry& ObjectDictionary::insert(ObjectEntry entry) {
  auto it = std::lower_bound(entries_.begin(), entries_.end(), key(entry),
                             [](const ObjectEntry& e, std::uint32_t k) { return key(e) < k; });
  if (it != entries_.end() && key(*it) == key(entry)) {
    throw std::invalid_argument("object dictionary: duplicate entry " +
                                std::to_string(entry.index) + ":" + std::to_string(entry.subindex));
  }
  return *entries_.insert(it, entry);
}

void ObjectDictionary::addNumber(std::uint16_t index, std::uint8_t subindex, DataType type,
                                 Access access, std::int64_t initial, std::string_view name,
                                 PdoMapping pdo, std::int64_t min, std::int64_t max) {
  if (type == DataType::visible_string) {
    throw std::invalid_argument("object dictionary: addNumber with a string type");
  }
  ObjectEntry e;
  e.index = index;
  e.subindex = subindex;
  e.type = type;
  e.access = access;
  e.pdo = pdo;
  e.size = e.capacity = e.initial_size = static_cast<std::uint8_t>(sizeOf(type));
  // The natural range of the type, narrowed by the caller's bounds.
  std::int64_t lo = 0;
  std::int64_t hi = 0;
  switch (type) {
    case DataType::u8:
      hi = UINT8_MAX;
      break;
    case DataType::i8:
      lo = INT8_MIN;
      hi = INT8_MAX;
      break;
    case DataType::u16:
      hi = UINT16_MAX;
      break;
    case DataType::i16:
      lo = INT16_MIN;
      hi = INT16_MAX;
      break;
    case DataType::u32:
      hi = UINT32_MAX;
      break;
    case DataType::i32:
      lo = INT32_MIN;
      hi = INT32_MAX;
      break;
    case DataType::visible_string:
      break;
  }
  e.min = std::max(lo, min);
  e.max = std::min(hi, max);
  encodeNumber(initial, e.size, e.initial.data());
  e.value = e.initial;
  e.name = name;
  insert(e);
}

void ObjectDictionary::addString(std::uint16_t index, std::uint8_t subindex, Access access,
                                 std::string_view initial, std::size_t capacity,
                                 std::string_view name) {
  if (capacity > kMaxEntryBytes || initial.size() > capacity) {
    throw std::invalid_argument("object dictionary: string entry too long");
  }
  ObjectEntry e;
  e.index = index;
  e.subindex = subindex;
  e.type = DataType::visible_string;
  e.access = access;
  e.capacity = static_cast<std::uint8_t>(capacity);
  e.size = e.initial_size = static_cast<std::uint8_t>(initial.size());
  std::copy(initial.begin(), initial.end(), e.initial.begin());
  e.value = e.initial;
  e.name = name;
  insert(e);
}

const ObjectEntry* ObjectDictionary::find(std::uint16_t index,
                                          std::uint8_t subindex) const noexcept {
  const std::uint32_t k = key(index, subindex);
  auto it = std::lower_bound(entries_.begin(), entries_.end(), k,
                             [](const ObjectEntry& e, std::uint32_t x) { return key(e) < x; });
  return (it != entries_.end() && key(*it) == k) ? &*it : nullptr;
}

ObjectEntry* ObjectDictionary::findMutable(std::uint16_t index, std::uint8_t subindex) noexcept {
  return const_cast<ObjectEntry*>(std::as_const(*this).find(index, subindex));
}

SdoAbort ObjectDictionary::locate(std::uint16_t index, std::uint8_t subindex) const noexcept {
  if (find(index, subindex)) return SdoAbort::none;
  auto it = std::lower_bound(entries_.begin(), entries_.end(), key(index, 0),
                             [](const ObjectEntry& e, std::uint32_t x) { return key(e) < x; });
  return (it != entries_.end() && it->index == index) ? SdoAbort::no_subindex : SdoAbort::no_object;
}

SdoAbort ObjectDictionary::read(std::uint16_t index, std::uint8_t subindex,
                                std::span<std::uint8_t> out, std::size_t& size) const noexcept {
  const ObjectEntry* e = find(index, subindex);
  if (!e) return locate(index, subindex);
  if (!readable(e->access)) return SdoAbort::read_of_write_only;
  size = e->size;
  std::copy_n(e->value.begin(), std::min<std::size_t>(e->size, out.size()), out.begin());
  return SdoAbort::none;
}

SdoAbort ObjectDictionary::checkWrite(const ObjectEntry& e,
                                      std::span<const std::uint8_t> data) const noexcept {
  if (!writable(e.access)) return SdoAbort::write_of_read_only;
  if (e.type == DataType::visible_string) {
    return data.size() > e.capacity ? SdoAbort::length_too_high : SdoAbort::none;
  }
  if (data.size() > e.capacity) return SdoAbort::length_too_high;
  if (data.size() < e.capacity) return SdoAbort::length_too_low;
  const std::int64_t v = decodeNumber(e.type, data);
  if (v > e.max) return SdoAbort::value_too_high;
  if (v < e.min) return SdoAbort::value_too_low;
  return SdoAbort::none;
}

SdoAbort ObjectDictionary::write(std::uint16_t index, std::uint8_t subindex,
                                 std::span<const std::uint8_t> data) noexcept {
  ObjectEntry* e = findMutable(index, subindex);
  if (!e) return locate(index, subindex);
  if (SdoAbort a = checkWrite(*e, data); a != SdoAbort::none) return a;
  if (observer_) {
    if (SdoAbort a = observer_->validateWrite(*e, data); a != SdoAbort::none) return a;
  }
  setRaw(*e, data);
  if (observer_) observer_->afterWrite(*e);
  return SdoAbort::none;
}

void ObjectDictionary::setRaw(ObjectEntry& e, std::span<const std::uint8_t> data) noexcept {
  const std::size_t n = std::min<std::size_t>(data.size(), e.capacity);
  std::copy_n(data.begin(), n, e.value.begin());
  e.size = static_cast<std::uint8_t>(e.type == DataType::visible_string ? n : e.capacity);
}

std::int64_t ObjectDictionary::get(std::uint16_t index, std::uint8_t subindex) const noexcept {
  const ObjectEntry* e = find(index, subindex);
  if (!e || e->type == DataType::visible_string) return 0;
  return decodeNumber(e->type, std::span(e->value.data(), e->size));
}

void ObjectDictionary::set(std::uint16_t index, std::uint8_t subindex,
                           std::int64_t value) noexcept {
  ObjectEntry* e = findMutable(index, subindex);
  if (!e || e->type == DataType::visible_string) return;
  encodeNumber(value, e->capacity, e->value.data());
}

void ObjectDictionary::restoreDefaults(std::uint16_t first, std::uint16_t last) noexcept {
  for (ObjectEntry& e : entries_) {
    if (e.index < first || e.index > last) continue;
    e.value = e.initial;
    e.size = e.initial_size;
  }
}

}  // namespace tt::drive_sim
