// SPDX-License-Identifier: MIT
#include "shortest_number.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>

#include <fmt/compile.h>
#include <fmt/format.h>

namespace vibroimpact::detail {
namespace {

constexpr int kFixedLowestExponent = -4;   // fmt writes 0.0001 fixed, 0.00001 as 1e-05
constexpr int kFixedHighestExponent = 15;  // and 1e15 fixed, 1e16 as 1e+16

constexpr char kDigitPairs[] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

void write_pair(char* out, std::uint32_t pair) { std::memcpy(out, kDigitPairs + 2 * pair, 2); }

// x < 10^8 as exactly eight digits. x / 10^6 in 32.32 fixed point, rounded up
// (ceil(2^48 / 10^6) = 281474977, then + 1 after the shift): its integer part is the first
// pair, and each multiplication of the fraction by 100 brings the next pair into the integer
// part (J. Anhalt's method). The excess over x / 10^6 stays below 10^-6, so no pair is off by
// one (checked for every x: tests/result_writers_test.cpp).
inline void eight_digits(char* out, std::uint32_t x) {
  std::uint64_t y = (std::uint64_t{x} * 281474977u >> 16) + 1;
  write_pair(out, static_cast<std::uint32_t>(y >> 32));
  y = (y & 0xffffffffu) * 100u;
  write_pair(out + 2, static_cast<std::uint32_t>(y >> 32));
  y = (y & 0xffffffffu) * 100u;
  write_pair(out + 4, static_cast<std::uint32_t>(y >> 32));
  y = (y & 0xffffffffu) * 100u;
  write_pair(out + 6, static_cast<std::uint32_t>(y >> 32));
}

// The n decimal digits of v (v < 10^n, n <= 17: a double's shortest significand) at
// out[0..n): eight at a time from the right, the leading ones pair by pair. (Whole blocks of
// eight into a scratch buffer and one copy cost 29 % more instructions here.)
void write_digits(char* out, std::uint64_t v, int n) {
  char* p = out + n;
  while (v >= 100000000u) {
    p -= 8;
    eight_digits(p, static_cast<std::uint32_t>(v % 100000000u));
    v /= 100000000u;
  }
  auto w = static_cast<std::uint32_t>(v);
  for (; w >= 100; w /= 100) {
    p -= 2;
    write_pair(p, w % 100);
  }
  if (w >= 10) write_pair(p - 2, w);
  else p[-1] = static_cast<char>('0' + w);
}

// d1.d2...dn e[+-]XX
char* write_exponent_form(char* out, std::uint64_t significand, int n, int exponent) {
  char digits[20];
  write_digits(digits, significand, n);
  *out++ = digits[0];
  if (n > 1) {
    *out++ = '.';
    std::memcpy(out, digits + 1, static_cast<std::size_t>(n - 1));
    out += n - 1;
  }
  *out++ = 'e';
  *out++ = exponent < 0 ? '-' : '+';
  auto magnitude = static_cast<std::uint32_t>(exponent < 0 ? -exponent : exponent);
  if (magnitude >= 100) {
    *out++ = static_cast<char>('0' + magnitude / 100);
    magnitude %= 100;
  }
  write_pair(out, magnitude);
  return out + 2;
}

// ddd000, dd.ddd or 0.000ddd, for significand * 10^power with n digits.
char* write_fixed_form(char* out, std::uint64_t significand, int n, int power) {
  if (power >= 0) {
    write_digits(out, significand, n);
    std::memset(out + n, '0', static_cast<std::size_t>(power));
    return out + n + power;
  }
  const int integer_digits = n + power;
  if (integer_digits > 0) {
    write_digits(out + 1, significand, n);  // then the integer digits one place left, and the point
    std::memmove(out, out + 1, static_cast<std::size_t>(integer_digits));
    out[integer_digits] = '.';
    return out + n + 1;
  }
  // "0." and up to three zeros (fixed form down to 10^-4): one store of "0.000", then past
  // the zeros this number has (-integer_digits, 0..3).
  std::memcpy(out, "0.000", 5);
  out += 2 - integer_digits;
  write_digits(out, significand, n);
  return out + n;
}

}  // namespace

char* write_shortest_number(char* out, double value) noexcept {
  if (!std::isfinite(value)) return fmt::format_to(out, FMT_COMPILE("{}"), value);
  if (std::signbit(value)) {
    *out++ = '-';
    value = -value;
  }
  if (value == 0) {
    *out++ = '0';
    return out;
  }
  const auto decimal = fmt::detail::dragonbox::to_decimal(value);  // significand * 10^exponent
  const int n = fmt::detail::count_digits(decimal.significand);
  const int exponent = decimal.exponent + n - 1;
  if (exponent < kFixedLowestExponent || exponent > kFixedHighestExponent)
    return write_exponent_form(out, decimal.significand, n, exponent);
  return write_fixed_form(out, decimal.significand, n, decimal.exponent);
}

void write_eight_digits(char* out, std::uint32_t x) noexcept { eight_digits(out, x); }

}  // namespace vibroimpact::detail
