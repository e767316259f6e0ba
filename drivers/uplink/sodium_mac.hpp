// The uplink's MAC port: libsodium crypto_auth (HMAC-SHA512-256: 32-byte key and tag,
// constant-time verification), used by the card, the host's remote sites and the stations. A
// key file holds the key as 64 hex digits (either case; whitespace anywhere is ignored), as
// `gcmsc-umi keygen` writes it. sodium_mac.cpp is the only file that includes <sodium.h>. No
// heap.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "core/uplink/wire.hpp"

namespace gcmsc::uplink {

using Key = std::array<std::uint8_t, kKeySize>;

/// libsodium's one-time set-up (sodium_init); false if libsodium cannot be used.
[[nodiscard]] bool sodiumInit() noexcept;
/// A fresh random key (crypto_auth_keygen).
[[nodiscard]] Key randomKey() noexcept;
/// A fresh random session epoch for a remote site (randombytes_buf; never 0).
[[nodiscard]] std::uint64_t randomEpoch() noexcept;

enum class KeyStatus : std::uint8_t {
  kOk,
  kCannotOpen,   ///< the key file cannot be opened
  kWrongLength,  ///< not 2 * kKeySize digits (KeyResult::length says how many characters)
  kNotHex,       ///< a character that is not a hex digit (KeyResult::bad)
  kTooLarge,     ///< a key file longer than kMaxKeyFileBytes
};
/// The card's one-line reason for a key file it refuses.
[[nodiscard]] const char* toString(KeyStatus s) noexcept;

inline constexpr std::size_t kKeyHexDigits = 2 * kKeySize;
inline constexpr std::size_t kMaxKeyFileBytes = 16384;

struct KeyResult {
  KeyStatus status = KeyStatus::kOk;
  std::size_t length = 0;  ///< characters other than whitespace
  char bad = 0;            ///< the first character that is not a hex digit
  [[nodiscard]] bool ok() const noexcept { return status == KeyStatus::kOk; }
};

/// The key in text[0, len) (hex digits and whitespace); out is written only on success.
[[nodiscard]] KeyResult parseKeyHex(const char* text, std::size_t len, Key& out) noexcept;
/// The key in the file at path; out is written only on success.
[[nodiscard]] KeyResult loadKeyFile(const char* path, Key& out) noexcept;
/// The key as kKeyHexDigits lower-case hex digits and a terminating NUL.
void toHex(const Key& k, char (&out)[kKeyHexDigits + 1]) noexcept;

class SodiumMac final : public MacPort {
 public:
  SodiumMac() = default;  ///< an all-zero key until setKey() or loadKeyFile()
  explicit SodiumMac(const Key& key) : key_(key) {}
  void setKey(const Key& key) noexcept { key_ = key; }
  /// The key of the file at path; the key is unchanged unless the result is ok().
  [[nodiscard]] KeyResult loadKeyFile(const char* path) noexcept;
  void compute(const std::uint8_t* data, std::size_t len,
               std::uint8_t mac[kMacSize]) const override;
  [[nodiscard]] bool verify(const std::uint8_t* data, std::size_t len,
                            const std::uint8_t mac[kMacSize]) const override;

 private:
  Key key_{};
};

}  // namespace gcmsc::uplink
