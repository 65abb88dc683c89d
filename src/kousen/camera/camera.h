#pragma once

#include "kousen/geometry/ray.h"

namespace kousen {

// The screen window at distance h in front of the eye, in camera coordinates.
struct ScreenWindow {
  float left, right, bottom, top, distance;

  // A window centred on the view axis with vertical field of view `fovDegrees`, at distance 1,
  // as wide as `aspect` (width / height) demands.
  static ScreenWindow fromFov(float fovDegrees, float aspect);
};

// A thin lens in place of the pinhole (Cook's depth of field): rays leave a disc of this radius
// about the eye, perpendicular to the view, and meet where the pinhole ray meets the plane at
// `focusDistance` along the view. Radius 0 is the pinhole.
struct Lens {
  float apertureRadius = 0;
  float focusDistance = 1;
};

// The lecture's pinhole camera: eye E, view vector V, up vector U, a screen window, and an image
// of width × height pixels with origin (xo, yo) = (0, 0) at the bottom left; optionally a lens.
class Camera {
 public:
  Camera(const Vec3& eye, const Vec3& view, const Vec3& up, const ScreenWindow& screen, int width,
         int height, const Lens& lens = {});

  // D = R·Do for image coordinates (xi, yi), y up, pixel centres at half-integers; not
  // normalized, exactly the lecture's direction.
  Vec3 direction(float xi, float yi) const;
  // The ray through a point of pixel (column, row), row 0 at the top of the screen, with
  // `offset` in [0,1)² inside the pixel ((0.5, 0.5) is the centre), through the lens point
  // that `lensSample` ∈ [0,1)² picks (ignored by a pinhole). Unit direction.
  Ray pixelRay(int column, int row, Vec2 offset, Vec2 lensSample = {0.5f, 0.5f}) const;

  bool hasLens() const { return lens_.apertureRadius > 0; }  // whether lensSample counts
  const Vec3& eye() const { return eye_; }
  const Vec3& axisX() const { return x_; }
  const Vec3& axisY() const { return y_; }
  const Vec3& axisZ() const { return z_; }

 private:
  Vec3 eye_, x_, y_, z_;  // R = (x' y' z') by columns
  ScreenWindow screen_;
  int height_;  // rows count down from the top: yi = height − row
  Lens lens_;
  float xScale_, yScale_;  // the screen window's extent over the image's: (right − left)/w
};

}  // namespace kousen
