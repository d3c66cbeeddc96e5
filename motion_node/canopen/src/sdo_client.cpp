#include "tt/canopen/sdo_client.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "tt/canopen/cob.hpp"

namespace tt::canopen {
namespace {

// Command specifiers (CiA 301 section 7.2.4.3).
constexpr std::uint8_t kCcsDownloadSegment = 0 << 5;
constexpr std::uint8_t kCcsInitiateDownload = 1 << 5;
constexpr std::uint8_t kCcsInitiateUpload = 2 << 5;
constexpr std::uint8_t kCcsUploadSegment = 3 << 5;
constexpr std::uint8_t kScsUploadSegment = 0;
constexpr std::uint8_t kScsDownloadSegment = 1;
constexpr std::uint8_t kScsInitiateUpload = 2;
constexpr std::uint8_t kScsInitiateDownload = 3;
constexpr std::uint8_t kAbort = 0x80;

class SdoCategory final : public std::error_category {
 public:
  [[nodiscard]] const char* name() const noexcept override { return "tt.sdo"; }
  [[nodiscard]] std::string message(int value) const override {
    switch (static_cast<SdoErrc>(value)) {
      case SdoErrc::timeout:
        return "SDO timeout: the drive did not answer";
      case SdoErrc::aborted:
        return "SDO transfer aborted by the drive";
      case SdoErrc::protocol:
        return "SDO protocol error: unexpected response";
      case SdoErrc::size_mismatch:
        return "SDO object size differs from the expected size";
      case SdoErrc::buffer_too_small:
        return "SDO upload larger than the buffer";
      case SdoErrc::bus:
        return "SDO request could not be sent on the bus";
    }
    return "unknown SDO error " + std::to_string(value);
  }
};

void putMux(can::Frame& f, std::uint16_t index, std::uint8_t sub) {
  can::putU16(&f.data[1], index);
  f.data[3] = sub;
}

bool sameMux(const can::Frame& f, std::uint16_t index, std::uint8_t sub) {
  return can::getU16(&f.data[1]) == index && f.data[3] == sub;
}

}  // namespace

const std::error_category& sdoCategory() noexcept {
  static const SdoCategory category;
  return category;
}

std::error_code make_error_code(SdoErrc e) noexcept {
  return {static_cast<int>(e), sdoCategory()};
}

std::string_view sdoAbortText(std::uint32_t code) noexcept {
  switch (code) {
    case 0x05030000:
      return "toggle bit not alternated";
    case 0x05040000:
      return "SDO protocol timed out";
    case 0x05040001:
      return "client/server command specifier not valid or unknown";
    case 0x05040002:
      return "invalid block size";
    case 0x05040003:
      return "invalid sequence number";
    case 0x05040004:
      return "CRC error";
    case 0x05040005:
      return "out of memory";
    case 0x06010000:
      return "unsupported access to an object";
    case 0x06010001:
      return "attempt to read a write only object";
    case 0x06010002:
      return "attempt to write a read only object";
    case 0x06020000:
      return "object does not exist in the object dictionary";
    case 0x06040041:
      return "object cannot be mapped to the PDO";
    case 0x06040042:
      return "the number and length of the objects to be mapped would exceed PDO length";
    case 0x06040043:
      return "general parameter incompatibility reason";
    case 0x06040047:
      return "general internal incompatibility in the device";
    case 0x06060000:
      return "access failed due to a hardware error";
    case 0x06070010:
      return "data type does not match, length of service parameter does not match";
    case 0x06070012:
      return "data type does not match, length of service parameter too high";
    case 0x06070013:
      return "data type does not match, length of service parameter too low";
    case 0x06090011:
      return "sub-index does not exist";
    case 0x06090030:
      return "invalid value for parameter (download only)";
    case 0x06090031:
      return "value of parameter written too high (download only)";
    case 0x06090032:
      return "value of parameter written too low (download only)";
    case 0x06090036:
      return "maximum value is less than minimum value";
    case 0x060A0023:
      return "resource not available: SDO connection";
    case 0x08000000:
      return "general error";
    case 0x08000020:
      return "data cannot be transferred or stored to the application";
    case 0x08000021:
      return "data cannot be transferred or stored to the application because of local control";
    case 0x08000022:
      return "data cannot be transferred or stored to the application because of the present "
             "device state";
    case 0x08000023:
      return "object dictionary dynamic generation fails or no object dictionary is present";
    case 0x08000024:
      return "no data available";
    default:
      return "unknown abort code";
  }
}

void SdoClient::noteError(std::uint16_t index, std::uint8_t sub, const char* op,
                          const std::string& what) {
  last_error_ = fmt::format("node {} SDO {} 0x{:04X}:{:02X} {}", node_, op, index, sub, what);
}

void SdoClient::sendAbort(std::uint16_t index, std::uint8_t sub, std::uint32_t code) noexcept {
  can::Frame f = can::Frame::make(cob::sdoRx(node_), {kAbort, 0, 0, 0, 0, 0, 0, 0});
  putMux(f, index, sub);
  can::putU32(&f.data[4], code);
  (void)bus_.send(f);
}

std::error_code SdoClient::protocolError(std::uint16_t index, std::uint8_t sub, const char* op,
                                         std::uint32_t code, const std::string& what) {
  sendAbort(index, sub, code);
  noteError(index, sub, op, what);
  return SdoErrc::protocol;
}

std::error_code SdoClient::request(const can::Frame& req, can::Frame& resp, std::uint16_t index,
                                   std::uint8_t sub, const char* op) {
  if (auto ec = bus_.send(req)) {
    noteError(index, sub, op, "could not be sent: " + ec.message());
    return SdoErrc::bus;
  }
  const Nanos deadline = monotonicNow() + timeout_;
  for (;;) {
    // After the deadline, still look at what is queued (poll) before giving up.
    const Nanos left = std::max<Nanos>(deadline - monotonicNow(), 0);
    can::Frame f;
    const std::error_code ec = bus_.receive(f, left);
    if (ec == can::BusErrc::timeout || ec == can::BusErrc::closed) break;
    if (ec) {  // error frames: keep waiting for the answer until the deadline
      if (left == 0) break;
      continue;
    }
    if (f.id == cob::sdoTx(node_) && !f.extended && !f.rtr) {
      if (f.dlc != 8) {
        return protocolError(index, sub, op, abort_code::kBadCommand,
                             fmt::format("got a response of {} bytes, not 8", f.dlc));
      }
      resp = f;
      return {};
    }
    if (other_) other_(f);
  }
  sendAbort(index, sub, abort_code::kTimeout);
  noteError(index, sub, op,
            fmt::format("timed out after {:.0f} ms without a response", toSeconds(timeout_) * 1e3));
  return SdoErrc::timeout;
}

std::error_code SdoClient::checkAbort(const can::Frame& resp, std::uint16_t index, std::uint8_t sub,
                                      const char* op) {
  if (resp.data[0] != kAbort) return {};
  last_abort_ = can::getU32(&resp.data[4]);
  noteError(
      index, sub, op,
      fmt::format("aborted by the drive: 0x{:08X} ({})", last_abort_, sdoAbortText(last_abort_)));
  return SdoErrc::aborted;
}

std::error_code SdoClient::download(std::uint16_t index, std::uint8_t sub,
                                    std::span<const std::uint8_t> data) {
  static constexpr const char* kOp = "write";
  last_abort_ = 0;
  can::Frame req = can::Frame::make(cob::sdoRx(node_), {0, 0, 0, 0, 0, 0, 0, 0});
  putMux(req, index, sub);
  const bool expedited = data.size() <= 4 && !data.empty();
  if (expedited) {
    // e = 1, s = 1, n = number of unused bytes in 4..7.
    req.data[0] = static_cast<std::uint8_t>(kCcsInitiateDownload | ((4 - data.size()) << 2) | 0x3);
    std::copy(data.begin(), data.end(), req.data.begin() + 4);
  } else {
    req.data[0] = kCcsInitiateDownload | 0x1;  // segmented, size indicated
    can::putU32(&req.data[4], static_cast<std::uint32_t>(data.size()));
  }
  can::Frame resp;
  if (auto ec = request(req, resp, index, sub, kOp)) return ec;
  if (auto ec = checkAbort(resp, index, sub, kOp)) return ec;
  if ((resp.data[0] >> 5) != kScsInitiateDownload || !sameMux(resp, index, sub)) {
    return protocolError(index, sub, kOp, abort_code::kBadCommand,
                         fmt::format("unexpected initiate response 0x{:02X}", resp.data[0]));
  }
  if (expedited) return {};
  std::uint8_t toggle = 0;
  for (std::size_t pos = 0; pos < data.size();) {
    const std::size_t chunk = std::min<std::size_t>(7, data.size() - pos);
    const bool last = pos + chunk == data.size();
    can::Frame seg = can::Frame::make(cob::sdoRx(node_), {0, 0, 0, 0, 0, 0, 0, 0});
    seg.data[0] = static_cast<std::uint8_t>(kCcsDownloadSegment | (toggle << 4) |
                                            ((7 - chunk) << 1) | (last ? 1 : 0));
    std::copy_n(data.begin() + static_cast<std::ptrdiff_t>(pos), chunk, seg.data.begin() + 1);
    if (auto ec = request(seg, resp, index, sub, kOp)) return ec;
    if (auto ec = checkAbort(resp, index, sub, kOp)) return ec;
    if ((resp.data[0] >> 5) != kScsDownloadSegment) {
      return protocolError(index, sub, kOp, abort_code::kBadCommand,
                           fmt::format("unexpected segment response 0x{:02X}", resp.data[0]));
    }
    if (((resp.data[0] >> 4) & 1) != toggle) {
      return protocolError(index, sub, kOp, abort_code::kToggleBit,
                           "segment response toggle bit not alternated");
    }
    toggle ^= 1;
    pos += chunk;
  }
  return {};
}

std::error_code SdoClient::upload(std::uint16_t index, std::uint8_t sub,
                                  std::span<std::uint8_t> out, std::size_t& size) {
  static constexpr const char* kOp = "read";
  last_abort_ = 0;
  size = 0;
  can::Frame req = can::Frame::make(cob::sdoRx(node_), {kCcsInitiateUpload, 0, 0, 0, 0, 0, 0, 0});
  putMux(req, index, sub);
  can::Frame resp;
  if (auto ec = request(req, resp, index, sub, kOp)) return ec;
  if (auto ec = checkAbort(resp, index, sub, kOp)) return ec;
  const std::uint8_t cmd = resp.data[0];
  if ((cmd >> 5) != kScsInitiateUpload || !sameMux(resp, index, sub)) {
    return protocolError(index, sub, kOp, abort_code::kBadCommand,
                         fmt::format("unexpected initiate response 0x{:02X}", cmd));
  }
  const bool expedited = (cmd & 0x2) != 0;
  const bool size_indicated = (cmd & 0x1) != 0;
  if (expedited) {
    const std::size_t n = size_indicated ? 4 - ((cmd >> 2) & 0x3) : 4;
    if (n > out.size()) {
      noteError(index, sub, kOp, fmt::format("object has {} bytes, buffer {}", n, out.size()));
      return SdoErrc::buffer_too_small;
    }
    std::copy_n(resp.data.begin() + 4, n, out.begin());
    size = n;
    return {};
  }
  const std::size_t announced = size_indicated ? can::getU32(&resp.data[4]) : 0;
  if (size_indicated && announced > out.size()) {
    sendAbort(index, sub, 0x05040005);  // out of memory
    noteError(index, sub, kOp,
              fmt::format("object has {} bytes, buffer {}", announced, out.size()));
    return SdoErrc::buffer_too_small;
  }
  std::uint8_t toggle = 0;
  for (;;) {
    can::Frame seg = can::Frame::make(
        cob::sdoRx(node_),
        {static_cast<std::uint8_t>(kCcsUploadSegment | (toggle << 4)), 0, 0, 0, 0, 0, 0, 0});
    if (auto ec = request(seg, resp, index, sub, kOp)) return ec;
    if (auto ec = checkAbort(resp, index, sub, kOp)) return ec;
    const std::uint8_t c = resp.data[0];
    if ((c >> 5) != kScsUploadSegment) {
      return protocolError(index, sub, kOp, abort_code::kBadCommand,
                           fmt::format("unexpected segment response 0x{:02X}", c));
    }
    if (((c >> 4) & 1) != toggle) {
      return protocolError(index, sub, kOp, abort_code::kToggleBit,
                           "segment toggle bit not alternated");
    }
    const std::size_t n = 7 - ((c >> 1) & 0x7);
    if (size + n > out.size()) {
      sendAbort(index, sub, 0x05040005);
      noteError(index, sub, kOp, fmt::format("object exceeds the buffer of {} bytes", out.size()));
      return SdoErrc::buffer_too_small;
    }
    std::copy_n(resp.data.begin() + 1, n, out.begin() + static_cast<std::ptrdiff_t>(size));
    size += n;
    toggle ^= 1;
    if (c & 0x1) break;
  }
  if (size_indicated && size != announced) {
    noteError(index, sub, kOp, fmt::format("received {} bytes, announced {}", size, announced));
    return SdoErrc::size_mismatch;
  }
  return {};
}

}  // namespace tt::canopen
