#include "kousen/util/names.h"

#include <fmt/format.h>

#include <algorithm>
#include <limits>
#include <vector>

namespace kousen {

size_t editDistance(std::string_view a, std::string_view b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] != b[j - 1])});
      diag = up;
    }
  }
  return row[b.size()];
}

std::optional<std::string_view> closestName(std::string_view word,
                                            std::span<const std::string_view> candidates) {
  std::optional<std::string_view> best;
  size_t bestDistance = std::numeric_limits<size_t>::max();
  for (std::string_view c : candidates) {
    const size_t d = editDistance(word, c);
    if (d < bestDistance) bestDistance = d, best = c;
  }
  // Two edits turn any word of two letters into any other: that is no typo.
  if (bestDistance > 2 || bestDistance >= word.size()) return std::nullopt;
  return best;
}

std::string unknownNameMessage(std::string_view what, std::string_view word,
                               std::span<const std::string_view> names) {
  std::string available;
  for (std::string_view n : names)
    available += fmt::format("{}{}", available.empty() ? "" : ", ", n);
  const auto guess = closestName(word, names);
  return fmt::format("unknown {} '{}'{}; available: {}", what, word,
                     guess ? fmt::format(" (did you mean '{}'?)", *guess) : "", available);
}

}  // namespace kousen
