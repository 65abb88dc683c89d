#pragma once
// The words a user may write for a value of an enum (shape types, integrators, filters, …):
// one table per enum, so that reading, writing and the "did you mean" of a typo come from the
// same list.

#include <array>
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>

namespace kousen {

// Levenshtein distance: insertions, deletions and substitutions.
size_t editDistance(std::string_view a, std::string_view b);

// The candidate nearest to `word` if it is a likely typo of it (at most two edits), else none.
std::optional<std::string_view> closestName(std::string_view word,
                                            std::span<const std::string_view> candidates);

// "unknown integrator 'pth' (did you mean 'path'?); available: whitted, path".
std::string unknownNameMessage(std::string_view what, std::string_view word,
                               std::span<const std::string_view> names);

// A table of names for the values of E: `Names<E>::kWhat` says what they name ("integrator"),
// `Names<E>::kAll` pairs each name with its value. Specialised next to the descriptions.
template <class E>
struct Names;

template <class E>
constexpr auto namesOf() {
  std::array<std::string_view, Names<E>::kAll.size()> names{};
  for (size_t i = 0; i < names.size(); ++i) names[i] = Names<E>::kAll[i].first;
  return names;
}

template <class E>
std::optional<E> valueNamed(std::string_view name) {
  for (const auto& [n, v] : Names<E>::kAll)
    if (n == name) return v;
  return std::nullopt;
}

template <class E>
constexpr std::string_view nameOf(E value) {
  for (const auto& [n, v] : Names<E>::kAll)
    if (v == value) return n;
  return {};
}

}  // namespace kousen
