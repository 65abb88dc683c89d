#include "kousen/camera/camera.h"

#include <cmath>
#include <numbers>

namespace kousen {

ScreenWindow ScreenWindow::fromFov(float fovDegrees, float aspect) {
  const float top = float(std::tan(fovDegrees * std::numbers::pi / 360.0));
  return {-top * aspect, top * aspect, -top, top, 1.0f};
}

Camera::Camera(const Vec3& eye, const Vec3& view, const Vec3& up, const ScreenWindow& screen,
               int width, int height)
    : eye_(eye), screen_(screen), width_(width), height_(height) {
  z_ = -normalize(view);          // z' = −V/|V|
  x_ = normalize(cross(up, z_));  // x' = U×z'/|U×z'|
  y_ = cross(z_, x_);             // y' = z'×x'
}

Vec3 Camera::direction(float xi, float yi) const {
  const ScreenWindow& s = screen_;
  const float xs = (s.right - s.left) / float(width_) * xi + s.left;
  const float ys = (s.top - s.bottom) / float(height_) * yi + s.bottom;
  // Do = (xs, ys, −h), rotated: D = R·Do = xs·x' + ys·y' − h·z'.
  return x_ * xs + y_ * ys - z_ * s.distance;
}

Ray Camera::pixelRay(int column, int row, Vec2 offset) const {
  const float xi = float(column) + offset.x;
  const float yi = float(height_ - row) - offset.y;  // row 0 is the top of the screen
  return {eye_, normalize(direction(xi, yi)), kInfinity};
}

}  // namespace kousen
