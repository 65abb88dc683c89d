#pragma once
// Linear RGB colours: their own type, so that a colour and a direction cannot be mixed by
// mistake (no dot or cross products here, no lengths; no conversion either way).

#include <algorithm>
#include <cmath>

namespace kousen {

struct Rgb {
  float r = 0, g = 0, b = 0;

  constexpr Rgb() = default;
  constexpr Rgb(float r_, float g_, float b_) : r(r_), g(g_), b(b_) {}
  constexpr explicit Rgb(float s) : r(s), g(s), b(s) {}

  constexpr float operator[](int i) const { return i == 0 ? r : (i == 1 ? g : b); }
  constexpr float& operator[](int i) { return i == 0 ? r : (i == 1 ? g : b); }

  constexpr Rgb& operator+=(const Rgb& o) {
    r += o.r, g += o.g, b += o.b;
    return *this;
  }
  constexpr Rgb& operator-=(const Rgb& o) {
    r -= o.r, g -= o.g, b -= o.b;
    return *this;
  }
  constexpr Rgb& operator*=(const Rgb& o) {
    r *= o.r, g *= o.g, b *= o.b;
    return *this;
  }
  constexpr Rgb& operator*=(float s) {
    r *= s, g *= s, b *= s;
    return *this;
  }
  constexpr bool operator==(const Rgb&) const = default;
};

constexpr Rgb operator+(Rgb a, const Rgb& b) { return a += b; }
constexpr Rgb operator-(Rgb a, const Rgb& b) { return a -= b; }
constexpr Rgb operator*(Rgb a, const Rgb& b) { return a *= b; }
constexpr Rgb operator*(Rgb a, float s) { return a *= s; }
constexpr Rgb operator*(float s, Rgb a) { return a *= s; }
constexpr Rgb operator/(const Rgb& a, float s) { return a * (1.0f / s); }
constexpr Rgb operator/(const Rgb& a, const Rgb& b) { return {a.r / b.r, a.g / b.g, a.b / b.b}; }

inline Rgb min(const Rgb& a, const Rgb& b) {
  return {std::min(a.r, b.r), std::min(a.g, b.g), std::min(a.b, b.b)};
}
inline Rgb max(const Rgb& a, const Rgb& b) {
  return {std::max(a.r, b.r), std::max(a.g, b.g), std::max(a.b, b.b)};
}
inline Rgb abs(const Rgb& c) { return {std::abs(c.r), std::abs(c.g), std::abs(c.b)}; }
inline float maxComponent(const Rgb& c) { return std::max(c.r, std::max(c.g, c.b)); }
inline float minComponent(const Rgb& c) { return std::min(c.r, std::min(c.g, c.b)); }
// Rec. 709 luminance: how bright the colour looks, for choosing by brightness.
inline float luminance(const Rgb& c) { return 0.2126f * c.r + 0.7152f * c.g + 0.0722f * c.b; }
inline bool isFinite(const Rgb& c) {
  return std::isfinite(c.r) && std::isfinite(c.g) && std::isfinite(c.b);
}
inline bool isBlack(const Rgb& c) { return c.r == 0 && c.g == 0 && c.b == 0; }

}  // namespace kousen
