// Internal to the metric stage (not installed for users): the camera-model ladder of
// SelfCalibrate (see SelfCalibrationOptions::model_ladder, docs/colmap.md) and the helpers it
// shares with self_calibration.cc.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "stratview/base/types.h"
#include "stratview/metric/bundle_adjustment.h"
#include "stratview/metric/self_calibration.h"

namespace stratview::ladder_internal {

std::string Num(double v);  // 4 significant digits, for reports

// Euclidean points ℋ⁻¹X (w = 1); points on the plane at infinity become zero and are counted.
Vector4dList MetricPoints(const Eigen::Matrix4d& H, const Vector4dList& X, int* at_infinity);

// The metric BA options of the general model ("constant" or "per_image" intrinsics).
MetricBundleOptions GeneralBundleOptions(const SelfCalibrationOptions& options,
                                         const std::string& model);

// Euclidean points of one hypothesis (those not at infinity) and the observations re-indexed.
struct MetricProblem {
  Vector3dList X3;
  std::vector<Observation> obs;
  std::vector<int> map;  // input point → X3 index, −1 at infinity
};

// One metric fit: a hypothesis' problem, the options it was adjusted with and the result.
struct MetricFit {
  MetricProblem problem;
  MetricBundleOptions options;
  MetricBundleResult ba;
  std::string rung;
  int hypothesis = 0;
  bool valid = false;
};

struct LadderChoice {
  int index = -1;  // rung chosen (−1: none accepted)
  int hypothesis = 0;
  bool general_accepted = false;
  MetricFit fit;
  std::vector<std::string> fixed;
};

MetricProblem CompactProblem(const Eigen::Matrix4d& H, const Vector4dList& X,
                             const std::vector<Observation>& observations);
// The calibration subset (SelfCalibrationOptions::calibration_points_per_view): per view, its
// points ordered by track length (longest first) dealt round-robin over a 4 × 4 grid of the
// view's observations, the first per_view kept; the sorted union (all points when per_view ≤ 0).
std::vector<int> CalibrationSubset(int num_views, int num_points,
                                   const std::vector<Observation>& obs, int per_view);
// ℋ′ with P_i ℋ′ ∼ Q_i over all views (least squares, per-view scales eliminated).
Eigen::Matrix4d HomographyToCameras(const Matrix34dList& P, const Matrix34dList& Q);
bool ValidIntrinsics(const MetricBundleResult& b);
// Cheirality of a metric fit: the fraction of observations whose point is behind (depth ≤ 0)
// the camera that sees it. Reprojection error is blind to the sign of the depth, so a plane at
// infinity that separates the optical centres still fits — with some views facing away from
// their points (Hartley's chirality); a few outlier tracks may be behind, not whole views.
double BehindFraction(const MetricBundleResult& b, const std::vector<Observation>& obs);
constexpr double kMaxBehindFraction = 0.02;
// Why a fit is not acceptable ("" when it is): degenerate intrinsics, or more than
// kMaxBehindFraction of its observations behind their cameras.
std::string Rejection(const MetricBundleResult& b, const std::vector<Observation>& obs);
// The points X (observations in the frame of the projective cameras Ps) carried to the frame of
// a metric fit's cameras: per point, the lower-cost of its image under the homography Ps → those
// cameras and its triangulation from them (see model_ladder.cc); points with no valid candidate
// are left out.
MetricProblem CarriedProblem(const MetricBundleResult& ba, const Matrix34dList& Ps,
                             const Vector4dList& X, const std::vector<Observation>& observations);
// A fit carried over to another point set (X, observations in the frame of the projective
// cameras Ps, e.g. all tracks after a subset): its metric cameras and distortion, the points
// carried by CarriedProblem, then metric BA under the fit's options. Throws
// std::invalid_argument when the adjustment does.
MetricFit RefitOn(const MetricFit& fit, const Matrix34dList& Ps, const Vector4dList& X,
                  const std::vector<Observation>& observations);
// The points of `subset` (indices into X) and their observations, renumbered, appended to
// Xs / obs_s.
void Subproblem(const std::vector<int>& subset, const Vector4dList& X,
                const std::vector<Observation>& obs, Vector4dList* Xs,
                std::vector<Observation>* obs_s);
// A metric hypothesis: the homography from the projective frame, its metric cameras, a label.
struct HypothesisStart {
  Eigen::Matrix4d H;
  Matrix34dList cameras;
  std::string label;
};
// The general fit of every hypothesis on the working set (Xs, obs_s in the frame of Ps): each
// adjusted to convergence, or — with more than options.hypotheses_refined of them — screened
// (options.screen_iterations on ≤ options.screen_points_per_view tracks per view) and only the
// best distinct minima within twice the lowest screened RMS refined on the working set; the
// others are returned invalid. notes[h] says what happened to hypothesis h.
std::vector<MetricFit> FitHypotheses(const SelfCalibrationOptions& options,
                                     const MetricBundleOptions& general,
                                     const std::vector<HypothesisStart>& starts,
                                     const Matrix34dList& Ps, const Vector4dList& Xs,
                                     const std::vector<Observation>& obs_s, int n,
                                     std::vector<std::string>* notes);
// Metric BA under `bo` started from a previous fit's cameras (principal point moved to `pp` when
// given), points and distortion; valid if it succeeded with valid intrinsics.
MetricFit Refit(const MetricFit& start, const MetricBundleOptions& bo, const std::string& rung,
                const std::optional<Eigen::Vector2d>& pp);

// The ladder from the general fits of every hypothesis; adds its values to `stage`.
LadderChoice FitModelLadder(const SelfCalibrationOptions& options, std::vector<MetricFit>& fits,
                            const std::vector<Eigen::Vector2d>& pp_guess, double projective_rms,
                            const std::vector<double>& projective_view_rms, double limit,
                            int num_points, int views, StageReport* stage);

// Relative 1σ of view 0's focal length at the fit (Gauss–Newton, MetricFocalUncertainty); −1
// when it cannot be computed.
double FocalUncertainty(const MetricFit& fit, StageReport* stage);

}  // namespace stratview::ladder_internal
