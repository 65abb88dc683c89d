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
    const uint32_t n = uint32_t(cdf_.size());
    guide_.resize(std::max<uint32_t>(n, 1));
    uint32_t i = 0;
    for (uint32_t k = 0; k < guide_.size(); ++k) {
      const float u = float(k) / float(guide_.size());
      while (i + 1 < n && cdf_[i] <= u) ++i;
      guide_[k] = i;
    }
  }

  // min(upper_bound(cdf, u), size − 1): the entry i with cdf[i − 1] ≤ u < cdf[i].
  uint32_t find(float u) const {
    const float s = u * float(guide_.size());
    uint32_t i = guide_[std::min(uint32_t(std::max(s, 0.0f)), uint32_t(guide_.size() - 1))];
    // u·n may round up to the next step's start: the scan goes down as well as up.
    while (i > 0 && cdf_[i - 1] > u) --i;
    while (i + 1 < cdf_.size() && cdf_[i] <= u) ++i;
    return i;
  }

  size_t size() const { return cdf_.size(); }
  float operator[](size_t i) const { return cdf_[i]; }
  // Where entry i's share of [0, 1) begins.
  float lower(size_t i) const { return i ? cdf_[i - 1] : 0.0f; }

 private:
  std::vector<float> cdf_;
  std::vector<uint32_t> guide_;
};

}  // namespace kousen
