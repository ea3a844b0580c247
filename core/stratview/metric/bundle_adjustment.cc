#include "stratview/metric/bundle_adjustment.h"

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <Eigen/Dense>
#include <Eigen/Sparse>
#ifdef STRATVIEW_HAVE_CHOLMOD
#include <Eigen/CholmodSupport>
#endif
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>

#include "stratview/base/ceres_solver.h"
#include "stratview/base/check.h"
#include "stratview/base/homogeneous.h"
#include "stratview/base/quiet_ceres.h"
#include "stratview/camera/camera.h"
#include "stratview/camera/distortion.h"
#include "stratview/metric/model_ladder.h"
#include "stratview/metric/reprojection_costs.h"

namespace stratview {

namespace {

// Holds the listed coordinates of a parameter block (of `size`) at their start values.
void HoldFixed(ceres::Problem& problem, double* block, int size, const std::vector<int>& fixed) {
  if (!problem.HasParameterBlock(block) || fixed.empty()) return;
  if (static_cast<int>(fixed.size()) == size) {
    problem.SetParameterBlockConstant(block);
  } else {
    problem.SetManifold(block, new ceres::SubsetManifold(size, fixed));
  }
}

double Rms(const MetricBundleResult& r, const std::vector<Observation>& obs) {
  double sum = 0.0;
  for (const auto& o : obs) sum += (r.Project(o.camera, r.points[o.point]) - o.x).squaredNorm();
  return std::sqrt(sum / static_cast<double>(obs.size()));
}

}  // namespace

void MetricBundleOptions::Check() const {
  STRATVIEW_CHECK(max_iterations > 0, "max_iterations must be positive");
  CheckPositive(function_tolerance, "function_tolerance");
  CheckPositive(initial_trust_region_radius, "initial_trust_region_radius");
  STRATVIEW_CHECK(std::isfinite(huber_delta) && huber_delta >= 0.0, "huber_delta must be ≥ 0");
  STRATVIEW_CHECK(num_threads >= 0, "num_threads must be ≥ 0");
  STRATVIEW_CHECK(dense_schur_max_cameras >= 0, "dense_schur_max_cameras must be ≥ 0");
  STRATVIEW_CHECK(radial_coefficients >= 0 && radial_coefficients <= 2,
                  "radial_coefficients must be 0, 1 or 2, got " << radial_coefficients);
  for (const auto& d : initial_distortion) CheckFinite(d, "initial_distortion");
  STRATVIEW_CHECK(std::isfinite(focal_prior) && focal_prior >= 0.0, "focal_prior must be ≥ 0");
  if (focal_prior > 0.0) CheckPositive(focal_prior_sigma, "focal_prior_sigma");
  CheckPositive(prior_noise, "prior_noise");
}

Eigen::Vector2d MetricBundleResult::Project(int view, const Eigen::Vector3d& X) const {
  const Eigen::Vector3d Xc = R[view] * X + t[view];
  if (distortion.empty()) return (A[view] * Xc).hnormalized();
  return ProjectWithDistortion(A[view], distortion[view], Xc);
}

Matrix34dList MetricBundleResult::Cameras() const {
  Matrix34dList P;
  for (size_t i = 0; i < R.size(); ++i) P.push_back(ComposeCamera(A[i], R[i], t[i]));
  return P;
}

namespace {

// The parameter blocks and the Ceres problem of a metric adjustment, at the start values.
struct MetricProblemState {
  std::vector<size_t> group;  // intrinsics (and distortion) block of each view
  std::vector<Eigen::Matrix<double, 5, 1>> K;
  std::vector<Eigen::Matrix<double, 6, 1>> pose;
  std::vector<Eigen::Vector4d> dist;
  MetricBundleResult r;  // the start (points are the point blocks)
  ceres::Problem problem;
};

// The contract of the metric adjustment's input (std::invalid_argument): options, indices and
// observations.
void CheckMetricInput(const Matrix34dList& cameras, const Vector3dList& points,
                      const std::vector<Observation>& observations,
                      const MetricBundleOptions& options) {
  options.Check();
  STRATVIEW_CHECK(!cameras.empty() && !observations.empty(), "no cameras or no observations");
  for (const auto& o : observations) {
    STRATVIEW_CHECK(o.camera >= 0 && o.camera < static_cast<int>(cameras.size()),
                    "observation camera index out of range");
    STRATVIEW_CHECK(o.point >= 0 && o.point < static_cast<int>(points.size()),
                    "observation point index out of range");
    CheckFinite(o.x, "observation");
  }
}

// Why the start cannot be adjusted (a camera not finite, a point not finite); empty if it can.
std::string MetricStartDefect(const Matrix34dList& cameras, const Vector3dList& points) {
  for (size_t i = 0; i < cameras.size(); ++i) {
    const std::string name = "camera " + std::to_string(i);
    std::string defect = FiniteCameraDefect(cameras[i], name.c_str());
    if (!defect.empty()) return defect;
  }
  for (const auto& X : points)
    if (!X.allFinite()) return "point contains NaN or Inf";
  return {};
}

void BuildMetricProblem(const Matrix34dList& cameras, const Vector3dList& points,
                        const std::vector<Observation>& observations,
                        const MetricBundleOptions& options, MetricProblemState* state) {
  MetricBundleResult& r = state->r;
  const size_t n = cameras.size();
  // Intrinsics block of each view: options.intrinsics_groups, else one shared or one per view.
  std::vector<size_t>& group = state->group;
  group.resize(n);
  size_t blocks = options.shared_intrinsics ? 1 : n;
  if (!options.intrinsics_groups.empty()) {
    STRATVIEW_CHECK(options.intrinsics_groups.size() == n, "intrinsics_groups: one group per view ("
                                                               << n << "), got "
                                                               << options.intrinsics_groups.size());
    blocks = 0;
    for (int g : options.intrinsics_groups) {
      STRATVIEW_CHECK(g >= 0, "intrinsics_groups must be ≥ 0");
      blocks = std::max(blocks, static_cast<size_t>(g) + 1);
    }
  }
  for (size_t i = 0; i < n; ++i)
    group[i] = !options.intrinsics_groups.empty()
                   ? static_cast<size_t>(options.intrinsics_groups[i])
                   : (options.shared_intrinsics ? 0 : i);
  auto& K = state->K;
  K.resize(blocks);
  std::vector<bool> started(blocks, false);
  auto& pose = state->pose;
  pose.resize(n);
  const size_t nd = blocks;
  STRATVIEW_CHECK(options.initial_distortion.size() <= 1 || options.initial_distortion.size() == n,
                  "initial_distortion: give none, one or one per view");
  auto& dist = state->dist;
  dist.assign(nd, Eigen::Vector4d::Zero());
  for (size_t i = n; i-- > 0;)  // each block starts from the distortion of its first view
    if (!options.initial_distortion.empty())
      dist[group[i]] = options.initial_distortion[options.initial_distortion.size() == 1 ? 0 : i];
  for (size_t k = 0; k < nd; ++k) {
    if (options.radial_coefficients < 2) dist[k](1) = 0.0;
    if (options.radial_coefficients < 1) dist[k](0) = 0.0;
    if (!options.tangential) dist[k].tail<2>().setZero();
  }
  for (size_t i = 0; i < n; ++i) {
    const CameraDecomposition d = DecomposeCamera(cameras[i]);
    r.A.push_back(d.A);
    r.R.push_back(d.R);
    r.t.push_back(d.T);
    ceres::RotationMatrixToAngleAxis(ceres::ColumnMajorAdapter3x3(d.R.data()), pose[i].data());
    pose[i].tail<3>() = d.T;
    if (!started[group[i]])
      started[group[i]] = true, K[group[i]] << d.A(0, 0), d.A(1, 1) / d.A(0, 0), d.A(0, 2),
      d.A(1, 2), d.A(0, 1);
    if (options.square_pixels) K[group[i]](1) = 1.0;
    if (options.zero_skew) K[group[i]](4) = 0.0;
  }
  r.points = points;
  for (size_t i = 0; i < n; ++i) {  // the start actually used
    const auto& k = K[group[i]];
    r.A[i] << k(0), k(4), k(2), 0.0, k(1) * k(0), k(3), 0.0, 0.0, 1.0;
    r.distortion.push_back(dist[group[i]]);
  }
  r.initial_rms = Rms(r, observations);

  ceres::Problem& problem = state->problem;
  ceres::LossFunction* loss =
      options.huber_delta > 0.0 ? new ceres::HuberLoss(options.huber_delta) : nullptr;
  const bool pinhole = options.radial_coefficients == 0 && !options.tangential;  // dist stays zero
  for (const auto& o : observations) {
    const size_t k = group[static_cast<size_t>(o.camera)];
    if (pinhole)
      problem.AddResidualBlock(new PinholeReprojectionAnalytic(o.x), loss, K[k].data(),
                               pose[o.camera].data(), r.points[o.point].data());
    else
      problem.AddResidualBlock(new MetricReprojectionAnalytic(o.x), loss, K[k].data(),
                               dist[k].data(), pose[o.camera].data(), r.points[o.point].data());
  }
  if (options.focal_prior > 0.0) {
    for (auto& k : K)
      if (problem.HasParameterBlock(k.data()))
        problem.AddResidualBlock(
            FocalPriorCost::Create(options.focal_prior,
                                   options.prior_noise / options.focal_prior_sigma),
            nullptr, k.data());
  }
  std::vector<int> fixed_dist;
  if (options.radial_coefficients < 1) fixed_dist.push_back(0);
  if (options.radial_coefficients < 2) fixed_dist.push_back(1);
  if (!options.tangential) fixed_dist.insert(fixed_dist.end(), {2, 3});
  for (auto& d : dist) HoldFixed(problem, d.data(), 4, fixed_dist);
  // The gauge: the pose of the first view with observations is held — view 0 unless it has none
  // (a view without observations is not in the problem and keeps its start; holding view 0's
  // pose then aborted the process inside Ceres).
  for (int v : options.constant_views) {
    STRATVIEW_CHECK(v >= 0 && static_cast<size_t>(v) < n,
                    "constant_views: view " << v << " out of range [0, " << n << ")");
    if (problem.HasParameterBlock(pose[v].data()))
      problem.SetParameterBlockConstant(pose[v].data());
  }
  for (size_t i = 0; i < n && options.constant_views.empty(); ++i)
    if (problem.HasParameterBlock(pose[i].data())) {
      problem.SetParameterBlockConstant(pose[i].data());
      break;
    }
  std::vector<int> fixed;
  if (!options.refine_focal) fixed.push_back(0);
  if (options.square_pixels || !options.refine_aspect) fixed.push_back(1);
  if (!options.refine_principal_point) fixed.insert(fixed.end(), {2, 3});
  if (!options.refine_skew || options.zero_skew) fixed.push_back(4);
  for (auto& k : K) HoldFixed(problem, k.data(), 5, fixed);
}

}  // namespace

MetricBundleResult BundleAdjustMetric(const Matrix34dList& cameras, const Vector3dList& points,
                                      const std::vector<Observation>& observations,
                                      const MetricBundleOptions& options) {
  MetricBundleAttempt a = TryBundleAdjustMetric(cameras, points, observations, options);
  STRATVIEW_CHECK(a.result.has_value(), a.failure);
  return *std::move(a.result);
}

MetricBundleAttempt TryBundleAdjustMetric(const Matrix34dList& cameras, const Vector3dList& points,
                                          const std::vector<Observation>& observations,
                                          const MetricBundleOptions& options) {
  CheckMetricInput(cameras, points, observations, options);
  if (std::string defect = MetricStartDefect(cameras, points); !defect.empty())
    return {std::nullopt, std::move(defect)};
  MetricProblemState state;
  BuildMetricProblem(cameras, points, observations, options, &state);
  MetricBundleResult& r = state.r;
  auto& K = state.K;
  auto& pose = state.pose;
  auto& dist = state.dist;
  const auto& group = state.group;
  ceres::Problem& problem = state.problem;
  const size_t n = cameras.size();
  ceres::Solver::Options so;
  so.max_num_iterations = options.max_iterations;
  so.function_tolerance = options.function_tolerance;
  so.initial_trust_region_radius = options.initial_trust_region_radius;
  ChooseSchurSolver(static_cast<int>(n), options.dense_schur_max_cameras, &so);
  so.logging_type = ceres::SILENT;
  so.num_threads = CeresThreads(options.num_threads, static_cast<int>(observations.size()));
  ceres::Solver::Summary summary;
  {
    const ScopedQuietCeresLog quiet;  // the scale gauge makes some LM steps fail; they recover
    ceres::Solve(so, &problem, &summary);
  }
  r.iterations = static_cast<int>(summary.iterations.size());
  for (size_t i = 0; i < n; ++i) {
    const auto& k = K[group[i]];
    Eigen::Matrix3d A;
    A << k(0), k(4), k(2), 0.0, k(1) * k(0), k(3), 0.0, 0.0, 1.0;
    r.A[i] = A;
    r.distortion[i] = dist[group[i]];
    ceres::AngleAxisToRotationMatrix(pose[i].data(), ceres::ColumnMajorAdapter3x3(r.R[i].data()));
    r.t[i] = pose[i].tail<3>();
  }
  r.final_rms = Rms(r, observations);
  r.cost = 0.5 * r.final_rms * r.final_rms * static_cast<double>(observations.size());
  if (options.focal_prior > 0.0) {
    const double w = options.prior_noise / options.focal_prior_sigma;
    for (const auto& k : K) r.cost += 0.5 * std::pow(w * (k(0) - options.focal_prior), 2);
  }
  if (!std::isfinite(r.final_rms)) return {std::nullopt, "metric bundle adjustment diverged"};
  return {std::move(r), {}};
}

namespace {

// The lower block triangle of a symmetric matrix over consecutive column blocks (block b holds
// columns [start[b], start[b + 1])), only the block pairs ever touched stored.
class SymmetricBlocks {
 public:
  explicit SymmetricBlocks(std::vector<int> start) : start_(std::move(start)) {}
  // Block (i, j), i ≥ j, zero when new. The reference is valid until the next call.
  Eigen::MatrixXd& At(int i, int j) {
    const std::uint64_t key = (static_cast<std::uint64_t>(i) << 32) | static_cast<std::uint32_t>(j);
    const auto [it, fresh] = index_.try_emplace(key, blocks_.size());
    if (fresh) {
      pairs_.emplace_back(i, j);
      blocks_.push_back(Eigen::MatrixXd::Zero(Size(i), Size(j)));
    }
    return blocks_[it->second];
  }
  // += v vᵀ for the sparse vector v given as (column, value) entries.
  void AddOuter(std::vector<std::pair<int, double>>& v, const std::vector<int>& block_of) {
    std::sort(v.begin(), v.end());
    size_t a = 0;
    seg_.clear();
    for (size_t k = 1; k <= v.size(); ++k)
      if (k == v.size() ||
          block_of[static_cast<size_t>(v[k].first)] != block_of[static_cast<size_t>(v[a].first)]) {
        seg_.emplace_back(a, k);
        a = k;
      }
    for (size_t s = 0; s < seg_.size(); ++s)
      for (size_t t = 0; t <= s; ++t) {
        const int bi = block_of[static_cast<size_t>(v[seg_[s].first].first)],
                  bj = block_of[static_cast<size_t>(v[seg_[t].first].first)];
        Eigen::MatrixXd& M = At(bi, bj);
        for (size_t p = seg_[s].first; p < seg_[s].second; ++p)
          for (size_t q = seg_[t].first; q < seg_[t].second; ++q)
            M(v[p].first - start_[bi], v[q].first - start_[bj]) += v[p].second * v[q].second;
      }
  }
  int Size(int b) const { return start_[b + 1] - start_[b]; }
  int Columns() const { return start_.back(); }
  Eigen::MatrixXd Dense() const {
    Eigen::MatrixXd S = Eigen::MatrixXd::Zero(Columns(), Columns());
    for (size_t k = 0; k < blocks_.size(); ++k) {
      const auto [i, j] = pairs_[k];
      S.block(start_[i], start_[j], Size(i), Size(j)) += blocks_[k];
      if (i != j) S.block(start_[j], start_[i], Size(j), Size(i)) += blocks_[k].transpose();
    }
    return 0.5 * (S + S.transpose());
  }
  // The lower triangle without row and column `drop` (none when < 0).
  Eigen::SparseMatrix<double> SparseLower(int drop) const {
    std::vector<Eigen::Triplet<double>> t;
    auto at = [drop](int c) { return c - (drop >= 0 && c > drop ? 1 : 0); };
    for (size_t k = 0; k < blocks_.size(); ++k) {
      const auto [i, j] = pairs_[k];
      const Eigen::MatrixXd& M = blocks_[k];
      for (int r = 0; r < Size(i); ++r)
        for (int c = 0; c < (i == j ? r + 1 : Size(j)); ++c) {
          const int row = start_[i] + r, col = start_[j] + c;
          if (row == drop || col == drop) continue;
          t.emplace_back(at(row), at(col), i == j ? 0.5 * (M(r, c) + M(c, r)) : M(r, c));
        }
    }
    const int n = Columns() - (drop >= 0 ? 1 : 0);
    Eigen::SparseMatrix<double> S(n, n);
    S.setFromTriplets(t.begin(), t.end());
    return S;
  }
  Eigen::VectorXd Times(const Eigen::VectorXd& x) const {
    Eigen::VectorXd y = Eigen::VectorXd::Zero(Columns());
    for (size_t k = 0; k < blocks_.size(); ++k) {
      const auto [i, j] = pairs_[k];
      y.segment(start_[i], Size(i)) += blocks_[k] * x.segment(start_[j], Size(j));
      if (i != j)
        y.segment(start_[j], Size(j)) += blocks_[k].transpose() * x.segment(start_[i], Size(i));
    }
    return y;
  }
  double MaxAbs() const {
    double m = 0.0;
    for (const auto& b : blocks_) m = std::max(m, b.cwiseAbs().maxCoeff());
    return m;
  }

