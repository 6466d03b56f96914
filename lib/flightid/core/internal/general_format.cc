#include "flightid/core/internal/general_format.h"

#include <cmath>
#include <cstdint>
#include <cstring>

namespace flightid::internal {

namespace {

// 10^0 .. 10^22: every one exact in a double.
constexpr double kPow10[23] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                               1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                               1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
constexpr uint64_t kPow10Int[16] = {1ull,
                                    10ull,
                                    100ull,
                                    1000ull,
                                    10000ull,
                                    100000ull,
                                    1000000ull,
                                    10000000ull,
                                    100000000ull,
                                    1000000000ull,
                                    10000000000ull,
                                    100000000000ull,
                                    1000000000000ull,
                                    10000000000000ull,
                                    100000000000000ull,
                                    1000000000000000ull};

constexpr char kTwoDigits[] =  // "00" "01" ... "99"
    "0001020304050607080910111213141516171819202122232425262728293031323334"
    "3536373839404142434445464748495051525354555657585960616263646566676869"
    "707172737475767778798081828384858687888990919293949596979899";

// a * 10^k with one rounding, for |k| <= 22.
double Scale(double a, int k) {
  return k >= 0 ? a * kPow10[k] : a / kPow10[-k];
}

}  // namespace

char* FormatGeneral(double value, int precision, char* out) {
  const int p = precision;
  if (p < 1 || p > 14 || !std::isfinite(value)) return nullptr;
  char* o = out;
  if (std::signbit(value)) *o++ = '-';
  const double a = std::fabs(value);
  if (a == 0) {
    *o++ = '0';
    return o;
  }
  // The decimal exponent x of a (10^x <= a < 10^(x+1)), estimated from the
  // binary one e (2^e <= a < 2^(e+1)) as floor(e log10 2), which is x or
  // x - 1 (78913 / 2^18 for log10 2, as Ryu's log10Pow2, Adams 2018: exact
  // for 0 <= e <= 1650, at most one less below 0), and corrected on the
  // scaled value: s = a 10^(p-1-x) lies in [10^(p-1), 10^p) for the right x;
  // an estimate that needs more than two corrections is left to the exact
  // path.
  uint64_t bits;
  std::memcpy(&bits, &a, sizeof bits);
  const int e = static_cast<int>(bits >> 52) - 1023;  // subnormals: -1023
  int x = (e * 78913) >> 18;  // arithmetic shift: the floor
  const double low = kPow10[p - 1], high = kPow10[p];
  double s = 0;
  for (int tries = 0;; ++tries) {
    const int k = p - 1 - x;
    if (k < -22 || k > 22 || tries == 3) return nullptr;
    s = Scale(a, k);
    if (s < low) {
      --x;
    } else if (s >= high) {
      ++x;
    } else {
      break;
    }
  }
  // s is a 10^k rounded once (relative error at most 2^-53). Rounding is
  // monotonic and half-integers below 2^52 are doubles, so s and the exact
  // value round to the same integer unless s is a half-integer itself; s
  // within the error bound of one is left to the exact path as well.
  const uint64_t whole = static_cast<uint64_t>(s);  // the floor: 0 < s < 2^47
  const double fraction = s - static_cast<double>(whole);  // exact
  if (std::fabs(fraction - 0.5) <= s * 0x1p-52) return nullptr;
  uint64_t digits = whole + (fraction > 0.5 ? 1 : 0);
  if (digits == kPow10Int[p]) {  // rounded up into the next decade
    digits = kPow10Int[p - 1];
    ++x;
  }
  // The p digits, most significant first, and the count left after the
  // trailing zeros are dropped (at least one).
  char d[16];
  int i = p;
  // The low 8 digits and the high ones (< 10^6) as 32-bit numbers, two
  // digits per division.
  auto two_at_a_time = [&](uint32_t v, int count) {
    for (; count >= 2; count -= 2, i -= 2) {
      std::memcpy(d + i - 2, kTwoDigits + 2 * (v % 100), 2);
      v /= 100;
    }
    if (count == 1) d[--i] = static_cast<char>('0' + v);
  };
  if (p > 8) {
    two_at_a_time(static_cast<uint32_t>(digits % 100000000), 8);
    two_at_a_time(static_cast<uint32_t>(digits / 100000000), p - 8);
  } else {
    two_at_a_time(static_cast<uint32_t>(digits), p);
  }
  int n = p;
  while (n > 1 && d[n - 1] == '0') --n;
  if (x < -4 || x >= p) {
    // Style e: d.ddde+XX, the exponent with at least two digits (it has two:
    // |k| <= 22 keeps x in [p - 23, p + 21]).
    *o++ = d[0];
    if (n > 1) {
      *o++ = '.';
      std::memcpy(o, d + 1, static_cast<size_t>(n - 1));
      o += n - 1;
    }
    *o++ = 'e';
    *o++ = x < 0 ? '-' : '+';
    const int e = x < 0 ? -x : x;
    *o++ = static_cast<char>('0' + e / 10);
    *o++ = static_cast<char>('0' + e % 10);
    return o;
  }
  // Style f with p - 1 - x decimals, their trailing zeros dropped.
  if (x >= 0) {
    std::memcpy(o, d, static_cast<size_t>(x + 1));
    o += x + 1;
    if (n > x + 1) {
      *o++ = '.';
      std::memcpy(o, d + x + 1, static_cast<size_t>(n - x - 1));
      o += n - x - 1;
    }
    return o;
  }
  *o++ = '0';
  *o++ = '.';
  std::memset(o, '0', static_cast<size_t>(-x - 1));  // at most 3
  o += -x - 1;
  std::memcpy(o, d, static_cast<size_t>(n));
  return o + n;
}

}  // namespace flightid::internal
