// Internal (not installed): minimal samples and adaptive RANSAC over them, shared by the
// projective stage (8-point F, 6-point DLT resection) and the calibrated absolute pose (P3P). Fixed
// seed, so results are reproducible; the iteration count is re-derived from the best inlier ratio
// so far for the given confidence (Fischler & Bolles; Hartley & Zisserman's adaptive rule).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

namespace stratview {

// Minimal samples: k distinct indices of 0…n−1 (k ≤ n), uniformly, by a partial Fisher–Yates
// shuffle of a permutation kept between draws; reproducible from the seed.
class MinimalSampler {
 public:
  MinimalSampler(int n, std::uint32_t seed) : rng_(seed), idx_(static_cast<size_t>(n)) {
    for (int i = 0; i < n; ++i) idx_[static_cast<size_t>(i)] = i;
  }
  // Valid until the next draw.
  const std::vector<int>& Draw(int k) {
    const int n = static_cast<int>(idx_.size());
    for (int j = 0; j < k; ++j)
      std::swap(idx_[static_cast<size_t>(j)],
                idx_[static_cast<size_t>(j + static_cast<int>(rng_() % (n - j)))]);
    sample_.assign(idx_.begin(), idx_.begin() + k);
    return sample_;
  }

 private:
  std::mt19937 rng_;
  std::vector<int> idx_, sample_;
};

struct RansacSettings {
  double confidence = 0.9999;
  int min_iterations = 50;
  int max_iterations = 1000;
  std::uint32_t seed = 12345;
  // false: the best model has the most inliers (ties: the first); true: the lowest truncated
  // quadratic cost Σ min(e², threshold²) (MSAC, Torr & Zisserman 2000) — between models with
  // about as many inliers, the one that fits them better (e.g. the two poses of a planar scene).
  bool msac = false;
  // LO-RANSAC (Chum, Matas & Kittler 2003, the simple variant): each new best model's inliers are
  // fitted again — fit() called with all of them, so only for fits that take any number of data
  // ≥ the sample size (linear least squares) — up to this many times while that improves the
  // score; 0: none.
  int local_optimization_steps = 0;
};

struct RansacOutcome {
  std::vector<bool> inlier;  // of the best model; empty: no sample gave a model
  int num_inliers = 0;
  int iterations = 0;
};

// n data, minimal samples of `sample` indices. fit(subset) returns the number of models it
// found for the sample (0: a degenerate sample — legal data, not an error); error(m, i) is datum
// i's error under model m of the current sample; keep(m) is called when model m of the current
// sample becomes the best (by RansacSettings::msac).
template <typename Fit, typename Error, typename Keep>
RansacOutcome Ransac(int n, int sample, double threshold, const RansacSettings& s, Fit fit,
                     Error error, Keep keep) {
  RansacOutcome out;
  if (n < sample || sample <= 0) return out;
  MinimalSampler sampler(n, s.seed);
  int best_count = -1;
  double best_cost = std::numeric_limits<double>::infinity();
  const double t2 = threshold * threshold;
  int needed = s.max_iterations;
  // Scores model m of the current fit; makes it the best (keep(m)) if it beats the best so far.
  auto consider = [&](int m) {
    std::vector<bool> mask(n, false);
    int count = 0;
    double cost = 0.0;
    for (int i = 0; i < n; ++i) {
      const double e = error(m, i);
      if (e <= threshold)
        mask[i] = true, ++count, cost += e * e;
      else
        cost += t2;
    }
    if (s.msac ? !(cost < best_cost) : count <= best_count) return false;
    best_count = count, best_cost = cost, out.inlier = std::move(mask), out.num_inliers = count;
    keep(m);
    return true;
  };
  std::vector<int> inliers;
  for (int it = 0; it < needed; ++it) {
    out.iterations = it + 1;
    const int models = fit(sampler.Draw(sample));
    for (int m = 0; m < models; ++m) {
      if (!consider(m)) continue;
      // Local optimisation: the new best model's inliers fitted again while that improves it (the
      // sample's other models are not scored after it: fit() has replaced them).
      bool refitted = false;
      for (int step = 0; step < s.local_optimization_steps && best_count > sample; ++step) {
        inliers.clear();
        for (int i = 0; i < n; ++i)
          if (out.inlier[static_cast<size_t>(i)]) inliers.push_back(i);
        const int lo_models = fit(inliers);
        refitted = true;
        bool better = false;
        for (int j = 0; j < lo_models; ++j) better = consider(j) || better;
        if (!better) break;
      }
      const double w = static_cast<double>(best_count) / n;
      const double miss = 1.0 - std::pow(w, sample);
      const double k = miss <= 0.0 ? 0.0 : std::log(1.0 - s.confidence) / std::log(miss);
      needed = std::clamp(static_cast<int>(std::ceil(k)), s.min_iterations, s.max_iterations);
      if (refitted) break;
    }
  }
  return out;
}

}  // namespace stratview
