#pragma once
// A sampled spectrum reduced to linear sRGB as Mitsuba 3's RGB variants reduce the spectra of
// a scene file: its values scaled so that a unit spectrum has luminance 1 (MI_CIE_Y_NORMALIZATION
// = 1/106.7502593994140625), multiplied by the CIE 1931 colour-matching functions (5 nm
// tabulation, linear between) at 1000 points spread over 360–830 nm where the spectrum is
// defined (piecewise linear between its samples, zero outside them), summed with weight
// 470 nm/1000, taken from XYZ to linear sRGB, and clamped to [0, 1] for a bounded quantity (a
// reflectance) or at 0 for an unbounded one (an emitter's radiance).

#include <utility>
#include <vector>

#include "kousen/math/vec.h"

namespace kousen {

// `samples`: (wavelength in nm, value) pairs, at least two, wavelengths ascending.
Vec3 spectrumToLinearSrgb(const std::vector<std::pair<double, double>>& samples, bool bounded);

// The colour-matching functions x̄, ȳ, z̄ at a wavelength (nm), linear between the table's.
Vec3 cie1931(double wavelength);

}  // namespace kousen
