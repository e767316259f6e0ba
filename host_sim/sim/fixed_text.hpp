// printf's "%.Nf" (N = 0..9) of a double, exact and without printf: the log.csv writer's number
// format (report.cpp). The bytes are those of std::printf in the "C" locale for every double:
// finite values below 2^53 in magnitude are rounded here from their exact binary value (round
// half to even, as glibc), everything else goes to std::to_chars, which C++17 defines as printf.
// Host only (__int128).
#pragma once

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace gcmsc::sim {

/// Writes "%.<prec>f" of v at p (at least 330 characters of room) and returns the end.
/// @param prec digits after the point, 0..9
inline char* fixedText(char* p, char* end, double v, int prec) {
  static constexpr std::uint64_t kPow10[10] = {1,      10,      100,      1000,      10000,
                                               100000, 1000000, 10000000, 100000000, 1000000000};
  const double a = std::fabs(v);
  if (!(a < 9007199254740992.0) || prec < 0 || prec > 9) {  // 2^53, NaN, inf
    return std::to_chars(p, end, v, std::chars_format::fixed, prec).ptr;
  }
  int e = 0;
  const double frac = std::frexp(a, &e);  // a = frac 2^e, frac in [0.5, 1) (or 0)
  // a = m 2^(e - 53) exactly, m < 2^53.
  const auto m = static_cast<std::uint64_t>(std::ldexp(frac, 53));
  const int shift = 53 - e;  // a 10^prec = m 10^prec / 2^shift; shift >= 0 since a < 2^53
  const unsigned __int128 scaled = static_cast<unsigned __int128>(m) * kPow10[prec];
  unsigned __int128 q = 0;
  if (shift == 0) {
    q = scaled;
  } else if (shift < 127) {
    q = scaled >> shift;
    const unsigned __int128 rem = scaled - (q << shift);
    const unsigned __int128 half = static_cast<unsigned __int128>(1) << (shift - 1);
    if (rem > half || (rem == half && (q & 1u) != 0)) ++q;
  }  // else: scaled < 2^83 < half: rounds to 0
  if (std::signbit(v)) *p++ = '-';
  const std::uint64_t unit = kPow10[prec];
  const auto ip = static_cast<std::uint64_t>(q / unit);
  const auto fp = static_cast<std::uint64_t>(q % unit);
  p = std::to_chars(p, end, ip).ptr;
  if (prec > 0) {
    *p++ = '.';
    char digits[9];
    std::uint64_t f = fp;
    for (int i = prec - 1; i >= 0; --i) {
      digits[i] = static_cast<char>('0' + f % 10u);
      f /= 10u;
    }
    std::memcpy(p, digits, static_cast<std::size_t>(prec));
    p += prec;
  }
  return p;
}

}  // namespace gcmsc::sim