 private:
  std::vector<int> start_;
  std::unordered_map<std::uint64_t, size_t> index_;
  std::vector<std::pair<int, int>> pairs_;
  std::vector<Eigen::MatrixXd> blocks_;
  std::vector<std::pair<size_t, size_t>> seg_;
};

}  // namespace

namespace ladder_internal {

std::optional<IntrinsicsUncertainty> MetricIntrinsicsUncertainty(
    const MetricBundleResult& fit, const std::vector<Observation>& observations,
    const MetricBundleOptions& options, int dense_max_columns) {
  STRATVIEW_CHECK(fit.distortion.size() == fit.A.size() && fit.R.size() == fit.A.size() &&
                      fit.t.size() == fit.A.size(),
                  "the fit must come from BundleAdjustMetric (one A, R, t, distortion per view)");
  MetricBundleOptions o = options;
  o.initial_distortion = fit.distortion;
  const Matrix34dList cameras = fit.Cameras();
  CheckMetricInput(cameras, fit.points, observations, o);
  const std::string defect = MetricStartDefect(cameras, fit.points);
  STRATVIEW_CHECK(defect.empty(), defect);
  IntrinsicsUncertainty u;
  // The refined coordinates of (f, aspect, cx, cy, skew), as BuildMetricProblem holds the others:
  // they are the tangent coordinates of the intrinsics block, in this order.
  const bool held[5] = {!o.refine_focal, o.square_pixels || !o.refine_aspect,
                        !o.refine_principal_point, !o.refine_principal_point,
                        !o.refine_skew || o.zero_skew};
  for (int c = 0; c < 5; ++c)
    if (!held[c]) u.coords.push_back(c);
  if (u.coords.empty()) return std::nullopt;
  MetricProblemState state;
  BuildMetricProblem(cameras, fit.points, observations, o, &state);
  ceres::Problem& problem = state.problem;
  // Columns: view 0's intrinsics block first (its tangent coordinates are u.coords), the other
  // camera-side blocks, then one 3-column block per point. Constant blocks are left out (they are
  // not parameters).
  double* const k0 = state.K[state.group[0]].data();
  u.f = state.K[state.group[0]](0);
  std::vector<double*> blocks{k0};
  auto add = [&](double* b) {
    if (b != k0 && problem.HasParameterBlock(b) && !problem.IsParameterBlockConstant(b))
      blocks.push_back(b);
  };
  for (auto& k : state.K) add(k.data());
  for (auto& d : state.dist) add(d.data());
  for (auto& p : state.pose) add(p.data());
  int camera_cols = 0;
  for (double* b : blocks) camera_cols += problem.ParameterBlockTangentSize(b);
  std::vector<int> point_of_block;
  for (size_t p = 0; p < state.r.points.size(); ++p)
    if (problem.HasParameterBlock(state.r.points[p].data())) {
      blocks.push_back(state.r.points[p].data());
      point_of_block.push_back(static_cast<int>(p));
    }
  ceres::Problem::EvaluateOptions eo;
  eo.parameter_blocks = blocks;
  double cost = 0.0;
  ceres::CRSMatrix J;
  if (!problem.Evaluate(eo, &cost, nullptr, nullptr, &J)) return std::nullopt;
  // Information JᵀJ with the points eliminated: S = Hcc − Σ_p Hcp Hpp⁻¹ Hpc (the reduced camera
  // system of bundle adjustment), block-sparse over the camera-side parameter blocks: a block
  // pair is nonzero only when a point is seen through both (dense, S took nc² doubles and its
  // factorisation nc³/3 operations — tens of seconds at 1000 views).
  const int nc = camera_cols;
  const size_t np = point_of_block.size();
  const size_t nb = blocks.size() - np;  // camera-side blocks
  std::vector<int> block_start(nb + 1, 0), block_of(static_cast<size_t>(nc));
  for (size_t b = 0; b < nb; ++b) {
    block_start[b + 1] = block_start[b] + problem.ParameterBlockTangentSize(blocks[b]);
    for (int c = block_start[b]; c < block_start[b + 1]; ++c)
      block_of[static_cast<size_t>(c)] = static_cast<int>(b);
  }
  // Each row's point (−1: none) and its 3 columns of J.
  auto row_point = [&](int row, Eigen::Vector3d* jp) {
    int point = -1;
    jp->setZero();
    for (int e = J.rows[row]; e < J.rows[row + 1]; ++e)
      if (const int c = J.cols[e]; c >= nc) point = (c - nc) / 3, (*jp)((c - nc) % 3) = J.values[e];
    return point;
  };
  std::vector<Eigen::Matrix3d> Hpp(np, Eigen::Matrix3d::Zero());
  Eigen::Vector3d jp;
  for (int row = 0; row < J.num_rows; ++row)
    if (const int point = row_point(row, &jp); point >= 0) Hpp[point] += jp * jp.transpose();
  // A point whose position the data do not fix (rays nearly parallel — far points, seen from
  // centres close together: castle-P30 photos 20–27 hold 35 at 10⁴–10⁷ units) has a (nearly)
  // singular Hpp; eliminating it would remove the rounding of that direction, not information.
  // Its rows are left out: what it says about the rotations is given up, so the 1σ is
  // conservative, never undefined for the whole fit.
  std::vector<char> usable(np, 1);
  std::vector<Eigen::LLT<Eigen::Matrix3d>> Lpp(np);
  for (size_t p = 0; p < np; ++p) {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
    es.computeDirect(Hpp[p], Eigen::EigenvaluesOnly);
    const Eigen::Vector3d ev = es.eigenvalues();  // ascending
    Lpp[p].compute(Hpp[p]);
    if (!(ev(0) > kUndeterminedPointRatio * ev(2)) || Lpp[p].info() != Eigen::Success)
      usable[p] = 0, ++u.undetermined_points;
  }
  SymmetricBlocks S(block_start);
  // Hcp of a point: one (block, size × 3) entry per camera-side block that sees it.
  std::vector<std::vector<std::pair<int, Eigen::MatrixX3d>>> Hcp(np);
  std::vector<std::pair<int, double>> jc;  // the row's camera-side entries (a dozen of nc)
  int rows_left_out = 0;
  for (int row = 0; row < J.num_rows; ++row) {
    const int point = row_point(row, &jp);
    if (point >= 0 && !usable[static_cast<size_t>(point)]) {
      ++rows_left_out;
      continue;
    }
    jc.clear();
    for (int e = J.rows[row]; e < J.rows[row + 1]; ++e)
      if (const int c = J.cols[e]; c < nc) jc.emplace_back(c, J.values[e]);
    S.AddOuter(jc, block_of);
    if (point < 0) continue;
    auto& h = Hcp[static_cast<size_t>(point)];
    for (const auto& [ci, vi] : jc) {
      const int b = block_of[static_cast<size_t>(ci)];
      auto at = std::find_if(h.begin(), h.end(), [b](const auto& x) { return x.first == b; });
      if (at == h.end()) {
        h.emplace_back(b, Eigen::MatrixX3d::Zero(block_start[b + 1] - block_start[b], 3));
        at = h.end() - 1;
      }
      at->second.row(ci - block_start[b]) += vi * jp.transpose();
    }
  }
  for (size_t p = 0; p < np; ++p) {
    if (!usable[p]) continue;
    const auto& h = Hcp[p];
    for (const auto& [bi, hi] : h) {
      const Eigen::MatrixXd w = Lpp[p].solve(hi.transpose());  // 3 × size(bi)
      for (const auto& [bj, hj] : h)
        if (bi >= bj) S.At(bi, bj).noalias() -= w.transpose() * hj.transpose();
    }
  }
  const int m = static_cast<int>(u.coords.size());
  u.inverse_information = Eigen::MatrixXd::Zero(m, m);
  u.determined.assign(m, true);
  int null = 0;
  if (nc <= dense_max_columns) {
    // The scale gauge (left to the damping in the adjustment) is a null direction of S; the
    // intrinsics do not change along it, so their covariance is that of the pseudo-inverse —
    // of any generalised inverse. S is Jacobi-scaled first (S̃ = D S D, unit diagonal): a
    // rotation's column holds ≈ f² × its observations, the focal length's ≈ 1 per px², and an
    // eigenvalue threshold relative to the largest of the unscaled S (1.1·10¹² on castle-P30's
    // photos 14–21) took f's own direction (0.18) for a null one. D S̃⁺ D is a generalised inverse
    // of S, and a coordinate moves along a null direction of S exactly when it does along D⁻¹'s
    // image of it, so the test below is unchanged in meaning.
    Eigen::MatrixXd Sd = S.Dense();
    Eigen::VectorXd dsc = Sd.diagonal();
    for (int i = 0; i < nc; ++i) dsc(i) = dsc(i) > 0.0 ? 1.0 / std::sqrt(dsc(i)) : 1.0;
    Sd = dsc.asDiagonal() * Sd * dsc.asDiagonal();
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(Sd);
    if (es.info() != Eigen::Success) return std::nullopt;
    const Eigen::VectorXd& ev = es.eigenvalues();
    const double top = ev.cwiseAbs().maxCoeff();
    // One null direction (the scale) is expected; a coordinate is determined only if it does not
    // move along any of them.
    for (int i = 0; i < nc; ++i) {
      const Eigen::VectorXd vi = es.eigenvectors().col(i).head(m);
      if (ev(i) > 1e-12 * top) {
        const Eigen::VectorXd wi = dsc.head(m).cwiseProduct(vi);
        u.inverse_information += wi * wi.transpose() / ev(i);
      } else {
        ++null;
        for (int a = 0; a < m; ++a)
          if (std::abs(vi(a)) > 1e-6) u.determined[a] = false;
      }
    }
  } else {
    // Large problems (the eigendecomposition is ~10 nc³): the scale gauge removed by holding the
    // camera coordinate that moves most along it — with one view's pose held, scaling about its
    // centre C₀ moves view i's translation by tᵢ + Rᵢ C₀. The intrinsics are gauge-invariant, so
    // their covariance is the same in this gauge as by the pseudo-inverse. e_aᵀ x for S' x = e_a
    // by a sparse LDLᵀ (AMD ordering); a residual of S' x − e_a means the coordinate moves along a
    // further null direction.
    int held = 0;
    Eigen::Vector3d C0 = Eigen::Vector3d::Zero();
    for (auto& pose : state.pose)
      if (problem.HasParameterBlock(pose.data()) && problem.IsParameterBlockConstant(pose.data())) {
        ++held;
        Eigen::Matrix3d R0;
        ceres::AngleAxisToRotationMatrix(pose.data(), ceres::ColumnMajorAdapter3x3(R0.data()));
        C0 = -R0.transpose() * pose.tail<3>();
      }
    Eigen::VectorXd n = Eigen::VectorXd::Zero(nc);
    for (size_t b = 0; b < nb && held == 1; ++b)
      for (auto& pose : state.pose)
        if (blocks[b] == pose.data()) {
          if (block_start[b + 1] - block_start[b] != 6) return std::nullopt;
          Eigen::Matrix3d R;
          ceres::AngleAxisToRotationMatrix(pose.data(), ceres::ColumnMajorAdapter3x3(R.data()));
          n.segment<3>(block_start[b] + 3) = pose.tail<3>() + R * C0;
        }
    int gauge = -1;
    if (held == 1) {
      n.cwiseAbs().maxCoeff(&gauge);
      // The direction must be null (to rounding): otherwise the problem is not the one described.
      if (!(S.Times(n).norm() <= 1e-8 * S.MaxAbs() * n.norm())) return std::nullopt;
      null = 1;
    }
    // Factorised with unit diagonal (Jacobi scaling s): S̃ = s S' s, so that the pivots compare
    // across the coordinates' units.
    Eigen::SparseMatrix<double> Ss = S.SparseLower(gauge);
    Eigen::VectorXd sc = Ss.diagonal();
    if (!(sc.minCoeff() > 0.0)) return std::nullopt;  // a coordinate no residual depends on
    sc = sc.cwiseSqrt().cwiseInverse();
    Ss = sc.asDiagonal() * Ss * sc.asDiagonal();
    // CHOLMOD's supernodal Cholesky when built in (BLAS-3 on the dense fronts of S̃: 0.9 → 0.1 s
    // at 1000 views), Eigen's simplicial LDLᵀ otherwise or when S̃ is not numerically positive
    // definite (a null direction's pivot rounded below zero).
#ifdef STRATVIEW_HAVE_CHOLMOD
    Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower> chol;
    chol.compute(Ss);
    const bool supernodal = chol.info() == Eigen::Success;
#else
    const bool supernodal = false;
#endif
    std::optional<Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower>> simplicial;
    if (!supernodal) {
      simplicial.emplace(Ss);
      if (simplicial->info() != Eigen::Success) return std::nullopt;
    }
    auto solve = [&](const Eigen::MatrixXd& B) -> Eigen::MatrixXd {
#ifdef STRATVIEW_HAVE_CHOLMOD
      if (supernodal) return chol.solve(B);
#endif
      return simplicial->solve(B);
    };
    // Further null directions: a pivoted-free LDLᵀ does not show them as zero pivots (rounding
    // leaves ~1e-8), so the smallest eigenpairs of S̃ are found by subspace inverse iteration
    // (its solves are cheap) and a Rayleigh–Ritz step. S̃ has unit diagonal, so its largest
    // eigenvalue is between 1 and its size; one ≤ 1e-8 is taken as null (a condition beyond 10⁸
    // after the scaling: exact symmetries of the data that the fit breaks at the level of its
    // noise and convergence — a pure translation's intrinsics: 1e-9 — and not weak directions of
    // a determined model: ≥ 1e-5 on 8 views of 60 points).
    const int n_s = static_cast<int>(Ss.cols()), k = std::min(8, n_s);
    Eigen::MatrixXd V(n_s, k);
    for (int c = 0; c < k; ++c)
      for (int r = 0; r < n_s; ++r) V(r, c) = std::sin(1.0 + r * (c + 1.0) * 0.7548776662);
    const auto full = Ss.selfadjointView<Eigen::Lower>();
    Eigen::MatrixXd Q;
    for (int it = 0; it < 4; ++it) {
      Q = Eigen::HouseholderQR<Eigen::MatrixXd>(V).householderQ() *
          Eigen::MatrixXd::Identity(n_s, k);
      V = solve(Q);
      if (!V.allFinite()) return std::nullopt;
    }
    Q = Eigen::HouseholderQR<Eigen::MatrixXd>(V).householderQ() * Eigen::MatrixXd::Identity(n_s, k);
    const Eigen::MatrixXd SQ = full * Q;
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> ritz(Q.transpose() * SQ);
    std::vector<Eigen::VectorXd> nulls;  // unit null directions of S̃
    for (int c = 0; c < k; ++c)
      if (ritz.eigenvalues()(c) <= 1e-8)
        nulls.push_back((Q * ritz.eigenvectors().col(c)).normalized());
    null += static_cast<int>(nulls.size());
    for (const auto& q : nulls) {
      const Eigen::VectorXd w = sc.cwiseProduct(q);  // the direction in S' coordinates
      for (int a = 0; a < m; ++a)
        if (!(std::abs(w(a)) <= 1e-6 * w.norm())) u.determined[a] = false;
    }
    // A generalised inverse: the null directions projected out before and after the solve. The
    // intrinsics that are determined do not depend on which.
    auto project = [&](Eigen::VectorXd x) {
      for (const auto& q : nulls) x -= q.dot(x) * q;
      return x;
    };
    for (int a = 0; a < m; ++a) {  // intrinsics columns come first: never the gauge column
      if (!u.determined[a]) continue;
      const Eigen::VectorXd e = project(Eigen::VectorXd::Unit(n_s, a));
      const Eigen::VectorXd x = project(solve(e));
      u.determined[a] = x.allFinite() && (full * x - e).norm() <= 1e-6;
      // S'⁻¹ = s S̃⁻¹ s: column a of it is s_a · s ∘ (S̃⁻¹ e_a).
      if (u.determined[a])
        u.inverse_information.col(a) = sc(a) * sc.head(m).cwiseProduct(x.head(m));
    }
    u.inverse_information = 0.5 * (u.inverse_information + u.inverse_information.transpose());
  }
  u.cost = cost;
  // Degrees of freedom of the residuals analysed (the points left out and their rows not counted;
  // their residuals are ≈ 0 — such a point fits any rays).
  const double dof = static_cast<double>(J.num_rows - rows_left_out) -
                     (nc - null + 3.0 * static_cast<double>(np - u.undetermined_points));
  if (!(dof > 0.0)) return std::nullopt;
  u.sigma2 = 2.0 * cost / dof;  // σ̂² of a pixel residual
  return u;
}

}  // namespace ladder_internal

double MetricFocalUncertainty(const MetricBundleResult& fit,
                              const std::vector<Observation>& observations,
                              const MetricBundleOptions& options) {
  STRATVIEW_CHECK(fit.distortion.size() == fit.A.size() && fit.R.size() == fit.A.size() &&
                      fit.t.size() == fit.A.size(),
                  "the fit must come from BundleAdjustMetric (one A, R, t, distortion per view)");
  if (!options.refine_focal) return -1.0;
  const std::optional<ladder_internal::IntrinsicsUncertainty> u =
      ladder_internal::MetricIntrinsicsUncertainty(fit, observations, options);
  return u ? u->FocalSigma() : -1.0;
}

namespace {

// The right Jacobian of SO(3) at ω: R(ω + δ) ≈ R(ω) Exp(J_r(ω) δ).
Eigen::Matrix3d RightJacobian(const Eigen::Vector3d& w) {
  const double theta2 = w.squaredNorm();
  const Eigen::Matrix3d W = Skew(w);
  if (!(theta2 > 1e-12)) return Eigen::Matrix3d::Identity() - 0.5 * W + W * W / 6.0;
  const double theta = std::sqrt(theta2);
  return Eigen::Matrix3d::Identity() - (1.0 - std::cos(theta)) / theta2 * W +
         (theta - std::sin(theta)) / (theta2 * theta) * W * W;
}

// The camera-frame point p = R X + t of a pose block [ω, t] and, given ∂x̂/∂p (2×3), the
// Jacobian blocks of the pose (2×6) and the point (2×3) — either may be null.
void PoseAndPointJacobians(const double* pose, const double* point, const Eigen::Matrix3d& R,
                           const Eigen::Matrix<double, 2, 3>& dp, double* J_pose, double* J_point) {
  if (J_pose) {
    const Eigen::Map<const Eigen::Vector3d> w(pose), X(point);
    Eigen::Map<Eigen::Matrix<double, 2, 6, Eigen::RowMajor>> J(J_pose);
    J.leftCols<3>() = -dp * R * Skew(X) * RightJacobian(w);
    J.rightCols<3>() = dp;
  }
  if (J_point) {
    Eigen::Map<Eigen::Matrix<double, 2, 3, Eigen::RowMajor>> J(J_point);
    J = dp * R;
  }
}

}  // namespace

bool PinholeReprojectionAnalytic::Evaluate(double const* const* parameters, double* residuals,
                                           double** jacobians) const {
  const double* K = parameters[0];
  const double* pose = parameters[1];
  const Eigen::Map<const Eigen::Vector3d> X(parameters[2]), t(pose + 3);
  Eigen::Matrix3d R;
  ceres::AngleAxisToRotationMatrix(pose, ceres::ColumnMajorAdapter3x3(R.data()));
  const Eigen::Vector3d p = R * X + t;
  if (!(p.z() != 0.0)) return false;  // on the camera's principal plane: no projection
  const double iz = 1.0 / p.z(), u = p.x() * iz, v = p.y() * iz;
  const double fx = K[0], fy = K[1] * K[0], s = K[4];
  residuals[0] = fx * u + s * v + K[2] - x_(0);
  residuals[1] = fy * v + K[3] - x_(1);
  if (!jacobians) return true;
  Eigen::Matrix<double, 2, 3> dp;  // ∂x̂/∂p
  dp << fx * iz, s * iz, -(fx * u + s * v) * iz, 0.0, fy * iz, -fy * v * iz;
  if (jacobians[0]) {
    Eigen::Map<Eigen::Matrix<double, 2, 5, Eigen::RowMajor>> J(jacobians[0]);
    J << u, 0.0, 1.0, 0.0, v, K[1] * v, K[0] * v, 0.0, 1.0, 0.0;
  }
  PoseAndPointJacobians(pose, parameters[2], R, dp, jacobians[1], jacobians[2]);
  return true;
}

bool MetricReprojectionAnalytic::Evaluate(double const* const* parameters, double* residuals,
                                          double** jacobians) const {
  const double* K = parameters[0];
  const double* d = parameters[1];  // k1, k2, p1, p2
  const double* pose = parameters[2];
  const Eigen::Map<const Eigen::Vector3d> X(parameters[3]), t(pose + 3);
  Eigen::Matrix3d R;
  ceres::AngleAxisToRotationMatrix(pose, ceres::ColumnMajorAdapter3x3(R.data()));
  const Eigen::Vector3d p = R * X + t;
  if (!(p.z() != 0.0)) return false;
  const double iz = 1.0 / p.z(), u = p.x() * iz, v = p.y() * iz;
  double ud, vd;
  Distort(d, u, v, &ud, &vd);
  const double fx = K[0], fy = K[1] * K[0], s = K[4];
  residuals[0] = fx * ud + s * vd + K[2] - x_(0);
  residuals[1] = fy * vd + K[3] - x_(1);
  if (!jacobians) return true;
  Eigen::Matrix2d A;  // ∂x̂/∂(ud, vd)
  A << fx, s, 0.0, fy;
  const double u2 = u * u, v2 = v * v, uv = u * v, r2 = u2 + v2;
  const double radial = 1.0 + d[0] * r2 + d[1] * r2 * r2, dradial = d[0] + 2.0 * d[1] * r2;
  Eigen::Matrix2d D;  // ∂(ud, vd)/∂(u, v)
  D << radial + 2.0 * u2 * dradial + 2.0 * d[2] * v + 6.0 * d[3] * u,
      2.0 * uv * dradial + 2.0 * d[2] * u + 2.0 * d[3] * v,
      2.0 * uv * dradial + 2.0 * d[2] * u + 2.0 * d[3] * v,
      radial + 2.0 * v2 * dradial + 6.0 * d[2] * v + 2.0 * d[3] * u;
  Eigen::Matrix<double, 2, 3> duv;  // ∂(u, v)/∂p
  duv << iz, 0.0, -u * iz, 0.0, iz, -v * iz;
  if (jacobians[0]) {
    Eigen::Map<Eigen::Matrix<double, 2, 5, Eigen::RowMajor>> J(jacobians[0]);
    J << ud, 0.0, 1.0, 0.0, vd, K[1] * vd, K[0] * vd, 0.0, 1.0, 0.0;
  }
  if (jacobians[1]) {
    Eigen::Matrix<double, 2, 4> Dd;  // ∂(ud, vd)/∂(k1, k2, p1, p2)
    Dd << u * r2, u * r2 * r2, 2.0 * uv, r2 + 2.0 * u2, v * r2, v * r2 * r2, r2 + 2.0 * v2,
        2.0 * uv;
    Eigen::Map<Eigen::Matrix<double, 2, 4, Eigen::RowMajor>> J(jacobians[1]);
    J = A * Dd;
  }
  const Eigen::Matrix<double, 2, 3> dp = A * D * duv;
  PoseAndPointJacobians(pose, parameters[3], R, dp, jacobians[2], jacobians[3]);
  return true;
}

}  // namespace stratview
