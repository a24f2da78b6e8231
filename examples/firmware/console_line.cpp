// Number formatting for the console by hand: newlib's printf is not linked
// (see semihosting.hpp), and the numbers printed need only a fixed point.
#include "console_line.hpp"

#include <cmath>

#include "semihosting.hpp"

namespace didslam::firmware {

namespace {
// Room kept at the end of the buffer for "..." and the newline.
constexpr int kReserve = 4;
}  // namespace

void ConsoleLine::put(char c) {
  if (length_ < kCapacity - kReserve) {
    buffer_[length_++] = c;
  } else {
    cut_ = true;
  }
}

ConsoleLine& ConsoleLine::text(const char* s) {
  if (s == nullptr) s = "(null)";
  while (*s != '\0') put(*s++);
  return *this;
}

ConsoleLine& ConsoleLine::integer(long value) {
  // Digits of the magnitude as unsigned, so LONG_MIN does not overflow.
  unsigned long magnitude = value < 0 ? 0ul - static_cast<unsigned long>(value)
                                      : static_cast<unsigned long>(value);
  char digits[24];
  int n = 0;
  do {
    digits[n++] = static_cast<char>('0' + magnitude % 10);
    magnitude /= 10;
  } while (magnitude != 0);
  if (value < 0) put('-');
  while (n > 0) put(digits[--n]);
  return *this;
}

ConsoleLine& ConsoleLine::hex(unsigned long value) {
  for (int shift = 28; shift >= 0; shift -= 4) put("0123456789abcdef"[(value >> shift) & 0xFu]);
  return *this;
}

ConsoleLine& ConsoleLine::fixed(double value, int decimals) {
  if (std::isnan(value)) return text("nan");
  if (std::isinf(value)) return text(value < 0 ? "-inf" : "inf");
  if (decimals < 0) decimals = 0;
  if (decimals > 9) decimals = 9;
  double scale = 1.0;
  for (int i = 0; i < decimals; ++i) scale *= 10.0;
  const bool negative = value < 0;
  const double scaled = std::round(std::fabs(value) * scale);
  // Beyond what an unsigned long holds the digits would be wrong: say so.
  if (!(scaled < 4.0e18)) return text(negative ? "-big" : "big");
  const unsigned long long units = static_cast<unsigned long long>(scaled);
  const unsigned long long whole = units / static_cast<unsigned long long>(scale);
  unsigned long long frac = units % static_cast<unsigned long long>(scale);
  if (negative && units != 0) put('-');
  char digits[24];
  int n = 0;
  unsigned long long w = whole;
  do {
    digits[n++] = static_cast<char>('0' + w % 10);
    w /= 10;
  } while (w != 0);
  while (n > 0) put(digits[--n]);
  if (decimals > 0) {
    put('.');
    for (int i = decimals - 1; i >= 0; --i) {
      digits[i] = static_cast<char>('0' + frac % 10);
      frac /= 10;
    }
    for (int i = 0; i < decimals; ++i) put(digits[i]);
  }
  return *this;
}

void ConsoleLine::print() {
  if (cut_) {
    buffer_[length_++] = '.';
    buffer_[length_++] = '.';
    buffer_[length_++] = '.';
  }
  buffer_[length_++] = '\n';
  consoleWrite(buffer_, static_cast<unsigned>(length_));
  length_ = 0;
  cut_ = false;
}

}  // namespace didslam::firmware
