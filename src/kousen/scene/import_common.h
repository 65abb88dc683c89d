#pragma once
// What the scene importers (pbrt_import, mitsuba_import) share: descriptions of colours,
// transforms and cameras, where a line of an imported file is, and the RGB stand-ins for named
// spectra.

#include <optional>
#include <string>

#include "kousen/math/transform.h"
#include "kousen/scene/description.h"

namespace kousen {

// Where a construct of an imported file was written: "scene.pbrt:12" and what it is ("disk"),
// so that a message reads "scene.pbrt:12: disk.radius: must be > 0, got -1".
Origin importedOrigin(const std::string& file, int line, const std::string& what);

Colour colourOf(const Vec3& v);
// The transform as one matrix step of `owner`'s "transform".
TransformDesc transformSteps(const Transform& t, const Origin& owner);

// A Kousen camera for a camera frame placed by `worldFromCamera` (looking down its +z with +y
// up) whose image right is the camera-space direction `imageRight`, and whose screen window at
// distance 1 is [−right, right] × [−top, top]. Kousen's image right is view × up: where the
// frame has it the other way round, the window is written mirrored (left > right).
CameraDesc importedCamera(const Transform& worldFromCamera, const Vec3& imageRight, double right,
                          double top);

// The complex refractive index (η, k) of a metal by its chemical symbol (Au, Ag, Al, Cu, CuZn),
// as RGB (about 610, 550 and 465 nm; Mitsuba's RGB tables).
std::optional<std::pair<Vec3, Vec3>> metalIndex(const std::string& symbol);

}  // namespace kousen
