// Raw code look-ups of the invariant index (issue 7 goal: ≥ 2·10⁵ look-ups/s/core with recall
// ≥ 0.99 at σ = 0.5 px). Codes of random 50-point models (affine level); each look-up is a stored
// code perturbed by its typical noise (the propagated σ of a group at 0.5 px) and searched with
// the ±3σ box the query path uses; "recall" counts look-ups whose box contains the original code.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <map>
#include <random>

#include "stratview/base/random.h"
#include "stratview/recognition/index.h"

namespace {

using namespace stratview;

const InvariantIndex& Index(int codes, IndexStructure structure) {
  static std::map<std::pair<int, int>, InvariantIndex> cache;
  const auto key = std::make_pair(codes, static_cast<int>(structure));
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  IndexOptions o;
  o.level = Stratum::affine;
  o.sigma = 0.5;
  o.structure = structure;
  InvariantIndex idx(o);
  Random rng(1);
  for (int m = 0; m * 50 * 15 < codes; ++m) {
    Vector2dList p;
    for (int i = 0; i < 50; ++i) p.emplace_back(rng.Uniform(0, 640), rng.Uniform(0, 480));
    idx.AddModel("m" + std::to_string(m), p);
  }
  idx.Build();
  return cache.emplace(key, std::move(idx)).first->second;
}

void BM_Lookup(benchmark::State& state) {
  const InvariantIndex& idx = Index(static_cast<int>(state.range(0)), static_cast<IndexStructure>(state.range(1)));
  std::mt19937 rng(2);
  // The median per-dimension σ of affine codes at 0.5 px, propagated on groups of a random model.
  static const Eigen::VectorXd sd = [] {
    Random r(3);
    Vector2dList p;
    for (int i = 0; i < 50; ++i) p.emplace_back(r.Uniform(0, 640), r.Uniform(0, 480));
    std::vector<std::vector<double>> s(10);
    for (const auto& g : InvariantIndex::Groups(p, 6)) {
      Vector2dList five;
      for (int k = 0; k < 5; ++k) five.push_back(p[static_cast<size_t>(g[static_cast<size_t>(k)])]);
      try {
        const Uncertain u = InvariantIndex::GroupCodeWithCovariance(five, Stratum::affine, 0.5);
        for (int d = 0; d < 10; ++d) s[static_cast<size_t>(d)].push_back(std::sqrt(u.covariance(d, d)));
      } catch (const std::invalid_argument&) {
      }
    }
    Eigen::VectorXd out(10);
    for (int d = 0; d < 10; ++d) {
      auto& v = s[static_cast<size_t>(d)];
      std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
      out(d) = v[v.size() / 2];
    }
    return out;
  }();
  std::normal_distribution<double> noise(0, 1);
  const Eigen::VectorXd tol = 3 * sd;
  long found = 0, lookups = 0, hits = 0;
  for (auto _ : state) {
    const size_t i = rng() % idx.num_codes();
    Eigen::VectorXd c = idx.StoredCode(i);
    for (int d = 0; d < c.size(); ++d) c(d) += sd(d) * noise(rng);
    const auto out = idx.Candidates(c, tol);
    hits += static_cast<long>(out.size());
    found += std::find(out.begin(), out.end(), static_cast<std::uint32_t>(i)) != out.end();
    ++lookups;
  }
  state.counters["lookups/s"] = benchmark::Counter(static_cast<double>(lookups), benchmark::Counter::kIsRate);
  state.counters["recall"] = static_cast<double>(found) / static_cast<double>(lookups);
  state.counters["candidates"] = static_cast<double>(hits) / static_cast<double>(lookups);
  state.counters["codes"] = static_cast<double>(idx.num_codes());
}
BENCHMARK(BM_Lookup)->Args({100000, 0})->Args({1000000, 0})->Args({100000, 1})->Args({1000000, 1})->Unit(benchmark::kMicrosecond);

}  // namespace
