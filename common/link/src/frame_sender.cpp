#include "frame_sender.hpp"

#include <sys/socket.h>

#include <algorithm>
#include <boost/asio/post.hpp>
#include <boost/asio/write.hpp>
#include <cstring>

namespace tt::link::detail {

FrameSender::FrameSender(boost::asio::io_context& io, std::size_t capacity,
                         std::function<void(const boost::system::error_code&)> on_error)
    : io_(io), on_error_(std::move(on_error)), ring_(capacity) {}

void FrameSender::attach(boost::asio::ip::tcp::socket* socket) {
  std::lock_guard lock(mutex_);
  socket_ = socket;
  head_ = 0;
  size_ = 0;
  writing_ = false;
  ++generation_;
}

void FrameSender::detach() {
  attach(nullptr);
}

bool FrameSender::append(const std::uint8_t* data, std::size_t size) noexcept {
  bool kick = false;
  std::uint64_t generation = 0;
  {
    std::lock_guard lock(mutex_);
    if (socket_ == nullptr || ring_.size() - size_ < size) return false;
    const auto now = std::chrono::steady_clock::now();
    const bool sparse = now - last_direct_ > kDirectSendGap;
    if (!writing_ && size_ == 0 && sparse) {
      // Idle socket and sparse traffic: write straight from the caller's
      // thread, saving the hand-over to the io thread (a wake-up, most of the
      // latency). Dense traffic goes through the ring so the io thread writes
      // it in batches (one syscall per frame would cap the rate). The fd
      // stays open while we hold the mutex: closing detaches first.
      last_direct_ = now;
      const ssize_t n = ::send(socket_->native_handle(), data, size, MSG_DONTWAIT | MSG_NOSIGNAL);
      if (n == static_cast<ssize_t>(size)) {
        bytes_sent_ += size;
        return true;
      }
      if (n > 0) {
        bytes_sent_ += static_cast<std::size_t>(n);
        data += n;
        size -= static_cast<std::size_t>(n);
      }
      // EAGAIN, a partial write or an error: the io thread takes over (and
      // reports the error through the normal path).
    }
    const std::size_t tail = (head_ + size_) % ring_.size();
    const std::size_t first = std::min(size, ring_.size() - tail);
    std::memcpy(ring_.data() + tail, data, first);
    std::memcpy(ring_.data(), data + first, size - first);
    size_ += size;
    if (!writing_) {
      writing_ = true;
      kick = true;
      generation = generation_;
    }
  }
  if (kick) {
    try {
      boost::asio::post(io_, [this, generation] { writeSome(generation); });
    } catch (...) {
      // Only std::bad_alloc can come out of post(); the next append retries.
      std::lock_guard lock(mutex_);
      if (generation == generation_) writing_ = false;
    }
  }
  return true;
}

void FrameSender::writeSome(std::uint64_t generation) {
  const std::uint8_t* data = nullptr;
  std::size_t length = 0;
  boost::asio::ip::tcp::socket* socket = nullptr;
  {
    std::lock_guard lock(mutex_);
    if (generation != generation_ || socket_ == nullptr) return;
    if (size_ == 0) {
      writing_ = false;
      return;
    }
    data = ring_.data() + head_;
    length = std::min(size_, ring_.size() - head_);  // contiguous part; the rest next round
    socket = socket_;
  }
  boost::asio::async_write(
      *socket, boost::asio::buffer(data, length),
      [this, generation](const boost::system::error_code& ec, std::size_t written) {
        {
          std::lock_guard lock(mutex_);
          if (generation != generation_) return;
          if (ec) {
            writing_ = false;
          } else {
            head_ = (head_ + written) % ring_.size();
            size_ -= written;
            bytes_sent_ += written;
          }
        }
        if (ec) {
          on_error_(ec);
          return;
        }
        writeSome(generation);
      });
}

std::size_t FrameSender::pending() const noexcept {
  std::lock_guard lock(mutex_);
  return size_;
}

std::uint64_t FrameSender::bytesSent() const noexcept {
  std::lock_guard lock(mutex_);
  return bytes_sent_;
}

}  // namespace tt::link::detail
