// ConsoleLine: one line of console output built in a fixed buffer — text,
// integers and fixed-point numbers, no printf and no heap (STYLE 10).
#pragma once

namespace didslam::firmware {

/// Builds one line and writes it with print(). Text past the capacity is
/// dropped and the line ends in "..." so a cut line is visible as such.
/// Non-finite numbers print as "nan" or "inf".
class ConsoleLine {
 public:
  static constexpr int kCapacity = 192;  ///< characters, the newline included

  ConsoleLine& text(const char* s);
  ConsoleLine& integer(long value);
  /// Eight lower-case hexadecimal digits, no prefix.
  ConsoleLine& hex(unsigned long value);
  /// `value` with `decimals` (0..9) digits after the point, rounded half away
  /// from zero.
  ConsoleLine& fixed(double value, int decimals);
  /// Appends a newline, writes the line to the console and empties it.
  void print();

 private:
  void put(char c);

  char buffer_[kCapacity];
  int length_ = 0;
  bool cut_ = false;
};

}  // namespace didslam::firmware
