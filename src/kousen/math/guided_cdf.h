#pragma once
// Sampling a discrete distribution by inversion of its CDF in expected constant time: a guide
// table (Chen & Asau 1974) says, for each of n equal steps of u, where the search for u may
// start, and a short scan from there finds the entry. Inversion rather than an alias table
// (Walker, Vose): a point u maps to the entry a binary search would give, so stratified points
// stay stratified over the entries (an alias table sends neighbouring u to unrelated entries),
// and the samples are the very ones the binary search drew. With as many steps as entries the
// scan takes at most two steps on average, whatever the distribution (Devroye 1986, III.2.4).

#include <algorithm>
#include <cstdint>
#include <vector>

namespace kousen {

class GuidedCdf {
 public:
  GuidedCdf() = default;
  // `cdf` ascending in [0, 1] (the last entry 1, or the top of u's range).
  explicit GuidedCdf(std::vector<float> cdf) : cdf_(std::move(cdf)) {
    guide_.resize(std::max<size_t>(cdf_.size(), 1));
    fillGuide(
        uint32_t(cdf_.size()), [&](uint32_t i) { return cdf_[i]; },
        [&](uint32_t k, uint32_t i) { guide_[k] = i; });
  }

  // min(upper_bound(cdf, u), size − 1): the entry i with cdf[i − 1] ≤ u < cdf[i].
  uint32_t find(float u) const {
    return find(
        u, uint32_t(cdf_.size()), [&](uint32_t i) { return cdf_[i]; },
        [&](uint32_t k) { return guide_[k]; });
  }

  size_t size() const { return cdf_.size(); }
  float operator[](size_t i) const { return cdf_[i]; }
  // Where entry i's share of [0, 1) begins.
  float lower(size_t i) const { return i ? cdf_[i - 1] : 0.0f; }

  // The same for a CDF of n ≥ 1 entries kept elsewhere (interleaved with what a sample reads
  // next, so that one cache line serves both): cdf(i) reads entry i, and the guide's n steps
  // are written by setGuide(k, entry) and read by guide(k).
  template <class Cdf, class SetGuide>
  static void fillGuide(uint32_t n, const Cdf& cdf, const SetGuide& setGuide) {
    const uint32_t steps = std::max<uint32_t>(n, 1);
    uint32_t i = 0;
    for (uint32_t k = 0; k < steps; ++k) {
      const float u = float(k) / float(steps);
      while (i + 1 < n && cdf(i) <= u) ++i;
      setGuide(k, i);
    }
  }
  template <class Cdf, class Guide>
  static uint32_t find(float u, uint32_t n, const Cdf& cdf, const Guide& guide) {
    const uint32_t steps = std::max<uint32_t>(n, 1);
    uint32_t i = guide(std::min(uint32_t(std::max(u * float(steps), 0.0f)), steps - 1));
    // u·n may round up to the next step's start: the scan goes down as well as up.
    while (i > 0 && cdf(i - 1) > u) --i;
    while (i + 1 < n && cdf(i) <= u) ++i;
    return i;
  }

 private:
  std::vector<float> cdf_;
  std::vector<uint32_t> guide_;
};

}  // namespace kousen
