// The uplink's MAC port (sodium_mac.hpp).
#include "drivers/uplink/sodium_mac.hpp"

#include <fcntl.h>
#include <sodium.h>
#include <unistd.h>

namespace gcmsc::uplink {

static_assert(crypto_auth_BYTES == kMacSize, "wire MAC size is crypto_auth_BYTES");
static_assert(crypto_auth_KEYBYTES == kKeySize, "wire key size is crypto_auth_KEYBYTES");

namespace {

constexpr const char* kKeyStatusText[] = {
    "ok",
    "cannot open the key file",
    "a key file holds 64 hex digits",
    "a key file holds 64 hex digits",
    "a key file holds 64 hex digits",
};
static_assert(sizeof kKeyStatusText / sizeof kKeyStatusText[0] ==
                  static_cast<std::size_t>(KeyStatus::kTooLarge) + 1,
              "one text per KeyStatus");

bool isSpace(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\v' || c == '\f' || c == '\r';
}

int hexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// Collects the characters other than whitespace of a key's text, which may arrive in pieces.
class KeyScan {
 public:
  void feed(const char* p, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) {
      const char c = p[i];
      if (isSpace(c)) continue;
      if (count_ < kKeyHexDigits) {
        digits_[count_] = c;
        if (!has_bad_ && hexValue(c) < 0) {
          has_bad_ = true;
          bad_ = c;
        }
      }
      ++count_;
    }
  }
  KeyResult finish(Key& out) const {
    KeyResult r;
    r.length = count_;
    if (count_ != kKeyHexDigits) {
      r.status = KeyStatus::kWrongLength;
      return r;
    }
    if (has_bad_) {
      r.status = KeyStatus::kNotHex;
      r.bad = bad_;
      return r;
    }
    for (std::size_t i = 0; i < kKeySize; ++i)
      out[i] =
          static_cast<std::uint8_t>(hexValue(digits_[2 * i]) * 16 + hexValue(digits_[2 * i + 1]));
    return r;
  }

 private:
  char digits_[kKeyHexDigits] = {};
  std::size_t count_ = 0;
  bool has_bad_ = false;
  char bad_ = 0;
};

}  // namespace

bool sodiumInit() noexcept {
  return sodium_init() >= 0;
}

Key randomKey() noexcept {
  Key k{};
  crypto_auth_keygen(k.data());
  return k;
}

std::uint64_t randomEpoch() noexcept {
  std::uint64_t e = 0;
  while (e == 0) randombytes_buf(&e, sizeof e);
  return e;
}

const char* toString(KeyStatus s) noexcept {
  const auto i = static_cast<std::size_t>(s);
  return i < sizeof kKeyStatusText / sizeof kKeyStatusText[0] ? kKeyStatusText[i] : "?";
}

KeyResult parseKeyHex(const char* text, std::size_t len, Key& out) noexcept {
  KeyScan scan;
  scan.feed(text, len);
  return scan.finish(out);
}

KeyResult loadKeyFile(const char* path, Key& out) noexcept {
  const int fd = ::open(path, O_RDONLY | O_CLOEXEC);
  if (fd < 0) return KeyResult{KeyStatus::kCannotOpen, 0, 0};
  KeyScan scan;
  char buf[256];
  std::size_t total = 0;
  // Each pass reads at least one byte: the bound is the file size limit.
  for (std::size_t pass = 0; pass <= kMaxKeyFileBytes; ++pass) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n <= 0) break;  // end of file, or unreadable (a folder): what was read is the text
    total += static_cast<std::size_t>(n);
    if (total > kMaxKeyFileBytes) {
      (void)::close(fd);
      return KeyResult{KeyStatus::kTooLarge, 0, 0};
    }
    scan.feed(buf, static_cast<std::size_t>(n));
  }
  (void)::close(fd);
  return scan.finish(out);
}

void toHex(const Key& k, char (&out)[kKeyHexDigits + 1]) noexcept {
  constexpr char kDigits[] = "0123456789abcdef";
  for (std::size_t i = 0; i < kKeySize; ++i) {
    out[2 * i] = kDigits[k[i] >> 4];
    out[2 * i + 1] = kDigits[k[i] & 15];
  }
  out[kKeyHexDigits] = '\0';
}

KeyResult SodiumMac::loadKeyFile(const char* path) noexcept {
  Key k{};
  const KeyResult r = uplink::loadKeyFile(path, k);
  if (r.ok()) key_ = k;
  return r;
}

void SodiumMac::compute(const std::uint8_t* data, std::size_t len,
                        std::uint8_t mac[kMacSize]) const {
  (void)crypto_auth(mac, data, len, key_.data());
}

bool SodiumMac::verify(const std::uint8_t* data, std::size_t len,
                       const std::uint8_t mac[kMacSize]) const {
  return crypto_auth_verify(mac, data, len, key_.data()) == 0;
}

}  // namespace gcmsc::uplink
