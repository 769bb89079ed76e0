// SPDX-License-Identifier: Apache-2.0
// IEEE 754 binary16 conversion (round to nearest even), for fp16 tables: the CPU copy of a table
// stored in half precision holds exactly the values a GPU R16F/R16G16B16A16F texture holds.
#ifndef MEDIA_HALF_H
#define MEDIA_HALF_H

#include <cstdint>
#include <cstring>

namespace media {

inline std::uint16_t float_to_half_bits(float f) {
  std::uint32_t x;
  std::memcpy(&x, &f, 4);
  const std::uint32_t sign = (x >> 16) & 0x8000u;
  const std::uint32_t absx = x & 0x7fffffffu;
  if (absx >= 0x7f800000u) return std::uint16_t(sign | (absx > 0x7f800000u ? 0x7e00u : 0x7c00u));
  if (absx >= 0x477ff000u) return std::uint16_t(sign | 0x7c00u);  // rounds to ≥ 65520: overflow
  if (absx < 0x38800000u) {  // subnormal half (or zero)
    if (absx < 0x33000000u) return std::uint16_t(sign);  // < 2^-25 rounds to 0
    const std::uint32_t mant = (absx & 0x007fffffu) | 0x00800000u;
    const int shift = 126 - int(absx >> 23);  // 14 … 24
    const std::uint32_t half_mant = mant >> shift;
    const std::uint32_t rem = mant & ((1u << shift) - 1u);
    const std::uint32_t halfway = 1u << (shift - 1);
    std::uint32_t r = half_mant + ((rem > halfway || (rem == halfway && (half_mant & 1u))) ? 1u : 0u);
    return std::uint16_t(sign | r);
  }
  std::uint32_t r = ((absx >> 13) - (112u << 10));
  const std::uint32_t rem = absx & 0x1fffu;
  if (rem > 0x1000u || (rem == 0x1000u && (r & 1u))) ++r;
  return std::uint16_t(sign | r);
}

inline float half_bits_to_float(std::uint16_t h) {
  const std::uint32_t sign = std::uint32_t(h & 0x8000u) << 16;
  const std::uint32_t e = (h >> 10) & 0x1fu;
  std::uint32_t m = h & 0x3ffu;
  std::uint32_t x;
  if (e == 0) {
    if (m == 0) {
      x = sign;
    } else {  // subnormal: normalise
      int ee = -1;
      do {
        ++ee;
        m <<= 1;
      } while (!(m & 0x400u));
      x = sign | (std::uint32_t(112 - ee) << 23) | ((m & 0x3ffu) << 13);
    }
  } else if (e == 31) {
    x = sign | 0x7f800000u | (m << 13);
  } else {
    x = sign | ((e + 112u) << 23) | (m << 13);
  }
  float f;
  std::memcpy(&f, &x, 4);
  return f;
}

// The float nearest to f that binary16 can hold.
inline float round_to_half(float f) { return half_bits_to_float(float_to_half_bits(f)); }

}  // namespace media

#endif
