// sRGB transfer function (IEC 61966-2-1): 8-bit encoded colour <-> linear [0, 1].
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace plantrec {

inline float srgbToLinear(uint8_t c) {
  const float x = c / 255.f;
  return x <= 0.04045f ? x / 12.92f : std::pow((x + 0.055f) / 1.055f, 2.4f);
}

inline uint8_t linearToSrgb(float x) {
  x = std::clamp(x, 0.f, 1.f);
  const float s = x <= 0.0031308f ? 12.92f * x : 1.055f * std::pow(x, 1 / 2.4f) - 0.055f;
  return uint8_t(std::lround(s * 255.f));
}

}  // namespace plantrec
