// The uplink's MAC port: key texts and key files (what gcmsc-umi keygen writes, what the card and
// the host accept and why they refuse), and the MAC over a key loaded from a file.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <string>

#include "drivers/uplink/sodium_mac.hpp"

namespace gcmsc::uplink {
namespace {

Key sampleKey() {
  Key k{};
  for (std::size_t i = 0; i < k.size(); ++i) k[i] = static_cast<std::uint8_t>(i * 11 + 5);
  return k;
}

std::string hexOf(const Key& k) {
  char hex[kKeyHexDigits + 1];
  toHex(k, hex);
  return hex;
}

KeyResult parse(const std::string& text, Key& out) {
  return parseKeyHex(text.data(), text.size(), out);
}

std::string writeFile(const char* name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

TEST(SodiumMacTest, KeyTextRoundTripsThroughHex) {
  const Key k = sampleKey();
  const std::string hex = hexOf(k);
  ASSERT_EQ(hex.size(), kKeyHexDigits);
  EXPECT_EQ(hex.substr(0, 6), "05101b");
  Key back{};
  ASSERT_TRUE(parse(hex + "\n", back).ok());
  EXPECT_EQ(back, k);
  // Upper case, and whitespace anywhere.
  std::string spaced;
  for (std::size_t i = 0; i < hex.size(); ++i)
    spaced += std::string(i % 8 == 0 ? " \t" : "") + static_cast<char>(std::toupper(hex[i]));
  back = Key{};
  ASSERT_TRUE(parse("\r\n" + spaced + "\r\n\n", back).ok());
  EXPECT_EQ(back, k);
}

TEST(SodiumMacTest, BadKeyTextIsClassified) {
  Key out = sampleKey();
  const Key before = out;
  KeyResult r = parse("abcd", out);
  EXPECT_EQ(r.status, KeyStatus::kWrongLength);
  EXPECT_EQ(r.length, 4u);
  r = parse(hexOf(sampleKey()) + "00", out);
  EXPECT_EQ(r.status, KeyStatus::kWrongLength);
  EXPECT_EQ(r.length, kKeyHexDigits + 2);
  std::string bad = hexOf(sampleKey());
  bad[10] = 'x';
  bad[20] = 'y';
  r = parse(bad, out);
  EXPECT_EQ(r.status, KeyStatus::kNotHex);
  EXPECT_EQ(r.bad, 'x');  // the first one
  // The length is checked first: a short text with a bad digit is the wrong length.
  EXPECT_EQ(parse("xyz", out).status, KeyStatus::kWrongLength);
  EXPECT_EQ(out, before);  // untouched on failure
  EXPECT_STREQ(toString(KeyStatus::kCannotOpen), "cannot open the key file");
  EXPECT_STREQ(toString(KeyStatus::kNotHex), "a key file holds 64 hex digits");
}

TEST(SodiumMacTest, KeyFilesLoadAndBadOnesAreRefused) {
  Key k{};
  EXPECT_EQ(loadKeyFile("/nonexistent/key", k).status, KeyStatus::kCannotOpen);
  EXPECT_EQ(loadKeyFile(writeFile("short.key", "abcd\n").c_str(), k).status,
            KeyStatus::kWrongLength);
  EXPECT_EQ(
      loadKeyFile(writeFile("huge.key", std::string(kMaxKeyFileBytes + 1, ' ')).c_str(), k).status,
      KeyStatus::kTooLarge);
  // A folder opens but reads nothing: no key.
  EXPECT_EQ(loadKeyFile(::testing::TempDir().c_str(), k).status, KeyStatus::kWrongLength);
  // A key followed by whitespace across the reads' buffer boundary.
  const std::string path =
      writeFile("good.key", hexOf(sampleKey()) + std::string(1000, '\n') + "  ");
  ASSERT_TRUE(loadKeyFile(path.c_str(), k).ok());
  EXPECT_EQ(k, sampleKey());
}

TEST(SodiumMacTest, MacOfALoadedKeyVerifiesAndAFailedLoadKeepsTheKey) {
  ASSERT_TRUE(sodiumInit());
  const std::string path = writeFile("mac.key", hexOf(sampleKey()) + "\n");
  SodiumMac loaded, direct(sampleKey()), other(randomKey());
  ASSERT_TRUE(loaded.loadKeyFile(path.c_str()).ok());
  EXPECT_FALSE(loaded.loadKeyFile("/nonexistent/key").ok());  // the key stays
  const std::uint8_t data[] = {1, 2, 3, 4, 5};
  std::uint8_t mac[kMacSize];
  direct.compute(data, sizeof data, mac);
  EXPECT_TRUE(loaded.verify(data, sizeof data, mac));
  EXPECT_FALSE(other.verify(data, sizeof data, mac));
  std::uint8_t changed[sizeof data];
  std::copy(data, data + sizeof data, changed);
  changed[2] ^= 1;
  EXPECT_FALSE(loaded.verify(changed, sizeof changed, mac));
  EXPECT_NE(randomKey(), randomKey());
}

}  // namespace
}  // namespace gcmsc::uplink
