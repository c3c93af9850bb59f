// Data widths of the integral image, thesis eq. 13 and Table 3.3.
//
// Eq. 13 reads Width = log2(m * n * 255) + 1; taken as the integer number of bits of the largest
// possible value (floor(log2(max)) + 1), it reproduces every IIM entry of Table 3.3 and the RS
// entries for widths 320, 640 and 1280. For m = 1920 the table lists 20 RS bits where the largest
// row sum, 1920 * 255 = 489600 < 2^19, needs 19 (log2(489600) + 1 = 19.9, rounded up in the
// table); the helper gives the exact 19.
#pragma once
#include <cstdint>

namespace zvp {

constexpr unsigned bit_length(uint64_t v) {
  unsigned b = 0;
  while (v) {
    ++b;
    v >>= 1;
  }
  return b;
}

// Bits of the cumulative row sum RS(x, y) for a row of m 8-bit pixels.
constexpr unsigned iim_rs_bits(uint64_t m) { return bit_length(m * 255u); }
// Bits of IIM(x, y) for an m x n frame of 8-bit pixels (eq. 13).
constexpr unsigned iim_value_bits(uint64_t m, uint64_t n) { return bit_length(m * n * 255u); }

}  // namespace zvp
