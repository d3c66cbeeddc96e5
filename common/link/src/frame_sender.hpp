// Private to tt_link: a bounded byte ring of encoded frames drained into one
// socket by asynchronous writes on the io_context thread. append() may be
// called from any thread; it copies or refuses, never blocks on the network
// and never grows the ring.
#pragma once

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <chrono>
#include <cstdint>
#include <functional>
#include <mutex>
#include <vector>

namespace tt::link::detail {

class FrameSender {
 public:
  /// `on_error` runs on the io thread when a write fails (the connection is gone).
  FrameSender(boost::asio::io_context& io, std::size_t capacity,
              std::function<void(const boost::system::error_code&)> on_error);

  /// Starts writing to `socket` (which must outlive the attachment). Clears the ring.
  void attach(boost::asio::ip::tcp::socket* socket);
  /// Stops writing and drops what is queued (disconnect).
  void detach();

  /// Queues one encoded frame; false if it does not fit or no socket is attached.
  bool append(const std::uint8_t* data, std::size_t size) noexcept;

  [[nodiscard]] std::size_t pending() const noexcept;
  [[nodiscard]] std::uint64_t bytesSent() const noexcept;

 private:
  void writeSome(std::uint64_t generation);

  boost::asio::io_context& io_;
  std::function<void(const boost::system::error_code&)> on_error_;
  mutable std::mutex mutex_;
  std::vector<std::uint8_t> ring_;
  std::size_t head_ = 0;
  std::size_t size_ = 0;
  bool writing_ = false;
  std::uint64_t generation_ = 0;  // bumped per attach/detach; stale writes ignore themselves
  boost::asio::ip::tcp::socket* socket_ = nullptr;
  static constexpr std::chrono::microseconds kDirectSendGap{50};
  std::chrono::steady_clock::time_point last_direct_{};
  std::uint64_t bytes_sent_ = 0;
};

}  // namespace tt::link::detail
