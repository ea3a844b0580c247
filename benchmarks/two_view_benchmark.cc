// Google Benchmark timings of the two-view core. Run: build/release/benchmarks/stratview_benchmarks
// Speed targets live here, never in unit tests.
#include <benchmark/benchmark.h>

#include "stratview/affine/infinity_homography.h"
#include "stratview/base/random.h"
#include "stratview/camera/camera.h"
#include "stratview/metric/euclidean.h"
#include "stratview/projective/reconstruction.h"
#include "stratview/projective/two_view.h"

namespace stratview {
namespace {

void BM_DecomposeCamera(benchmark::State& state) {
  Random rng(1);
  const Matrix3x4d P = rng.Camera();
  for (auto _ : state) benchmark::DoNotOptimize(DecomposeCamera(P));
}
BENCHMARK(BM_DecomposeCamera);

void BM_FundamentalFromProjections(benchmark::State& state) {
  Random rng(2);
  const Matrix3x4d P1 = rng.Camera(), P2 = rng.Camera();
  for (auto _ : state) benchmark::DoNotOptimize(FundamentalFromProjections(P1, P2));
}
BENCHMARK(BM_FundamentalFromProjections);

void BM_Epipoles(benchmark::State& state) {
  Random rng(3);
  const Eigen::Matrix3d F = FundamentalFromProjections(rng.Camera(), rng.Camera());
  for (auto _ : state) benchmark::DoNotOptimize(Epipoles(F));
}
BENCHMARK(BM_Epipoles);

void BM_CanonicalProjective(benchmark::State& state) {
  Random rng(4);
  const Matrix3x4d P1 = rng.Camera(), P2 = rng.Camera();
  for (auto _ : state) benchmark::DoNotOptimize(CanonicalProjective(P1, P2));
}
BENCHMARK(BM_CanonicalProjective);

void BM_TriangulateDlt(benchmark::State& state) {
  Random rng(5);
  const Matrix3x4d P1 = rng.Camera(), P2 = rng.Camera();
  const Eigen::Vector4d X = rng.PointNearOrigin();
  const Matrix34dList Ps = {P1, P2};
  const Vector3dList xs = {P1 * X, P2 * X};
  for (auto _ : state) benchmark::DoNotOptimize(TriangulatePoint(Ps, xs));
}
BENCHMARK(BM_TriangulateDlt);

void BM_TriangulateRefined(benchmark::State& state) {
  Random rng(6);
  const Matrix3x4d P1 = rng.Camera(), P2 = rng.Camera();
  const Eigen::Vector4d X = rng.PointNearOrigin();
  const Matrix34dList Ps = {P1, P2};
  Vector3dList xs = {P1 * X, P2 * X};
  xs[0] /= xs[0].z();
  xs[0].x() += 0.5;
  for (auto _ : state) benchmark::DoNotOptimize(TriangulatePointRefined(Ps, xs));
}
BENCHMARK(BM_TriangulateRefined);

void BM_DecomposeEssential(benchmark::State& state) {
  Random rng(7);
  const Eigen::Matrix3d A = rng.Intrinsics();
  const Matrix3x4d P1 = rng.CameraWithIntrinsics(A), P2 = rng.CameraWithIntrinsics(A);
  const RelativeMotion m = RelativeMotionFromProjections(P1, P2);
  Vector3dList x1, x2;
  for (int i = 0; i < state.range(0); ++i) {
    const Eigen::Vector4d X = rng.PointNearOrigin();
    x1.push_back(A.inverse() * (P1 * X));
    x2.push_back(A.inverse() * (P2 * X));
  }
  const Eigen::Matrix3d E = EssentialFromMotion(m.R, m.T);
  for (auto _ : state) benchmark::DoNotOptimize(DecomposeEssential(E, x1, x2));
}
BENCHMARK(BM_DecomposeEssential)->Arg(1)->Arg(10)->Arg(100);

}  // namespace
}  // namespace stratview
