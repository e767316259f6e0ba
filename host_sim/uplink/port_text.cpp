// The uplink's Linux port in the host tools' terms (port_text.hpp).
#include "host_sim/uplink/port_text.hpp"

#include <cstring>

namespace gcmsc::uplink::host {
namespace {

// The message of a key text or file that is not a key (without the file's name).
std::string keyError(const KeyResult& r) {
  switch (r.status) {
    case KeyStatus::kOk:
      return "";
    case KeyStatus::kCannotOpen:
      return "cannot open key file";
    case KeyStatus::kWrongLength:
      return "key must be " + std::to_string(kKeyHexDigits) + " hex digits, found " +
             std::to_string(r.length) + " characters";
    case KeyStatus::kNotHex:
      return std::string("not a hex digit: '") + r.bad + "'";
    case KeyStatus::kTooLarge:
      return "key file larger than " + std::to_string(kMaxKeyFileBytes) + " bytes";
  }
  return toString(r.status);
}

}  // namespace

std::optional<sockaddr_in> parseAddress(const std::string& text, std::string& err) {
  sockaddr_in a{};
  switch (uplink::parseAddress(text.c_str(), a)) {
    case AddressStatus::kOk:
      return a;
    case AddressStatus::kBadPort:
      err = "bad port in address '" + text + "' (want host:port, port 0..65535)";
      break;
    case AddressStatus::kBadHost:
      err = "bad IPv4 address '" + text.substr(0, text.rfind(':')) +
            "' (a dotted quad, e.g. 127.0.0.1)";
      break;
  }
  return std::nullopt;
}

std::string toString(const sockaddr_in& a) {
  char buf[kAddressTextSize];
  formatAddress(a, buf, sizeof buf);
  return buf;
}

bool openSocket(UdpSocket& s, const sockaddr_in& a, std::string& err) {
  switch (s.open(a)) {
    case UdpStatus::kOk:
      return true;
    case UdpStatus::kSocketFailed:
      err = std::string("socket: ") + std::strerror(s.error());
      break;
    case UdpStatus::kBindFailed:
      err = "bind " + toString(a) + ": " + std::strerror(s.error());
      break;
    case UdpStatus::kAlreadyOpen:
      err = "socket already open";
      break;
  }
  return false;
}

std::string toHex(const Key& k) {
  char hex[kKeyHexDigits + 1];
  uplink::toHex(k, hex);
  return hex;
}

std::optional<Key> parseKeyHex(const std::string& text, std::string& err) {
  Key k{};
  const KeyResult r = uplink::parseKeyHex(text.data(), text.size(), k);
  if (!r.ok()) {
    err = keyError(r);
    return std::nullopt;
  }
  return k;
}

std::optional<Key> loadKeyFile(const std::string& path, std::string& err) {
  Key k{};
  const KeyResult r = uplink::loadKeyFile(path.c_str(), k);
  if (!r.ok()) {
    err = path + ": " + keyError(r);
    return std::nullopt;
  }
  return k;
}

}  // namespace gcmsc::uplink::host
