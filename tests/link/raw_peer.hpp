// Test helper: a blocking TCP peer speaking raw frames, to play a misbehaving
// producer or consumer against the real link code.
#pragma once

#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "tt/v1/link.pb.h"
#include "tt/wire/framing.hpp"

namespace tt::testing {

class RawPeer {
 public:
  RawPeer() = default;
  explicit RawPeer(int fd) : fd_(fd) {}
  ~RawPeer() { close(); }
  RawPeer(const RawPeer&) = delete;
  RawPeer& operator=(const RawPeer&) = delete;
  RawPeer(RawPeer&& o) noexcept : fd_(o.fd_) { o.fd_ = -1; }

  /// Connects to an IPv4 address; `source` binds the local address first.
  bool connect(const std::string& address, std::uint16_t port, const std::string& source = "") {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    if (fd_ < 0) return false;
    if (!source.empty()) {
      sockaddr_in local{};
      local.sin_family = AF_INET;
      ::inet_pton(AF_INET, source.c_str(), &local.sin_addr);
      if (::bind(fd_, reinterpret_cast<sockaddr*>(&local), sizeof local) != 0) return false;
    }
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(port);
    ::inet_pton(AF_INET, address.c_str(), &addr.sin_addr);
    return ::connect(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0;
  }

  bool sendBytes(std::span<const std::uint8_t> bytes) {
    std::size_t done = 0;
    while (done < bytes.size()) {
      const auto n = ::send(fd_, bytes.data() + done, bytes.size() - done, MSG_NOSIGNAL);
      if (n <= 0) return false;
      done += static_cast<std::size_t>(n);
    }
    return true;
  }
  bool send(const tt::v1::Envelope& env) {
    std::vector<std::uint8_t> frame;
    return tt::wire::appendFrame(env, frame) && sendBytes(frame);
  }
  bool sendHello(std::uint32_t version, tt::v1::Role role, const std::string& name) {
    tt::v1::Envelope env;
    env.mutable_hello()->set_schema_version(version);
    env.mutable_hello()->set_role(role);
    env.mutable_hello()->set_node_name(name);
    return send(env);
  }

  /// Next frame within timeout_ms; nullopt on timeout, EOF or error (see eof()).
  std::optional<tt::v1::Envelope> receive(int timeout_ms = 2000) {
    std::span<const std::uint8_t> payload;
    while (true) {
      std::span<const std::uint8_t> input(pending_.data() + consumed_, pending_.size() - consumed_);
      const auto before = input.size();
      const auto status = decoder_.next(input, payload);
      consumed_ += before - input.size();
      if (status == tt::wire::DecodeStatus::kFrame) {
        tt::v1::Envelope env;
        if (!env.ParseFromArray(payload.data(), static_cast<int>(payload.size()))) {
          return std::nullopt;
        }
        return env;
      }
      if (status != tt::wire::DecodeStatus::kNeedMore) return std::nullopt;
      pending_.clear();
      consumed_ = 0;
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, timeout_ms) <= 0) return std::nullopt;
      std::uint8_t buf[4096];
      const auto n = ::recv(fd_, buf, sizeof buf, 0);
      if (n <= 0) {
        eof_ = true;
        return std::nullopt;
      }
      pending_.assign(buf, buf + n);
    }
  }
  /// Reads frames until one of `kind` arrives (others are skipped).
  std::optional<tt::v1::Envelope> receiveKind(tt::v1::Envelope::PayloadCase kind,
                                              int timeout_ms = 2000) {
    for (int i = 0; i < 1000; ++i) {
      auto env = receive(timeout_ms);
      if (!env) return std::nullopt;
      if (env->payload_case() == kind) return env;
    }
    return std::nullopt;
  }
  /// True once the peer closed (after a receive() returned nullopt).
  bool waitClosed(int timeout_ms = 3000) {
    for (int i = 0; i < 10000 && !eof_; ++i) {
      if (!receive(timeout_ms) && !eof_) return false;
    }
    return eof_;
  }
  [[nodiscard]] bool eof() const { return eof_; }
  [[nodiscard]] int fd() const { return fd_; }
  void close() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }

 private:
  int fd_ = -1;
  tt::wire::FrameDecoder decoder_;
  std::vector<std::uint8_t> pending_;
  std::size_t consumed_ = 0;
  bool eof_ = false;
};

/// A listening socket on 127.0.0.1 with an ephemeral port, accepting one peer.
class RawListener {
 public:
  RawListener() {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    int one = 1;
    ::setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr);
    ::listen(fd_, 4);
    socklen_t len = sizeof addr;
    ::getsockname(fd_, reinterpret_cast<sockaddr*>(&addr), &len);
    port_ = ntohs(addr.sin_port);
  }
  ~RawListener() { ::close(fd_); }
  [[nodiscard]] std::uint16_t port() const { return port_; }
  /// Accepts one connection within timeout_ms (fd -1 on timeout).
  RawPeer accept(int timeout_ms = 3000) {
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, timeout_ms) <= 0) return RawPeer(-1);
    return RawPeer(::accept(fd_, nullptr, nullptr));
  }

 private:
  int fd_ = -1;
  std::uint16_t port_ = 0;
};

}  // namespace tt::testing
