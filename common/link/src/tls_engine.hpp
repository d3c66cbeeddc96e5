// Private to tt_link: one TLS 1.3 connection as a byte transformer. The
// socket stays a plain tcp::socket; the caller feeds the bytes it read and
// sends the bytes this produces. That lets the producer encrypt and send on
// the publishing thread (the latency path, as for plaintext) while the I/O
// thread decrypts, both under the caller's lock.
//
// OpenSSL runs the handshake (certificates, key exchange) over a BIO pair.
// Once it is done, the application-data records (RFC 8446 section 5.2,
// TLS_AES_128_GCM_SHA256) are sealed and opened here with preallocated
// EVP contexts from the traffic secrets OpenSSL hands out, because
// OpenSSL 3.0's own record writer allocates on every record (crypto/packet.c
// WPACKET sub-packets) and the per-message path must not. Not thread-safe;
// noexcept except the constructor.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "tt/link/tls_config.hpp"

using SSL = struct ssl_st;
using SSL_CTX = struct ssl_ctx_st;
using BIO = struct bio_st;
using EVP_CIPHER_CTX = struct evp_cipher_ctx_st;

namespace tt::link::detail {

/// Sets what TlsEngine needs on a context: the one cipher suite it seals
/// records with, and the capture of the traffic secrets. Start-up only;
/// false if OpenSSL refuses.
bool prepareContextForEngine(SSL_CTX* context) noexcept;

enum class TlsStatus : std::uint8_t {
  kOk,             ///< progress (or nothing to do); call again with more input
  kHandshakeDone,  ///< just finished the handshake: check the peer, then send
  kClosed,         ///< the peer sent close_notify
  kFailed,         ///< see failure()
};

class TlsEngine {
 public:
  /// `buffer_bytes`: each direction's BIO buffer; must hold the ciphertext of
  /// the largest message sent. Throws std::runtime_error if OpenSSL cannot
  /// allocate the connection.
  TlsEngine(SSL_CTX* context, bool server, std::size_t buffer_bytes);
  ~TlsEngine();
  TlsEngine(const TlsEngine&) = delete;
  TlsEngine& operator=(const TlsEngine&) = delete;

  /// Client: produces the ClientHello (then takeOutput()).
  TlsStatus start() noexcept;
  /// Feeds network bytes (`consumed` of them fit), advances the handshake or
  /// decrypts into `plain` (`produced` bytes). Call again until a call
  /// neither consumes nor produces anything.
  TlsStatus receive(std::span<const std::uint8_t> cipher, std::span<std::uint8_t> plain,
                    std::size_t& consumed, std::size_t& produced) noexcept;
  /// Encrypts one message; false if not connected or the buffer cannot hold it.
  bool send(const std::uint8_t* data, std::size_t size) noexcept;
  /// Network bytes waiting to be sent, and taking them.
  [[nodiscard]] std::size_t pendingOutput() const noexcept;
  std::size_t takeOutput(std::uint8_t* out, std::size_t capacity) noexcept;
  /// Upper bound of the ciphertext of a `plain_size` byte message.
  static std::size_t cipherBound(std::size_t plain_size) noexcept;

  /// For the key capture callback.
  void onSecret(bool client, const std::uint8_t* secret, std::size_t size) noexcept;

  [[nodiscard]] bool handshakeDone() const noexcept { return handshake_done_; }
  [[nodiscard]] std::optional<Fingerprint> peerFingerprint() const;
  /// Why the handshake or a record failed ("" before a failure).
  [[nodiscard]] const std::string& failure() const noexcept { return failure_; }

 private:
  TlsStatus fail(int ssl_error, int ret) noexcept;
  TlsStatus failWith(const char* why) noexcept;
  TlsStatus stepHandshake() noexcept;
  TlsStatus finishHandshake() noexcept;
  TlsStatus openRecords(std::span<std::uint8_t> plain, std::size_t& produced) noexcept;
  void nonce(const std::array<std::uint8_t, 12>& iv, std::uint64_t sequence,
             std::uint8_t* out) const noexcept;

  using Secret = std::array<std::uint8_t, 32>;
  Secret client_secret_{}, server_secret_{};
  bool have_client_secret_ = false, have_server_secret_ = false;
  bool records_ = false;  // the handshake is over: records are ours
  EVP_CIPHER_CTX* seal_ = nullptr;
  EVP_CIPHER_CTX* open_ = nullptr;
  std::array<std::uint8_t, 12> write_iv_{}, read_iv_{};
  std::uint64_t write_sequence_ = 0, read_sequence_ = 0;
  std::vector<std::uint8_t> in_;  // received record bytes not yet opened
  std::size_t in_size_ = 0;
  std::vector<std::uint8_t> out_;  // sealed records not yet taken
  std::size_t out_head_ = 0, out_size_ = 0;

  SSL* ssl_ = nullptr;
  BIO* network_ = nullptr;  // our end of the pair; the SSL owns the other
  bool server_;
  bool handshake_done_ = false;
  bool first_byte_seen_ = false;
  bool failed_ = false;
  std::string failure_;
};

}  // namespace tt::link::detail
