// SelfCalibrationOptions::Check, the status names and the stage report (metric/self_calibration.h).
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "stratview/base/check.h"
#include "stratview/metric/model_ladder.h"
#include "stratview/metric/self_calibration.h"

namespace stratview {

using ladder_internal::Num;

void SelfCalibrationOptions::Check() const {
  STRATVIEW_CHECK(
      intrinsics == "constant" || intrinsics == "per_image" || intrinsics == "auto",
      "intrinsics must be 'constant', 'per_image' or 'auto', got '" << intrinsics << "'");
  if (plane_at_infinity) CheckFinite(*plane_at_infinity, "plane_at_infinity");
  calibration.Check();
  modulus.Check();
  bundle.Check();
  for (const auto& p : principal_points) CheckFinite(p, "principal point");
  CheckPositive(pure_translation_tol, "pure_translation_tol");
  CheckPositive(coincident_centres_tol, "coincident_centres_tol");
  CheckPositive(near_critical_deg, "near_critical_deg");
  CheckPositive(max_metric_rms_ratio, "max_metric_rms_ratio");
  STRATVIEW_CHECK(std::isfinite(metric_outlier_threshold),
                  "metric_outlier_threshold must be finite");
  CheckPositive(change_tol, "change_tol");
  CheckPositive(max_focal_uncertainty, "max_focal_uncertainty");
  CheckPositive(forward_motion_deg, "forward_motion_deg");
  CheckPositive(small_rotation_deg, "small_rotation_deg");
  STRATVIEW_CHECK(max_hypotheses > 0, "max_hypotheses must be positive");
  STRATVIEW_CHECK(hypotheses_refined >= 0, "hypotheses_refined must be ≥ 0");
  STRATVIEW_CHECK(verified_modulus_starts >= 0, "verified_modulus_starts must be ≥ 0");
  STRATVIEW_CHECK(modulus_give_up_starts >= 0, "modulus_give_up_starts must be ≥ 0");
  STRATVIEW_CHECK(screen_iterations > 0, "screen_iterations must be positive");
  STRATVIEW_CHECK(screen_points_per_view > 0, "screen_points_per_view must be positive");
  STRATVIEW_CHECK(focal_sweep_candidates > 0, "focal_sweep_candidates must be positive");
  STRATVIEW_CHECK(std::isfinite(focal_prior) && focal_prior >= 0.0, "focal_prior must be ≥ 0");
  CheckPositive(focal_prior_sigma, "focal_prior_sigma");
  STRATVIEW_CHECK(std::isfinite(change_rms_ratio) && change_rms_ratio > 1.0,
                  "change_rms_ratio must exceed 1");
  STRATVIEW_CHECK(calibration_points_per_view >= -1,
                  "calibration_points_per_view must be ≥ 0, or −1 (automatic)");
  CheckPositive(trust_region_radius, "trust_region_radius");
}

double SelfCalibrationOptions::MetricOutlierGate(double projective_rms) const {
  return metric_outlier_threshold != 0.0 ? std::max(metric_outlier_threshold, 0.0)
                                         : std::max(5.0 * projective_rms, 1.0);
}

const char* SelfCalibrationStatusName(SelfCalibrationStatus status) {
  switch (status) {
    case SelfCalibrationStatus::kOk:
      return "ok";
    case SelfCalibrationStatus::kNearCritical:
      return "near-critical";
    case SelfCalibrationStatus::kCritical:
      return "critical";
    case SelfCalibrationStatus::kFailed:
      return "failed";
  }
  return "failed";
}

std::string SelfCalibrationResult::Report() const {
  std::ostringstream os;
  os << "| stage | method | status | s | values | detail |\n|---|---|---|---|---|---|\n";
  for (const auto& s : stages) {
    os << "| " << s.name << " | " << s.method << " | " << s.status << " | " << std::fixed
       << std::setprecision(s.seconds < 10.0 ? 2 : 1) << s.seconds << std::defaultfloat
       << std::setprecision(6) << " | ";
    for (size_t k = 0; k < s.values.size(); ++k)
      os << (k ? ", " : "") << s.values[k].first << " = " << Num(s.values[k].second);
    os << " | " << s.detail << " |\n";
  }
  os << "\nstatus: " << StatusName();
  if (!critical_motion.empty()) os << " (" << critical_motion << ")";
  if (!reason.empty()) os << " — " << reason;
  os << "\n";
  return os.str();
}

}  // namespace stratview
