// Raw code look-ups of the invariant index (issue 7 goal: ≥ 2·10⁵ look-ups/s/core with recall
// ≥ 0.99 at σ = 0.5 px). Codes of random 50-point models (affine or similarity level, 6
// neighbours). Each query is a stored group whose five points are perturbed by N(0, 0.5²) px: its
// code and the box a query casts for it (GroupCodeBox: the unsorted values' ±kσ intervals,
// sorted), computed before timing. "recall" counts the look-ups whose answer holds the group's
// stored code; "candidates" is the mean number of codes returned.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <map>
#include <random>
#include <tuple>

#include "stratview/base/random.h"
#include "stratview/recognition/index.h"

namespace {

using namespace stratview;

struct Fixture {
  InvariantIndex index;
  std::vector<Vector2dList> models;
};

const Fixture& Index(int codes, IndexStructure structure, Stratum level) {
  static std::map<std::tuple<int, int, int>, Fixture> cache;
  const auto key = std::make_tuple(codes, static_cast<int>(structure), static_cast<int>(level));
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  IndexOptions o;
  o.level = level;
  o.sigma = 0.5;
  o.structure = structure;
  Fixture f{InvariantIndex(o), {}};
  Random rng(1);
  for (int m = 0; m * 50 * 15 < codes; ++m) {
    Vector2dList p;
    for (int i = 0; i < 50; ++i) p.emplace_back(rng.Uniform(0, 640), rng.Uniform(0, 480));
    f.index.AddModel("m" + std::to_string(m), p);
    f.models.push_back(p);
  }
  f.index.Build();
  return cache.emplace(key, std::move(f)).first->second;
}

struct Query {
  CodeBox box;
  std::uint32_t stored;  // the stored code of the unperturbed group
};

std::vector<Query> Queries(const Fixture& f, Stratum level, double sigmas, int n) {
  Random rng(2);
  std::vector<Query> out;
  while (static_cast<int>(out.size()) < n) {
    const Vector2dList& p =
        f.models[static_cast<size_t>(rng.Uniform(0, 1) * static_cast<double>(f.models.size() - 1))];
    const auto groups = InvariantIndex::Groups(p, 6);
    const auto& g =
        groups[static_cast<size_t>(rng.Uniform(0, 1) * static_cast<double>(groups.size() - 1))];
    Vector2dList five, noisy;
    for (int k = 0; k < 5; ++k) {
      five.push_back(p[static_cast<size_t>(g[static_cast<size_t>(k)])]);
      noisy.push_back(five.back() + Eigen::Vector2d(rng.Normal(0, 0.5), rng.Normal(0, 0.5)));
    }
    try {
      const Eigen::VectorXd exact = InvariantIndex::GroupCode(five, level);
      const CodeBox box = InvariantIndex::GroupCodeBox(noisy, level, 0.5, sigmas);
      // The stored code: the float-rounded exact code, found with a box of a few float ulps.
      const auto at = f.index.Candidates(exact, Eigen::VectorXd::Constant(exact.size(), 1e-6));
      for (const std::uint32_t i : at)
        if ((f.index.StoredCode(i) - exact).cwiseAbs().maxCoeff() < 1e-6) {
          out.push_back({box, i});
          break;
        }
    } catch (const std::invalid_argument&) {
    }
  }
  return out;
}

void BM_Lookup(benchmark::State& state) {
  const Stratum level = state.range(5) == 0   ? Stratum::projective
                        : state.range(5) == 1 ? Stratum::affine
                                              : Stratum::similarity;
  const Fixture& f =
      Index(static_cast<int>(state.range(0)), static_cast<IndexStructure>(state.range(1)), level);
  const double sigmas = static_cast<double>(state.range(2)) / 10.0;
  const size_t closest = static_cast<size_t>(state.range(3));
  const size_t max_hits = static_cast<size_t>(state.range(4));
  const std::vector<Query> queries = Queries(f, level, sigmas, 2000);
  long found = 0, lookups = 0, hits = 0;
  std::vector<long> per_query(queries.size(), -1);
  size_t q = 0;
  for (auto _ : state) {
    const Query& x = queries[q];
    const auto out = f.index.Candidates(x.box, closest, max_hits);
    hits += static_cast<long>(out.size());
    per_query[q] = static_cast<long>(out.size());
    found += std::find(out.begin(), out.end(), x.stored) != out.end();
    ++lookups;
    q = (q + 1) % queries.size();
  }
  per_query.erase(std::remove(per_query.begin(), per_query.end(), -1), per_query.end());
  std::sort(per_query.begin(), per_query.end());
  state.counters["median candidates"] = static_cast<double>(per_query[per_query.size() / 2]);
  state.counters["p99 candidates"] = static_cast<double>(per_query[per_query.size() * 99 / 100]);
  state.counters["lookups/s"] =
      benchmark::Counter(static_cast<double>(lookups), benchmark::Counter::kIsRate);
  state.counters["recall"] = static_cast<double>(found) / static_cast<double>(lookups);
  state.counters["candidates"] = static_cast<double>(hits) / static_cast<double>(lookups);
  state.counters["codes"] = static_cast<double>(f.index.num_codes());
}
// Arguments: codes, structure (0 k-d tree, 1 hash), box half-width in σ × 10, closest (0: every
// code in the box; 200: the 200 closest, what a query votes with by default), max hits (0: no
// limit; 2000: the query default — a code with more is skipped, and counts as a miss here),
// level (1 affine: 4 degrees of freedom; 2 similarity: 6).
BENCHMARK(BM_Lookup)
    ->ArgsProduct({{100000, 1000000}, {0}, {30, 35}, {0}, {0}, {1}})
    ->ArgsProduct({{100000, 1000000}, {0}, {35}, {200}, {2000}, {1}})
    ->ArgsProduct({{100000, 1000000}, {1}, {35}, {0}, {0}, {1}})
    ->ArgsProduct({{100000, 1000000}, {1}, {35}, {200}, {2000}, {1}})
    ->ArgsProduct({{100000, 1000000, 10000000}, {0}, {35}, {0}, {0}, {2}})
    ->ArgsProduct({{100000, 1000000, 10000000}, {0}, {35}, {200}, {2000}, {2}})
    ->Unit(benchmark::kMicrosecond);

}  // namespace
