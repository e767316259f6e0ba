// The uplink's Linux port (drivers/uplink) in the host tools' terms: addresses and keys to and
// from std::string, and the messages that name what failed ("FILE: key must be 64 hex digits,
// found 3 characters"), for gcmsc-umi, gcmsc-sim --remote and gcmsc-uplink-remote.
#pragma once

#include <optional>
#include <string>

#include "drivers/uplink/sodium_mac.hpp"
#include "drivers/uplink/udp_port.hpp"

namespace gcmsc::uplink::host {

/// "host:port" or "port" (host 127.0.0.1) -> address; nullopt and err on failure.
std::optional<sockaddr_in> parseAddress(const std::string& text, std::string& err);
std::string toString(const sockaddr_in& a);
/// Binds s to a (UdpSocket::open); false and err ("bind 127.0.0.1:4610: reason") on failure.
bool openSocket(UdpSocket& s, const sockaddr_in& a, std::string& err);

std::string toHex(const Key& k);
/// 64 hex digits (whitespace allowed); nullopt and err set otherwise.
std::optional<Key> parseKeyHex(const std::string& text, std::string& err);
/// Reads a key file; nullopt and err ("file: reason") on any problem.
std::optional<Key> loadKeyFile(const std::string& path, std::string& err);

}  // namespace gcmsc::uplink::host
