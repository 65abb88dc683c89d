#pragma once
// Directions uniform in the solid angle of a triangle seen from a point (Arvo 1995): the light
// sample of choice for triangle emitters that look large from the receiver, where sampling by
// area wastes most samples on the far part and gives 1/r² spikes near the light.

#include <optional>

#include "kousen/math/vec.h"

namespace kousen {

// The solid angle of the spherical triangle with unit vertices a, b, c (Van Oosterom and
// Strackee's formula, accurate for small and large triangles).
double sphericalTriangleArea(const Vec3& a, const Vec3& b, const Vec3& c);

// A unit direction uniform over the spherical triangle a, b, c (unit vectors) of area `area`
// (> 0); nothing if the triangle is degenerate.
std::optional<Vec3> sampleSphericalTriangle(const Vec3& a, const Vec3& b, const Vec3& c,
                                            double area, const Vec2& u);

}  // namespace kousen
