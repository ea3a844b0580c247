// Internal to the metric stage (not installed for users): the camera-model ladder of
// SelfCalibrate (see SelfCalibrationOptions::model_ladder, docs/colmap.md) and the helpers it
// shares with self_calibration.cc.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "stratview/base/types.h"
#include "stratview/metric/bundle_adjustment.h"
#include "stratview/metric/self_calibration.h"
#include "stratview/projective/multi_view.h"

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
  std::vector<int> map;            // input point → X3 index, −1 at infinity or dropped
  std::vector<int> source;         // per obs: index of the input observation it came from
  int outliers = 0;                // input observations dropped as outliers of the metric model
  double outlier_threshold = 0.0;  // pixels, the threshold they were dropped at
  int reregistered = 0;            // views registered again (ReRegisterMisplacedViews)
  int turned = 0;                  // views facing away registered again (FacingAwayViews)
};

// One metric fit: a hypothesis' problem, the options it was adjusted with and the result.
struct MetricFit {
  MetricProblem problem;
  MetricBundleOptions options;
  MetricBundleResult ba;
  std::string rung;
  int hypothesis = 0;
  bool valid = false;
  std::string failure;  // why the adjustment could not run or diverged (then not valid)
  // View 0's relative focal 1σ at this fit when already computed (FocalUncertainty), 0 if not;
  // with it, view 0's principal-point 1σ (pixels, x and y; −1 when held or not determined).
  double focal_sigma = 0.0;
  Eigen::Vector2d pp_sigma{-1.0, -1.0};
  // A rung predicted, not adjusted (FitModelLadder with refit_follows): `ba` is the fit it was
  // predicted from with the held intrinsics set to their values, its final_rms the predicted
  // RMS, focal_sigma the predicted 1σ; the adjustment on every track that follows fits it.
  bool predicted = false;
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
// SelfCalibrationOptions::calibration_points_per_view for n views (the automatic rule for −1).
constexpr int kAutoCalibrationPointsPerView = 200, kAutoCalibrationSubsetViews = 500;
inline int CalibrationPointsPerView(const SelfCalibrationOptions& options, int n) {
  if (options.calibration_points_per_view >= 0) return options.calibration_points_per_view;
  return n >= kAutoCalibrationSubsetViews ? kAutoCalibrationPointsPerView : 0;
}
// The points marked in `refine` moved to their least-squares projective position (pixel
// reprojection error, unit 4-vectors) in the fixed cameras P: damped Gauss–Newton, at most
// `iterations` steps each — the tracks left out of a calibration subset's projective refinement,
// and (pinhole cameras A_i [R_i | t_i], undistorted observations) the points CarriedProblem places.
void RefineProjectivePoints(const Matrix34dList& P, const std::vector<Observation>& obs,
                            const std::vector<char>& refine, Vector4dList* X, int iterations = 5);
// Stage 1 of the self-calibration: the projective bundle adjustment of (Ps, X) — on the subset's
// tracks when `subset` leaves points out, those then placed by RefineProjectivePoints — or, with
// options.projective_refine off, only the input's RMS. Sets *projective_rms (all tracks).
StageReport ProjectiveRefinement(const SelfCalibrationOptions& options,
                                 const std::vector<int>& subset,
                                 const std::vector<Observation>& observations, Matrix34dList* Ps,
                                 Vector4dList* X, double* projective_rms);
// ℋ′ with P_i ℋ′ ∼ Q_i over all views (least squares, per-view scales eliminated).
Eigen::Matrix4d HomographyToCameras(const Matrix34dList& P, const Matrix34dList& Q);
bool ValidIntrinsics(const MetricBundleResult& b);
// RMS reprojection error of projective cameras and points over observations (overall, per view).
double ReprojectionRms(const Matrix34dList& P, const Vector4dList& X,
                       const std::vector<Observation>& obs);
std::vector<double> ProjectiveViewRms(const Matrix34dList& P, const Vector4dList& X,
                                      const std::vector<Observation>& obs);
// Cheirality of a metric fit: the fraction of observations whose point is behind (depth ≤ 0)
// the camera that sees it. Reprojection error is blind to the sign of the depth, so a plane at
// infinity that separates the optical centres still fits — with some views facing away from
// their points (Hartley's chirality); a few outlier tracks may be behind, not whole views.
double BehindFraction(const MetricBundleResult& b, const std::vector<Observation>& obs);
// Whether observation o's point is behind (depth ≤ 0) its camera under fit b.
bool Behind(const MetricBundleResult& b, const Observation& o);
constexpr double kMaxBehindFraction = 0.02;
// Gauss–Newton iterations of a carried point's placement (CarriedProblem).
constexpr int kCarriedPointIterations = 5;
// Why a fit is not acceptable ("" when it is): degenerate intrinsics, or more than
// kMaxBehindFraction of its observations behind their cameras.
std::string Rejection(const MetricBundleResult& b, const std::vector<Observation>& obs);
// A metric fit with most observations behind their cameras is the point reflection of one with
// them in front (t_i → −t_i, X → −X: the same images, distortion included); it is reflected.
void NormalizeDepthSign(MetricBundleResult* b, const std::vector<Observation>& obs);
// Each observation in normalised camera coordinates (u, v, 1) under a fit: A⁻¹x undistorted with
// the fit's distortion (std::nullopt beyond the distortion's fold).
std::vector<std::optional<Eigen::Vector3d>> NormalisedObservations(
    const MetricBundleResult& b, const std::vector<Observation>& obs);
// Linear triangulation from normalised cameras [R | t] and normalised observations — in pixel
// units the DLT is badly conditioned (errors of 0.4 scene units where this gives 0.02 on the same
// tracks, measured in ReRegisterMisplacedViews' test). std::nullopt when degenerate or at infinity.
// (CarriedProblem keeps its pixel-unit triangulation: with this one it prefers, by reprojection
// error under the not yet converged cameras of a screened fit, points that lock those cameras in —
// castle-P30 then failed, 2.38 px, and the fast and full searches of the C API test disagreed.)
std::optional<Eigen::Vector3d> TriangulateNormalised(const Matrix34dList& Rt,
                                                     const Vector3dList& u);
// The points X (observations in the frame of the projective cameras Ps) carried to the frame of
// a metric fit's cameras: per point, the lower-cost of its image under the homography Ps → those
// cameras and its triangulation from them (see model_ladder.cc); points with no valid candidate
// are left out.
MetricProblem CarriedProblem(const MetricBundleResult& ba, const Matrix34dList& Ps,
                             const Vector4dList& X, const std::vector<Observation>& observations);
// Metric BA robust to the mismatches a projective fit absorbs. A projective camera that sees a
// nearly planar scene keeps about three poorly determined parameters, and mismatches along the
// epipolar lines of a weakly connected pair bend them (entry-P10: 21 of the 35 two-view tracks
// of one pair, 20 px off the true epipolar lines and 0.75 px off the projective ones); a metric
// camera has no such freedom. So: BA under `bo` from `cameras`, first with a Huber loss of scale
// threshold / 2 (after plain least squares when the start is far off); then the observations
// farther than `threshold` are dropped, with the tracks they leave seen by fewer than two views,
// and least squares on the rest continues from there. Nothing is dropped when more than
// kMaxOutlierFraction of the observations would be (the plain fit and its gate then decide).
// threshold ≤ 0: plain least squares only. NormalizeDepthSign last.
// Before the drop, when more than kMaxOutlierFraction of the observations are beyond the
// threshold, the views the fit misplaced are registered again (ReRegisterMisplacedViews) and the
// Huber fit repeated from there; kept when fewer observations are then beyond the threshold.
constexpr double kMaxOutlierFraction = 0.02;
// The function tolerance of RobustMetricFit's Huber stage.
constexpr double kRobustFunctionTolerance = 1e-4;
// A rung is not fitted when the Gauss–Newton prediction of its excess cost over the fit it
// starts from exceeds this many times what the gate allows (RMS² − RMS₀² against limit² − RMS₀²).
constexpr double kRungPredictionMargin = 2.0;
// A screened fit beyond this many times the lowest RMS after half the screening iterations is not
// adjusted further (FitHypotheses).
constexpr double kScreenHopelessRatio = 100.0;
// No result (the reason instead) when an adjustment cannot start or diverges.
MetricBundleAttempt RobustMetricFit(const Matrix34dList& cameras, const MetricBundleOptions& bo,
                                    double threshold, MetricProblem* p);
// A view is misplaced by a fit when its median error exceeds kMisplacedViewFactor times the
// median over all observations (err[k]: observation k's error under r). Fewer than half the views
// may be: then each, the one with most points first, is registered again by RANSAC P3P at
// `threshold` (EstimateAbsolutePose, the fit's intrinsics and distortion) against the points
// triangulated (linear, undistorted pixels) from the well-placed and already re-registered views,
// and the points of its tracks are triangulated again from all views. The start for a new fit
// (cameras A [R | t], points) or std::nullopt (no view misplaced or none could be registered).
constexpr double kMisplacedViewFactor = 2.0;
std::optional<std::pair<Matrix34dList, Vector3dList>> ReRegisterMisplacedViews(
    const MetricBundleResult& r, const std::vector<Observation>& obs,
    const std::vector<double>& err, double threshold, int* reregistered);
// The same registration for the views flagged in `views` (one flag per view of r): std::nullopt
// when none or half of them or more are flagged, or none could be registered.
std::optional<std::pair<Matrix34dList, Vector3dList>> ReRegisterViews(
    const MetricBundleResult& r, const std::vector<Observation>& obs,
    const std::vector<char>& views, double threshold, int* reregistered);
// Per view of a fit: facing away from its points — more than half of its observations behind it
// (depth ≤ 0). RobustMetricFit registers such views again when the fit has more than
// kMaxBehindFraction of its observations behind and keeps the new fit when fewer are.
std::vector<char> FacingAwayViews(const MetricBundleResult& r, const std::vector<Observation>& obs);
// The observations a fit kept (its problem's sources in `obs`, in input numbering).
std::vector<Observation> KeptObservations(const MetricProblem& p,
                                          const std::vector<Observation>& obs);
// The RMS of a fit for comparing fits that dropped different outliers: each dropped observation
// counted at the threshold it was dropped at (a truncated quadratic).
double TruncatedRms(const MetricFit& f);
// A fit carried over to another point set (X, observations in the frame of the projective
// cameras Ps, e.g. all tracks after a subset): its metric cameras and distortion, the points
// carried by CarriedProblem, then RobustMetricFit under the fit's options; not valid, with the
// failure, when that adjustment cannot run or diverges.
MetricFit RefitOn(const MetricFit& fit, const Matrix34dList& Ps, const Vector4dList& X,
                  const std::vector<Observation>& observations, double outlier_threshold);
// The points of `subset` (indices into X) and their observations, renumbered, appended to
// Xs / obs_s; source (if given) receives each appended observation's index in obs.
void Subproblem(const std::vector<int>& subset, const Vector4dList& X,
                const std::vector<Observation>& obs, Vector4dList* Xs,
                std::vector<Observation>* obs_s, std::vector<int>* source = nullptr);
// A metric hypothesis: the homography from the projective frame, its metric cameras, a label.
struct HypothesisStart {
  Eigen::Matrix4d H;
  Matrix34dList cameras;
  std::string label;
};
// A calibrated metric frame, as an incremental mapper's first pair (COLMAP's): the pair of views
// sharing most tracks, E = A0ᵀ F A0 from its projective cameras' F at the guessed intrinsics A0
// (projected onto the essential matrices), (R, t) by cheirality (DecomposeEssential), and
// ℋ = HomographyToCameras of the projective pair to A0 [I | 0], A0 [R | t]; cameras P_i ℋ. No
// self-calibration: the frame is as metric as A0 is right. None with fewer than 8 shared tracks,
// a degenerate pair, or fewer than half of the pair's tracks in front of both cameras.
std::optional<HypothesisStart> EssentialHypothesis(const Matrix34dList& Ps,
                                                   const std::vector<Observation>& obs,
                                                   const Eigen::Matrix3d& A0);
// The hypothesis of one plane at infinity v (of the canonical frame `can`) and intrinsics A:
// ℋ = UpgradeHomography(can, v, A), cameras P_i ℋ.
HypothesisStart BuildHypothesis(const Matrix34dList& Ps, const CanonicalNView& can,
                                const Eigen::Vector3d& v, const Eigen::Matrix3d& A,
                                const std::string& label);
// Every camera finite; then the scale fixed (the first two optical centres one unit apart) and
// the reflection of the similarity chosen by cheirality (most points in front of the cameras
// that see them — all cameras × points without observations). False when a camera is not finite.
bool UsableHypothesis(HypothesisStart& h, const Vector4dList& X,
                      const std::vector<Observation>& obs);
// The general fit of every hypothesis on the working set (Xs, obs_s in the frame of Ps): each
// adjusted to convergence (RobustMetricFit with outlier_threshold), or — with more than
// options.hypotheses_refined of them — screened (options.screen_iterations on ≤
// options.screen_points_per_view tracks per view) and only the best distinct minima within twice
// the lowest screened RMS refined on the working set; the others are returned invalid. notes[h]
// says what happened to hypothesis h.
std::vector<MetricFit> FitHypotheses(const SelfCalibrationOptions& options,
                                     const MetricBundleOptions& general,
                                     const std::vector<HypothesisStart>& starts,
                                     const Matrix34dList& Ps, const Vector4dList& Xs,
                                     const std::vector<Observation>& obs_s, int n,
                                     double outlier_threshold, std::vector<std::string>* notes);
// Metric BA under `bo` started from a previous fit's cameras (principal points moved to `pp`:
// none when empty, one for every view, or one per view), points and distortion; valid if it
// succeeded with valid intrinsics.
MetricFit Refit(const MetricFit& start, const MetricBundleOptions& bo, const std::string& rung,
                const std::vector<Eigen::Vector2d>& pp);

// The ladder from the general fits of every hypothesis; adds its values to `stage`. Constant
// intrinsics (one shared block): general → intrinsics changes (when the general model fails the
// gate) → square pixels → principal point at pp_guess[0] → focal prior. Per-view intrinsics
// (square pixels already): general → every view's principal point at its prior (pp_guess: one
// for all views or one per view) → focal prior on every view.
// refit_follows: the chosen rung is adjusted on every track afterwards, under the gate again —
// then the square-pixels and principal-point rungs that the Gauss–Newton prediction shows to win
// (RungPrediction::wins) are not adjusted here but predicted (MetricFit::predicted), and the
// caller runs the ladder again without refit_follows if the adjustment of a predicted choice
// fails.
LadderChoice FitModelLadder(const SelfCalibrationOptions& options, std::vector<MetricFit>& fits,
                            const std::vector<Eigen::Vector2d>& pp_guess, double projective_rms,
                            const std::vector<double>& projective_view_rms, double limit,
                            int num_points, int views, StageReport* stage,
                            bool refit_follows = false);

// Relative 1σ of view 0's focal length at the fit (Gauss–Newton, MetricIntrinsicsUncertainty, or
// the fit's focal_sigma when computed already); −1 when it cannot be computed. *pp_sigma (if
// given) receives view 0's principal-point 1σ in pixels (−1 per axis when held or undetermined).
// Both are added to the stage's values.
double FocalUncertainty(const MetricFit& fit, StageReport* stage,
                        Eigen::Vector2d* pp_sigma = nullptr);

// Gauss–Newton analysis of view 0's refined intrinsics at a least-squares optimum `fit` of
// BundleAdjustMetric run with the same options (implemented in bundle_adjustment.cc; the engine
// of MetricFocalUncertainty): (JᵀJ)⁺ restricted to the refined coordinates, the points eliminated
// (Schur complement) and the scale gauge removed. None when the Jacobian cannot be evaluated, a
// point is not determined, or there are no degrees of freedom left.
struct IntrinsicsUncertainty {
  std::vector<int> coords;              // refined coordinates: 0 f, 1 aspect, 2 cx, 3 cy, 4 skew
  Eigen::MatrixXd inverse_information;  // (JᵀJ)⁺ over coords (pixels² per unit residual²)
  std::vector<bool> determined;         // per coordinate: no null direction of JᵀJ moves it
  double cost = 0.0;                    // ½ Σ residual² at the fit
  double sigma2 = 0.0;                  // σ̂² = Σ residual² / degrees of freedom
  double f = 0.0;                       // view 0's focal length
  // Points left out: their Hpp (JₚᵀJₚ) is singular to kUndeterminedPointRatio — the rays of a far
  // point nearly parallel, so the data do not fix its position.
  int undetermined_points = 0;
  // Index of coordinate c in coords, −1 when held.
  int Index(int c) const {
    for (size_t k = 0; k < coords.size(); ++k)
      if (coords[k] == c) return static_cast<int>(k);
    return -1;
  }
  // 1σ of coordinate c in its own units (pixels; the aspect unitless); −1 when held or not
  // determined.
  double Sigma(int c) const {
    const int k = Index(c);
    if (k < 0 || !determined[k] || !(inverse_information(k, k) > 0.0)) return -1.0;
    return std::sqrt(sigma2 * inverse_information(k, k));
  }
  // Relative 1σ of f (−1 when f is held or not determined).
  double FocalSigma() const {
    const double s = Sigma(0);
    return s > 0.0 && f != 0.0 ? s / std::abs(f) : -1.0;
  }
  Eigen::Vector2d PrincipalPointSigma() const { return {Sigma(2), Sigma(3)}; }
};
// Reduced camera systems of up to `dense_max_columns` columns are analysed by their
// eigendecomposition (every null direction found); larger ones by a sparse LDLᵀ with the scale
// gauge held (one null direction assumed and checked; another makes a coordinate undetermined).
constexpr int kDenseIntrinsicsColumns = 1000;
// λ_min / λ_max of a point's 3×3 information below which MetricIntrinsicsUncertainty leaves the
// point out (rays within ≈ 10⁻⁵ rad of each other).
constexpr double kUndeterminedPointRatio = 1e-10;
std::optional<IntrinsicsUncertainty> MetricIntrinsicsUncertainty(
    const MetricBundleResult& fit, const std::vector<Observation>& observations,
    const MetricBundleOptions& options, int dense_max_columns = kDenseIntrinsicsColumns);

// The Gauss–Newton prediction (rung_prediction.cc) of the fit `from` (least-squares optimum, its
// principal point refined, one shared intrinsics block) with the principal point held at `pp`:
// moving it by δ with every other parameter re-optimised adds δᵀ C⁻¹ δ to Σ residual², to first
// order, C the principal point's block of (JᵀJ)⁺. Sets from->focal_sigma (the analysis gives it;
// reused if that fit is chosen). None when the principal point is not determined.
struct RungPrediction {
  double rms = 0.0;          // predicted RMS of the held fit
  double bic = 0.0;          // predicted BIC
  bool beyond_gate = false;  // its excess cost over `from` is beyond kRungPredictionMargin × the
                             // gate's allowance (limit² − RMS²) per observation
  bool loses = false;  // accepted, its BIC would exceed best_bic (margin kRungPredictionMargin)
  // Accepted and chosen even at kRungPredictionMargin × its predicted excess cost: within the
  // gate, and below best_bic (and below bic_from: the parameters it fixes pay for it).
  bool wins = false;
  double focal_sigma = -1.0;  // relative 1σ of f with the held coordinates fixed (first order)
  Eigen::Vector2d pp_sigma{-1.0, -1.0};  // the same for (cx, cy), pixels (−1: held / not refined)
};
// Holding intrinsics coordinates of `from` (0 f, 1 aspect, 2 cx, 3 cy, 4 skew, each refined
// there) at the given values: ΔS = dᵀ C⁻¹ d to first order, C the block of (JᵀJ)⁺ over the held
// coordinates (u: MetricIntrinsicsUncertainty of `from`), d the values minus the fit's.
// parameters_gain: the BIC penalty the held coordinates no longer pay. No prediction without u or
// when a held coordinate is not refined or not determined.
std::optional<RungPrediction> PredictHeld(const MetricFit* from,
                                          const std::optional<IntrinsicsUncertainty>& u,
                                          const std::vector<std::pair<int, double>>& held,
                                          double limit, double sigma2, double bic_from,
                                          double best_bic, double parameters_gain);

}  // namespace stratview::ladder_internal
