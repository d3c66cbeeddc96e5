#include "tt/drive_sim/sdo_server.hpp"

#include <algorithm>

namespace tt::drive_sim {

namespace {

std::uint16_t indexOf(const SdoData& d) noexcept {
  return static_cast<std::uint16_t>(d[1] | (d[2] << 8));
}

void putIndex(SdoData& d, std::uint16_t index, std::uint8_t subindex) noexcept {
  d[1] = static_cast<std::uint8_t>(index);
  d[2] = static_cast<std::uint8_t>(index >> 8);
  d[3] = subindex;
}

std::uint32_t getU32(const std::uint8_t* p) noexcept {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}

void putU32(std::uint8_t* p, std::uint32_t v) noexcept {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}

}  // namespace

SdoData SdoServer::abortFrame(std::uint16_t index, std::uint8_t subindex, SdoAbort code) noexcept {
  SdoData d{};
  d[0] = 0x80;
  putIndex(d, index, subindex);
  putU32(&d[4], static_cast<std::uint32_t>(code));
  return d;
}

bool SdoServer::abort(SdoAbort code, SdoData& resp) noexcept {
  resp = abortFrame(index_, subindex_, code);
  mode_ = Mode::idle;
  return true;
}

bool SdoServer::handle(std::span<const std::uint8_t> request, Nanos now,
                       SdoData& response) noexcept {
  if (request.empty()) return false;  // nothing to answer to
  // CiA 301 requires DLC 8; shorter requests are read with zero padding.
  SdoData req{};
  std::copy_n(request.begin(), std::min<std::size_t>(request.size(), 8), req.begin());
  last_request_ = now;
  switch (req[0] >> 5) {
    case 0:
      return downloadSegment(req, response);
    case 1:
      return downloadInitiate(req, response);
    case 2:
      return uploadInitiate(req, response);
    case 3:
      return uploadSegment(req, response);
    case 4:  // abort from the client: no answer
      mode_ = Mode::idle;
      return false;
    default:  // block upload/download (5, 6) and the reserved 7
      index_ = indexOf(req);
      subindex_ = req[3];
      return abort(SdoAbort::bad_command, response);
  }
}

bool SdoServer::poll(Nanos now, SdoData& response) noexcept {
  if (mode_ == Mode::idle || now - last_request_ < timeout_) return false;
  return abort(SdoAbort::timed_out, response);
}

bool SdoServer::downloadInitiate(const SdoData& req, SdoData& resp) noexcept {
  index_ = indexOf(req);
  subindex_ = req[3];
  mode_ = Mode::idle;  // a new initiate ends any transfer in progress
  const bool expedited = (req[0] & 0x02) != 0;
  const bool size_indicated = (req[0] & 0x01) != 0;
  const ObjectEntry* entry = od_.find(index_, subindex_);
  if (!entry) return abort(od_.locate(index_, subindex_), resp);
  if (expedited) {
    std::size_t n = 4;
    if (size_indicated) {
      n = 4 - ((req[0] >> 2) & 0x03);
    } else if (entry->type != DataType::visible_string) {
      n = entry->capacity;  // unspecified size: the object's own
    }
    if (SdoAbort a = od_.write(index_, subindex_, std::span(&req[4], n)); a != SdoAbort::none) {
      return abort(a, resp);
    }
  } else {
    // Segmented: refuse early what cannot succeed, before any data moves.
    if (entry->access != Access::rw && entry->access != Access::wo) {
      return abort(SdoAbort::write_of_read_only, resp);
    }
    size_indicated_ = size_indicated;
    size_ = size_indicated ? getU32(&req[4]) : 0;
    if (size_indicated && size_ > entry->capacity) return abort(SdoAbort::length_too_high, resp);
    offset_ = 0;
    toggle_ = 0;
    mode_ = Mode::downloading;
  }
  resp = SdoData{};
  resp[0] = 0x60;
  putIndex(resp, index_, subindex_);
  return true;
}

bool SdoServer::downloadSegment(const SdoData& req, SdoData& resp) noexcept {
  if (mode_ != Mode::downloading) return abort(SdoAbort::bad_command, resp);
  const std::uint8_t toggle = (req[0] >> 4) & 0x01;
  if (toggle != toggle_) return abort(SdoAbort::toggle_not_alternated, resp);
  const std::size_t n = 7 - ((req[0] >> 1) & 0x07);
  const bool last = (req[0] & 0x01) != 0;
  if (offset_ + n > buffer_.size()) return abort(SdoAbort::length_too_high, resp);
  std::copy_n(&req[1], n, buffer_.begin() + static_cast<std::ptrdiff_t>(offset_));
  offset_ += n;
  if (last) {
    if (size_indicated_ && offset_ != size_) return abort(SdoAbort::length_mismatch, resp);
    if (SdoAbort a = od_.write(index_, subindex_, std::span(buffer_.data(), offset_));
        a != SdoAbort::none) {
      return abort(a, resp);
    }
    mode_ = Mode::idle;
  }
  resp = SdoData{};
  resp[0] = static_cast<std::uint8_t>(0x20 | (toggle << 4));
  toggle_ ^= 1;
  return true;
}

bool SdoServer::uploadInitiate(const SdoData& req, SdoData& resp) noexcept {
  index_ = indexOf(req);
  subindex_ = req[3];
  mode_ = Mode::idle;
  std::size_t size = 0;
  if (SdoAbort a = od_.read(index_, subindex_, buffer_, size); a != SdoAbort::none) {
    return abort(a, resp);
  }
  resp = SdoData{};
  putIndex(resp, index_, subindex_);
  if (size >= 1 && size <= 4) {
    resp[0] = static_cast<std::uint8_t>(0x43 | ((4 - size) << 2));
    std::copy_n(buffer_.begin(), size, &resp[4]);
    return true;
  }
  // Longer values (and the empty string, which expedited cannot express).
  resp[0] = 0x41;
  putU32(&resp[4], static_cast<std::uint32_t>(size));
  size_ = size;
  offset_ = 0;
  toggle_ = 0;
  mode_ = Mode::uploading;
  return true;
}

bool SdoServer::uploadSegment(const SdoData& req, SdoData& resp) noexcept {
  if (mode_ != Mode::uploading) return abort(SdoAbort::bad_command, resp);
  const std::uint8_t toggle = (req[0] >> 4) & 0x01;
  if (toggle != toggle_) return abort(SdoAbort::toggle_not_alternated, resp);
  const std::size_t n = std::min<std::size_t>(7, size_ - offset_);
  const bool last = offset_ + n == size_;
  resp = SdoData{};
  resp[0] = static_cast<std::uint8_t>((toggle << 4) | ((7 - n) << 1) | (last ? 1 : 0));
  std::copy_n(buffer_.begin() + static_cast<std::ptrdiff_t>(offset_), n, &resp[1]);
  offset_ += n;
  toggle_ ^= 1;
  if (last) mode_ = Mode::idle;
  return true;
}

}  // namespace tt::drive_sim
