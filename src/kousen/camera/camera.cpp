#include "kousen/camera/camera.h"

#include <cmath>
#include <numbers>

namespace kousen {

ScreenWindow ScreenWindow::fromFov(float fovDegrees, float aspect) {
  const float top = float(std::tan(fovDegrees * std::numbers::pi / 360.0));
  return {-top * aspect, top * aspect, -top, top, 1.0f};
}

Camera::Camera(const Vec3& eye, const Vec3& view, const Vec3& up, const ScreenWindow& screen,
               int width, int height, const Lens& lens)
    : eye_(eye),
      screen_(screen),
      height_(height),
      lens_(lens),
      xScale_((screen.right - screen.left) / float(width)),
      yScale_((screen.top - screen.bottom) / float(height)) {
  z_ = -normalize(view);          // z' = −V/|V|
  x_ = normalize(cross(up, z_));  // x' = U×z'/|U×z'|
  y_ = cross(z_, x_);             // y' = z'×x'
}

Vec3 Camera::direction(float xi, float yi) const {
  const ScreenWindow& s = screen_;
  const float xs = xScale_ * xi + s.left;
  const float ys = yScale_ * yi + s.bottom;
  // Do = (xs, ys, −h), rotated: D = R·Do = xs·x' + ys·y' − h·z'.
  return x_ * xs + y_ * ys - z_ * s.distance;
}

Ray Camera::pixelRay(int column, int row, Vec2 offset, Vec2 lensSample) const {
  const float xi = float(column) + offset.x;
  const float yi = float(height_ - row) - offset.y;  // row 0 is the top of the screen
  const Vec3 d = normalize(direction(xi, yi));
  if (lens_.apertureRadius <= 0) return {eye_, d, kInfinity};
  // Shirley's concentric map of the square onto the disc keeps the sampler's stratification.
  const float a = 2 * lensSample.x - 1, b = 2 * lensSample.y - 1;
  float r = 0, phi = 0;
  if (a != 0 || b != 0) {
    const float quarter = std::numbers::pi_v<float> / 4;
    if (std::abs(a) > std::abs(b))
      r = a, phi = quarter * (b / a);
    else
      r = b, phi = 2 * quarter - quarter * (a / b);
  }
  r *= lens_.apertureRadius;
  const Vec3 onLens = eye_ + x_ * (r * std::cos(phi)) + y_ * (r * std::sin(phi));
  const Vec3 focus = eye_ + d * (lens_.focusDistance / dot(d, -z_));
  return {onLens, normalize(focus - onLens), kInfinity};
}

}  // namespace kousen
