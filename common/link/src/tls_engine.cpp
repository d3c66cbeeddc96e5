#include "tls_engine.hpp"

#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/hmac.h>
#include <openssl/ssl.h>
#include <openssl/x509.h>

#include <algorithm>
#include <climits>
#include <cstring>
#include <stdexcept>
#include <string_view>

namespace tt::link::detail {

namespace {
constexpr std::uint8_t kHandshakeRecord = 22;
constexpr std::uint8_t kAlertRecord = 21;
constexpr std::uint8_t kApplicationData = 23;
constexpr std::size_t kHeaderBytes = 5;
constexpr std::size_t kTagBytes = 16;
constexpr std::size_t kMaxRecordPlain = 16384;
constexpr std::size_t kMaxRecordBody = kMaxRecordPlain + 256;          // RFC 8446 5.2 limit
constexpr std::size_t kRecordOverhead = kHeaderBytes + 1 + kTagBytes;  // + content type, tag
constexpr std::size_t kKeyBytes = 16;                                  // AES-128-GCM

int clampInt(std::size_t n) {
  return static_cast<int>(std::min<std::size_t>(n, INT_MAX));
}

int engineIndex() {
  static const int index = SSL_get_ex_new_index(0, nullptr, nullptr, nullptr, nullptr);
  return index;
}

int hexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// OpenSSL reports each TLS 1.3 secret as an NSS key log line:
// "CLIENT_TRAFFIC_SECRET_0 <client random> <secret>", hex.
void captureSecret(const SSL* ssl, const char* line) {
  auto* engine = static_cast<TlsEngine*>(SSL_get_ex_data(ssl, engineIndex()));
  if (engine == nullptr) return;
  const std::string_view text(line);
  const bool client = text.starts_with("CLIENT_TRAFFIC_SECRET_0 ");
  if (!client && !text.starts_with("SERVER_TRAFFIC_SECRET_0 ")) return;
  const auto last_space = text.rfind(' ');
  const std::string_view hex = text.substr(last_space + 1);
  std::array<std::uint8_t, 64> secret{};
  if (hex.size() % 2 != 0 || hex.size() / 2 > secret.size()) return;
  for (std::size_t i = 0; i < hex.size() / 2; ++i) {
    const int hi = hexValue(hex[2 * i]);
    const int lo = hexValue(hex[2 * i + 1]);
    if (hi < 0 || lo < 0) return;
    secret[i] = static_cast<std::uint8_t>(hi * 16 + lo);
  }
  engine->onSecret(client, secret.data(), hex.size() / 2);
}

// HKDF-Expand-Label (RFC 8446 7.1) with SHA-256, for outputs of one block.
bool expandLabel(const std::array<std::uint8_t, 32>& secret, std::string_view label,
                 std::uint8_t* out, std::size_t length) {
  std::array<std::uint8_t, 64> info{};
  std::size_t n = 0;
  info[n++] = 0;
  info[n++] = static_cast<std::uint8_t>(length);
  const std::string_view prefix = "tls13 ";
  info[n++] = static_cast<std::uint8_t>(prefix.size() + label.size());
  std::memcpy(info.data() + n, prefix.data(), prefix.size());
  n += prefix.size();
  std::memcpy(info.data() + n, label.data(), label.size());
  n += label.size();
  info[n++] = 0;  // empty context
  info[n++] = 1;  // HKDF-Expand's block counter
  std::array<std::uint8_t, EVP_MAX_MD_SIZE> block{};
  unsigned int block_length = 0;
  if (HMAC(EVP_sha256(), secret.data(), static_cast<int>(secret.size()), info.data(), n,
           block.data(), &block_length) == nullptr ||
      block_length < length) {
    return false;
  }
  std::memcpy(out, block.data(), length);
  return true;
}
}  // namespace

bool prepareContextForEngine(SSL_CTX* context) noexcept {
  SSL_CTX_set_keylog_callback(context, captureSecret);
  return SSL_CTX_set_ciphersuites(context, "TLS_AES_128_GCM_SHA256") == 1;
}

TlsEngine::TlsEngine(SSL_CTX* context, bool server, std::size_t buffer_bytes)
    : in_(2 * (kHeaderBytes + kMaxRecordBody)),
      out_(std::max(buffer_bytes, cipherBound(kMaxRecordPlain))),
      server_(server) {
  ssl_ = SSL_new(context);
  seal_ = EVP_CIPHER_CTX_new();
  open_ = EVP_CIPHER_CTX_new();
  BIO* internal = nullptr;
  if (ssl_ == nullptr || seal_ == nullptr || open_ == nullptr ||
      BIO_new_bio_pair(&internal, buffer_bytes, &network_, buffer_bytes) != 1 ||
      SSL_set_ex_data(ssl_, engineIndex(), this) != 1) {
    if (internal != nullptr) BIO_free(internal);
    if (network_ != nullptr) BIO_free(network_);
    SSL_free(ssl_);
    EVP_CIPHER_CTX_free(seal_);
    EVP_CIPHER_CTX_free(open_);
    ERR_clear_error();
    throw std::runtime_error("link TLS: cannot allocate a connection");
  }
  SSL_set_bio(ssl_, internal, internal);
  if (server) {
    SSL_set_accept_state(ssl_);
  } else {
    SSL_set_connect_state(ssl_);
  }
}

TlsEngine::~TlsEngine() {
  SSL_free(ssl_);  // frees the internal BIO
  BIO_free(network_);
  EVP_CIPHER_CTX_free(seal_);
  EVP_CIPHER_CTX_free(open_);
}

void TlsEngine::onSecret(bool client, const std::uint8_t* secret, std::size_t size) noexcept {
  if (size != client_secret_.size()) return;  // not the SHA-256 suite
  auto& target = client ? client_secret_ : server_secret_;
  std::memcpy(target.data(), secret, size);
  (client ? have_client_secret_ : have_server_secret_) = true;
}

TlsStatus TlsEngine::start() noexcept {
  return stepHandshake();
}

// One step of the handshake with what the network BIO holds: done, waiting
// for the peer, or failed.
TlsStatus TlsEngine::stepHandshake() noexcept {
  ERR_clear_error();
  const int r = SSL_do_handshake(ssl_);
  if (r == 1) return finishHandshake();
  const int e = SSL_get_error(ssl_, r);
  if (e == SSL_ERROR_WANT_READ || e == SSL_ERROR_WANT_WRITE) return TlsStatus::kOk;
  return fail(e, r);
}

TlsStatus TlsEngine::finishHandshake() noexcept {
  if (!have_client_secret_ || !have_server_secret_ || SSL_has_pending(ssl_) == 1) {
    return failWith("TLS handshake finished without usable traffic secrets");
  }
  std::array<std::uint8_t, kKeyBytes> write_key{}, read_key{};
  const auto& mine = server_ ? server_secret_ : client_secret_;
  const auto& theirs = server_ ? client_secret_ : server_secret_;
  if (!expandLabel(mine, "key", write_key.data(), write_key.size()) ||
      !expandLabel(mine, "iv", write_iv_.data(), write_iv_.size()) ||
      !expandLabel(theirs, "key", read_key.data(), read_key.size()) ||
      !expandLabel(theirs, "iv", read_iv_.data(), read_iv_.size()) ||
      EVP_EncryptInit_ex(seal_, EVP_aes_128_gcm(), nullptr, write_key.data(), nullptr) != 1 ||
      EVP_DecryptInit_ex(open_, EVP_aes_128_gcm(), nullptr, read_key.data(), nullptr) != 1) {
    return failWith("cannot derive the record keys");
  }
  // Bytes the peer sent after its last handshake record are still in the
  // pair (OpenSSL reads record by record): they are records for us now.
  BIO* pending = SSL_get_rbio(ssl_);
  int n = 0;
  while (in_size_ < in_.size() &&
         (n = BIO_read(pending, in_.data() + in_size_, clampInt(in_.size() - in_size_))) > 0) {
    in_size_ += static_cast<std::size_t>(n);
  }
  handshake_done_ = true;
  records_ = true;
  return TlsStatus::kHandshakeDone;
}

TlsStatus TlsEngine::receive(std::span<const std::uint8_t> cipher, std::span<std::uint8_t> plain,
                             std::size_t& consumed, std::size_t& produced) noexcept {
  consumed = 0;
  produced = 0;
  if (failed_) return TlsStatus::kFailed;
  if (records_) {
    consumed = std::min(cipher.size(), in_.size() - in_size_);
    std::memcpy(in_.data() + in_size_, cipher.data(), consumed);
    in_size_ += consumed;
    return openRecords(plain, produced);
  }
  if (!cipher.empty()) {
    if (server_ && !first_byte_seen_ && cipher[0] != kHandshakeRecord) {
      return failWith("not a TLS handshake (plaintext to the TLS port?)");
    }
    first_byte_seen_ = true;
    const int n = BIO_write(network_, cipher.data(), clampInt(cipher.size()));
    if (n > 0) consumed = static_cast<std::size_t>(n);
  }
  return stepHandshake();
}

void TlsEngine::nonce(const std::array<std::uint8_t, 12>& iv, std::uint64_t sequence,
                      std::uint8_t* out) const noexcept {
  std::memcpy(out, iv.data(), iv.size());
  for (std::size_t i = 0; i < 8; ++i) {
    out[iv.size() - 1 - i] ^= static_cast<std::uint8_t>(sequence >> (8 * i));
  }
}

TlsStatus TlsEngine::openRecords(std::span<std::uint8_t> plain, std::size_t& produced) noexcept {
  std::size_t pos = 0;
  TlsStatus status = TlsStatus::kOk;
  while (in_size_ - pos >= kHeaderBytes) {
    const std::uint8_t* header = in_.data() + pos;
    const std::size_t length = (std::size_t{header[3]} << 8) | header[4];
    if (header[0] != kApplicationData || header[1] != 3 || length < kTagBytes + 1 ||
        length > kMaxRecordBody) {
      return failWith("malformed TLS record");
    }
    if (in_size_ - pos < kHeaderBytes + length) break;  // the rest comes with the next read
    const std::size_t body = length - kTagBytes;        // inner plaintext and content type
    if (plain.size() - produced < body) break;          // the caller comes back with room
    std::array<std::uint8_t, 12> iv{};
    nonce(read_iv_, read_sequence_, iv.data());
    std::uint8_t* out = plain.data() + produced;
    int n = 0;
    const bool opened =
        EVP_DecryptInit_ex(open_, nullptr, nullptr, nullptr, iv.data()) == 1 &&
        EVP_DecryptUpdate(open_, nullptr, &n, header, kHeaderBytes) == 1 &&
        EVP_DecryptUpdate(open_, out, &n, header + kHeaderBytes, static_cast<int>(body)) == 1 &&
        EVP_CIPHER_CTX_ctrl(open_, EVP_CTRL_AEAD_SET_TAG, kTagBytes,
                            const_cast<std::uint8_t*>(header + kHeaderBytes + body)) == 1 &&
        EVP_DecryptFinal_ex(open_, out + body, &n) == 1;
    if (!opened) {
      return failWith("TLS record failed authentication (replayed, reordered or altered)");
    }
    ++read_sequence_;
    pos += kHeaderBytes + length;
    std::size_t size = body;
    while (size > 0 && out[size - 1] == 0) --size;  // padding
    if (size == 0) return failWith("TLS record without a content type");
    const std::uint8_t type = out[--size];
    if (type == kApplicationData) {
      produced += size;
      continue;
    }
    if (type == kAlertRecord && size >= 2 && out[1] == 0) {  // close_notify
      status = TlsStatus::kClosed;
      break;
    }
    return failWith(type == kAlertRecord ? "the peer sent a TLS alert"
                                         : "unexpected post-handshake TLS message");
  }
  std::memmove(in_.data(), in_.data() + pos, in_size_ - pos);
  in_size_ -= pos;
  return status;
}

bool TlsEngine::send(const std::uint8_t* data, std::size_t size) noexcept {
  if (!records_ || failed_ || size == 0) return false;
  if (out_.size() - out_size_ < cipherBound(size)) return false;
  while (size > 0) {
    const std::size_t chunk = std::min(size, kMaxRecordPlain);
    const std::size_t length = chunk + 1 + kTagBytes;
    std::uint8_t* header = out_.data() + out_size_;
    header[0] = kApplicationData;
    header[1] = 3;
    header[2] = 3;
    header[3] = static_cast<std::uint8_t>(length >> 8);
    header[4] = static_cast<std::uint8_t>(length);
    std::uint8_t* body = header + kHeaderBytes;
    std::array<std::uint8_t, 12> iv{};
    nonce(write_iv_, write_sequence_, iv.data());
    const std::uint8_t type = kApplicationData;
    int n = 0;
    const bool sealed =
        EVP_EncryptInit_ex(seal_, nullptr, nullptr, nullptr, iv.data()) == 1 &&
        EVP_EncryptUpdate(seal_, nullptr, &n, header, kHeaderBytes) == 1 &&
        EVP_EncryptUpdate(seal_, body, &n, data, static_cast<int>(chunk)) == 1 &&
        EVP_EncryptUpdate(seal_, body + chunk, &n, &type, 1) == 1 &&
        EVP_EncryptFinal_ex(seal_, body + chunk + 1, &n) == 1 &&
        EVP_CIPHER_CTX_ctrl(seal_, EVP_CTRL_AEAD_GET_TAG, kTagBytes, body + chunk + 1) == 1;
    if (!sealed) {
      failWith("cannot seal a TLS record");
      return false;
    }
    ++write_sequence_;
    out_size_ += kHeaderBytes + length;
    data += chunk;
    size -= chunk;
  }
  return true;
}

std::size_t TlsEngine::pendingOutput() const noexcept {
  return BIO_ctrl_pending(network_) + (out_size_ - out_head_);
}

std::size_t TlsEngine::takeOutput(std::uint8_t* out, std::size_t capacity) noexcept {
  // Handshake bytes first: they precede every record we seal.
  std::size_t taken = 0;
  if (BIO_ctrl_pending(network_) > 0) {
    const int n = BIO_read(network_, out, clampInt(capacity));
    if (n > 0) taken = static_cast<std::size_t>(n);
  }
  const std::size_t n = std::min(capacity - taken, out_size_ - out_head_);
  std::memcpy(out + taken, out_.data() + out_head_, n);
  out_head_ += n;
  if (out_head_ == out_size_) out_head_ = out_size_ = 0;
  return taken + n;
}

std::size_t TlsEngine::cipherBound(std::size_t plain_size) noexcept {
  return plain_size + (plain_size / kMaxRecordPlain + 1) * kRecordOverhead;
}

std::optional<Fingerprint> TlsEngine::peerFingerprint() const {
  X509* cert = SSL_get0_peer_certificate(ssl_);
  if (cert == nullptr) return std::nullopt;
  Fingerprint out{};
  unsigned int length = 0;
  if (X509_digest(cert, EVP_sha256(), out.data(), &length) != 1 || length != out.size()) {
    ERR_clear_error();
    return std::nullopt;
  }
  return out;
}

TlsStatus TlsEngine::failWith(const char* why) noexcept {
  failed_ = true;
  try {
    failure_ = why;
  } catch (...) {
    // Out of memory while describing it: the status says enough.
  }
  return TlsStatus::kFailed;
}

TlsStatus TlsEngine::fail(int ssl_error, int ret) noexcept {
  failed_ = true;
  try {
    const long verify = SSL_get_verify_result(ssl_);  // NOLINT(google-runtime-int)
    const unsigned long code = ERR_peek_error();      // NOLINT(google-runtime-int)
    if (verify != X509_V_OK) {
      failure_ = std::string("certificate rejected: ") + X509_verify_cert_error_string(verify);
    } else if (code != 0) {
      std::array<char, 256> text{};
      ERR_error_string_n(code, text.data(), text.size());
      const char* reason = ERR_reason_error_string(code);
      failure_ = reason != nullptr ? std::string(reason) : std::string(text.data());
    } else if (ssl_error == SSL_ERROR_SYSCALL || ret == 0) {
      failure_ = "connection closed during the TLS exchange";
    } else {
      failure_ = "TLS error " + std::to_string(ssl_error);
    }
  } catch (...) {
    // Out of memory while describing it: the status says enough.
  }
  ERR_clear_error();
  return TlsStatus::kFailed;
}

}  // namespace tt::link::detail
