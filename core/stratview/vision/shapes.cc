#include "stratview/vision/shapes.h"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "stratview/base/check.h"
#include "stratview/vision/grey_image.h"

namespace stratview::vision {

void SegmentOptions::Check() const {
  STRATVIEW_CHECK(std::isfinite(min_length) && min_length >= 0,
                  "min_length must be ≥ 0, got " << min_length);
}

void EllipseOptions::Check() const {
  STRATVIEW_CHECK(min_points >= 6, "min_points must be ≥ 6, got " << min_points);
  STRATVIEW_CHECK(max_residual > 0 && std::isfinite(max_residual),
                  "max_residual must be positive, got " << max_residual);
  STRATVIEW_CHECK(min_coverage >= 0 && min_coverage <= 1,
                  "min_coverage must be in [0, 1], got " << min_coverage);
  STRATVIEW_CHECK(min_axis > 0 && std::isfinite(min_axis),
                  "min_axis must be positive, got " << min_axis);
  STRATVIEW_CHECK(canny_low > 0 && canny_high >= canny_low, "Canny thresholds need 0 < low ≤ high");
}

namespace {

std::vector<Eigen::Vector4d> Segments(const cv::Mat& grey, const SegmentOptions& o) {
  o.Check();
  detail::CheckSize(grey);
  const cv::Ptr<cv::LineSegmentDetector> lsd = cv::createLineSegmentDetector(cv::LSD_REFINE_STD);
  std::vector<cv::Vec4f> lines;
  lsd->detect(grey, lines);
  std::vector<Eigen::Vector4d> out;
  for (const auto& l : lines) {
    const Eigen::Vector4d s(l[0], l[1], l[2], l[3]);
    if (s.allFinite() && (s.tail<2>() - s.head<2>()).norm() >= o.min_length) out.push_back(s);
  }
  return out;
}

struct Fitted {
  Eigen::Vector2d centre;
  double a, b;
  Eigen::Matrix3d conic;
  size_t points;
};

std::vector<Eigen::Matrix3d> Ellipses(const cv::Mat& grey, const EllipseOptions& o) {
  o.Check();
  detail::CheckSize(grey);
  cv::Mat edges;
  cv::Canny(grey, edges, o.canny_low, o.canny_high);
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(edges, contours, cv::RETR_LIST, cv::CHAIN_APPROX_NONE);
  const double largest = std::max(grey.cols, grey.rows);
  std::vector<Fitted> found;
  for (const auto& c : contours) {
    if (static_cast<int>(c.size()) < o.min_points) continue;
    const cv::RotatedRect r = cv::fitEllipseDirect(c);
    const double a = 0.5 * r.size.width, b = 0.5 * r.size.height, th = r.angle * M_PI / 180.0;
    if (!std::isfinite(a) || !std::isfinite(b) || !std::isfinite(th) ||
        std::min(a, b) < o.min_axis || std::max(a, b) > largest)
      continue;
    const Eigen::Vector2d centre(r.center.x, r.center.y);
    const Eigen::Matrix3d C = EllipseConic(centre, a, b, th);
    const Eigen::Matrix2d R = Eigen::Rotation2Dd(th).toRotationMatrix();
    double ss = 0;
    std::array<bool, 36> sector{};
    for (const cv::Point& p : c) {
      const Eigen::Vector3d x(p.x, p.y, 1.0);
      const Eigen::Vector3d Cx = C * x;
      const double g = 2 * Cx.head<2>().norm();
      ss += g > 0 ? std::pow(x.dot(Cx) / g, 2) : 1e6;
      const Eigen::Vector2d q = R.transpose() * (Eigen::Vector2d(p.x, p.y) - centre);
      const double t = std::atan2(q.y() / b, q.x() / a);
      sector[static_cast<size_t>(
          std::clamp(static_cast<int>((t + M_PI) / (2 * M_PI) * 36), 0, 35))] = true;
    }
    const double rms = std::sqrt(ss / static_cast<double>(c.size()));
    const double coverage =
        static_cast<double>(std::count(sector.begin(), sector.end(), true)) / 36.0;
    if (rms <= o.max_residual && coverage >= o.min_coverage)
      found.push_back({centre, a, b, C, c.size()});
  }
  // One edge ring gives two contours (its two sides): keep the longer of near-identical fits.
  std::sort(found.begin(), found.end(),
            [](const Fitted& x, const Fitted& y) { return x.points > y.points; });
  std::vector<Eigen::Matrix3d> out;
  std::vector<Fitted> kept;
  for (const Fitted& f : found) {
    bool same = false;
    for (const Fitted& k : kept) {
      const double s = 1.5 + 0.05 * std::max(k.a, k.b);
      if ((f.centre - k.centre).norm() < s &&
          std::abs(std::max(f.a, f.b) - std::max(k.a, k.b)) < 2 * s &&
          std::abs(std::min(f.a, f.b) - std::min(k.a, k.b)) < 2 * s)
        same = true;
    }
    if (same) continue;
    kept.push_back(f);
    out.push_back(f.conic);
  }
  return out;
}

}  // namespace

Eigen::Matrix3d EllipseConic(const Eigen::Vector2d& centre, double a, double b, double theta) {
  STRATVIEW_CHECK(a > 0 && b > 0 && std::isfinite(a) && std::isfinite(b) && std::isfinite(theta) &&
                      centre.allFinite(),
                  "an ellipse needs positive finite semi-axes, a finite angle and centre");
  const Eigen::Matrix2d R = Eigen::Rotation2Dd(theta).toRotationMatrix();
  const Eigen::Matrix2d M =
      R * Eigen::Vector2d(1 / (a * a), 1 / (b * b)).asDiagonal() * R.transpose();
  Eigen::Matrix3d C;
  C.topLeftCorner<2, 2>() = M;
  C.topRightCorner<2, 1>() = -M * centre;
  C.bottomLeftCorner<1, 2>() = (-M * centre).transpose();
  C(2, 2) = centre.dot(M * centre) - 1;
  return C / C.norm();
}

std::vector<Eigen::Vector4d> DetectSegments(const std::string& image_path,
                                            const SegmentOptions& options) {
  return Segments(detail::ReadGrey(image_path), options);
}
std::vector<Eigen::Vector4d> DetectSegments(const unsigned char* grey, int width, int height,
                                            const SegmentOptions& options) {
  return Segments(detail::WrapGrey(grey, width, height), options);
}
std::vector<Eigen::Matrix3d> DetectEllipses(const std::string& image_path,
                                            const EllipseOptions& options) {
  return Ellipses(detail::ReadGrey(image_path), options);
}
std::vector<Eigen::Matrix3d> DetectEllipses(const unsigned char* grey, int width, int height,
                                            const EllipseOptions& options) {
  return Ellipses(detail::WrapGrey(grey, width, height), options);
}

}  // namespace stratview::vision
