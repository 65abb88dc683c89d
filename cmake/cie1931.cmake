# The CIE 1931 2° standard observer's colour-matching functions x̄, ȳ, z̄ (95 values each, 5 nm
# apart from 360 to 830 nm) as a C++ table, read from Debian's colord-data (scripts/setup.sh
# installs it) when configuring: Mitsuba's RGB variants reduce sampled spectra with the same
# tabulation (src/kousen/scene/spectrum.cpp).
set(KOUSEN_CIE1931_CMF /usr/share/colord/cmf/CIE1931-2deg-XYZ.cmf CACHE FILEPATH
    "colord's CIE 1931 2-degree colour-matching functions")
if(NOT EXISTS "${KOUSEN_CIE1931_CMF}")
  message(FATAL_ERROR "${KOUSEN_CIE1931_CMF} is missing: install Debian's colord-data "
                      "(./scripts/setup.sh does)")
endif()
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${KOUSEN_CIE1931_CMF}")
file(READ "${KOUSEN_CIE1931_CMF}" cmf)
string(REGEX MATCH "SPECTRAL_START_NM[ \t]+([0-9.]+)" _ "${cmf}")
set(start ${CMAKE_MATCH_1})
string(REGEX MATCH "SPECTRAL_END_NM[ \t]+([0-9.]+)" _ "${cmf}")
set(end ${CMAKE_MATCH_1})
string(REGEX MATCH "BEGIN_DATA[\r\n]+(.*)[\r\n]+END_DATA" _ "${cmf}")
string(STRIP "${CMAKE_MATCH_1}" data)
string(REGEX REPLACE "[\r\n]+" ";" rows "${data}")
list(LENGTH rows count)
if(NOT start EQUAL 360 OR NOT end EQUAL 830 OR NOT count EQUAL 3)
  message(FATAL_ERROR "${KOUSEN_CIE1931_CMF}: expected x̄, ȳ, z̄ from 360 to 830 nm")
endif()
set(body "")
foreach(row IN LISTS rows)
  string(STRIP "${row}" row)
  string(REGEX REPLACE "[ \t]+" "f, " row "${row}")
  string(APPEND body "    {${row}f},\n")
endforeach()
file(CONFIGURE OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/generated/kousen/scene/cie1931.h" CONTENT
"#pragma once
// Generated from ${KOUSEN_CIE1931_CMF} by cmake/cie1931.cmake: the CIE 1931 2° observer's
// x̄, ȳ, z̄, 5 nm apart from 360 to 830 nm.
namespace kousen {
inline constexpr float kCie1931Start = 360, kCie1931End = 830;
inline constexpr int kCie1931Samples = 95;
inline constexpr float kCie1931[3][95] = {
${body}};
}  // namespace kousen
")
