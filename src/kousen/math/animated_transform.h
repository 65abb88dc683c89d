#pragma once

#include "kousen/math/transform.h"

namespace kousen {

// A transform that moves during the shutter, from `start` (time 0) to `end` (time 1), for
// motion blur. Interpolating matrices entry by entry would shrink and shear a rotating object;
// instead each end is decomposed as translation · rotation · stretch (a polar decomposition,
// Shoemake and Duff 1992) and the parts are interpolated: translation and stretch linearly,
// rotation by quaternion slerp along the shorter arc (as pbrt's AnimatedTransform does).
class AnimatedTransform {
 public:
  AnimatedTransform(const Transform& start, const Transform& end);

  Transform at(float time) const;
  // A bound on the speed (distance per unit of time) of any point within `radius` of the
  // local origin.
  double maxSpeed(double radius) const;

 private:
  struct Parts {
    double translation[3];
    double rotation[4];    // unit quaternion (w, x, y, z)
    double stretch[3][3];  // symmetric
  };
  static Parts decompose(const Matrix4& m);

  Transform start_, end_;
  Parts a_, b_;
  double angle_;  // of the rotation from start to end, radians
};

}  // namespace kousen
