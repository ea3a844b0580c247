#include "stratview/colmap/pipeline.h"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <limits>
#include <map>
#include <numeric>
#include <optional>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>
#include <unordered_map>
#include <unordered_set>

#include "stratview/base/check.h"
#include "stratview/base/decompositions.h"
#include "stratview/camera/camera.h"
#include "stratview/camera/distortion.h"
#include "stratview/metric/incremental_metric.h"
#include "stratview/projective/reconstruction.h"

namespace stratview::colmap {

ProjectiveImport ImportProjective(const Model& model, const Eigen::Matrix4d& H) {
  model.Validate();
  STRATVIEW_CHECK(H.allFinite() && std::abs(H.determinant()) > 1e-12 * std::pow(H.norm(), 4),
                  "H must be a finite, invertible 4×4 matrix");
  ProjectiveImport out;
  out.H = H;
  const Eigen::Matrix4d Hi = H.inverse();
  std::map<std::uint64_t, int> point_index;
  for (size_t k = 0; k < model.points3D.size(); ++k) {
    point_index[model.points3D[k].point3D_id] = static_cast<int>(k);
    out.points.push_back(H * model.points3D[k].xyz.homogeneous());
  }
  for (size_t i = 0; i < model.images.size(); ++i) {
    const Image& im = model.images[i];
    const Camera& cam = model.CameraById(im.camera_id);
    const Eigen::Matrix3d A = cam.PinholeIntrinsics();
    Matrix3x4d Rt;
    Rt.leftCols<3>() = im.Rotation();
    Rt.col(3) = im.tvec;
    out.cameras.push_back(A * Rt * Hi);
    out.intrinsics.push_back(A);
    for (size_t k = 0; k < im.points2D.size(); ++k) {
      const auto it = point_index.find(im.points2D[k].point3D_id);
      if (im.points2D[k].point3D_id == kInvalidPoint3DId || it == point_index.end()) continue;
      out.observations.push_back(
          {static_cast<int>(i), it->second, cam.Undistort(im.points2D[k].xy)});
      out.keypoints.emplace_back(static_cast<int>(i), static_cast<int>(k));
    }
  }
  return out;
}

SpaceQuery SpaceQueryFromModel(const Model& model) {
  const ProjectiveImport imp = ImportProjective(model);
  SpaceQuery q;
  q.points = imp.points;
  q.cameras = imp.cameras;
  const Eigen::Vector2d none = Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
  q.observations.assign(imp.cameras.size(), Vector2dList(imp.points.size(), none));
  for (const auto& o : imp.observations)
    q.observations[static_cast<size_t>(o.camera)][static_cast<size_t>(o.point)] = o.x;
  return q;
}

Eigen::Matrix4d RandomSpaceHomography(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 0.5);
  for (;;) {
    Eigen::Matrix4d H = Eigen::Matrix4d::Identity();
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) H(r, c) += n(rng);
    Eigen::JacobiSVD<Eigen::Matrix4d> svd(H);
    if (svd.singularValues()(3) > 0.05 * svd.singularValues()(0)) return H;
  }
}

namespace {

Eigen::Vector4d Quaternion(const Eigen::Matrix3d& R) {
  Eigen::Quaterniond q(R);
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1.0;
  return Eigen::Vector4d(q.w(), q.x(), q.y(), q.z());
}

// A COLMAP camera of the metric stage's model: intrinsics A (zero skew) and distortion d =
// (k1, k2, p1, p2) (camera/distortion.h, the same formulas as COLMAP's models).
Camera MetricCamera(std::uint32_t id, CameraModel model, const Eigen::Matrix3d& A,
                    const Eigen::Vector4d& d, std::uint64_t w, std::uint64_t h) {
  const double f = HasSquarePixels(model) ? 0.5 * (A(0, 0) + A(1, 1)) : A(0, 0);
  switch (model) {
    case CameraModel::kSimplePinhole:
      return Camera{
          id, static_cast<int>(CameraModelId::kSimplePinhole), w, h, {f, A(0, 2), A(1, 2)}};
    case CameraModel::kSimpleRadial:
      return Camera{
          id, static_cast<int>(CameraModelId::kSimpleRadial), w, h, {f, A(0, 2), A(1, 2), d(0)}};
    case CameraModel::kRadial:
      return Camera{
          id, static_cast<int>(CameraModelId::kRadial), w, h, {f, A(0, 2), A(1, 2), d(0), d(1)}};
    case CameraModel::kOpenCV:
      return Camera{id,
                    static_cast<int>(CameraModelId::kOpenCV),
                    w,
                    h,
                    {A(0, 0), A(1, 1), A(0, 2), A(1, 2), d(0), d(1), d(2), d(3)}};
    case CameraModel::kPinhole:
      break;
  }
  return Camera{
      id, static_cast<int>(CameraModelId::kPinhole), w, h, {A(0, 0), A(1, 1), A(0, 2), A(1, 2)}};
}

// COLMAP camera id of a view: one per intrinsics block (shared, groups with changes, per view).
std::uint32_t CameraIdOf(const SelfCalibrationResult& r, size_t view) {
  if (!r.intrinsics_groups.empty())
    return static_cast<std::uint32_t>(r.intrinsics_groups[view] + 1);
  return r.intrinsics == "constant" ? 1u : static_cast<std::uint32_t>(view + 1);
}

Eigen::Vector4d DistortionOf(const SelfCalibrationResult& r, size_t view) {
  return view < r.distortion.size() ? r.distortion[view] : Eigen::Vector4d::Zero();
}

}  // namespace

Model MetricModel(const Model& source, const ProjectiveImport& imp,
                  const SelfCalibrationResult& r) {
  STRATVIEW_CHECK(r.HasMetricModel(),
                  "the upgrade did not succeed (" << r.status << "): " << r.reason);
  STRATVIEW_CHECK(
      r.cameras.size() == source.images.size() && r.points.size() == source.points3D.size(),
      "the result does not match the model (" << r.cameras.size() << " cameras, " << r.points.size()
                                              << " points)");
  Model m;
  std::set<std::uint32_t> written;
  // Per image and keypoint: the imported observation's index (−1: not imported). Vectors, not
  // ordered maps over every observation (1000 images × 8·10⁵ observations: 0.7 s).
  std::vector<std::vector<int>> obs_of(source.images.size());
  for (size_t i = 0; i < source.images.size(); ++i)
    obs_of[i].assign(source.images[i].points2D.size(), -1);
  for (size_t k = 0; k < imp.keypoints.size(); ++k) {
    const auto [i, kp] = imp.keypoints[k];
    STRATVIEW_CHECK(
        i >= 0 && static_cast<size_t>(i) < obs_of.size() && kp >= 0 &&
            static_cast<size_t>(kp) < obs_of[i].size(),
        "the import does not match the model (keypoint " << kp << " of image " << i << ")");
    obs_of[i][kp] = static_cast<int>(k);
  }
  // (image index, keypoint) the metric fit dropped.
  auto outlier = [&](int i, int kp) {
    const int k = obs_of[i][kp];
    return k >= 0 && !r.inlier.empty() && !r.inlier[k];
  };
  std::unordered_map<std::uint32_t, int> index_of;
  for (size_t i = 0; i < source.images.size(); ++i)
    index_of[source.images[i].image_id] = static_cast<int>(i);
  for (size_t i = 0; i < source.images.size(); ++i) {
    const Image& src = source.images[i];
    const Camera& sc = source.CameraById(src.camera_id);
    const CameraDecomposition d = DecomposeCamera(r.cameras[i]);
    const std::uint32_t cid = CameraIdOf(r, i);
    if (!written.count(cid) && written.insert(cid).second)
      m.cameras.push_back(
          MetricCamera(cid, r.camera_model, d.A, DistortionOf(r, i), sc.width, sc.height));
    Image im;
    im.image_id = src.image_id;
    im.name = src.name;
    im.camera_id = cid;
    im.qvec = Quaternion(d.R);
    im.tvec = d.T;
    im.points2D.reserve(src.points2D.size());
    for (size_t k = 0; k < src.points2D.size(); ++k) {
      Point2D p = src.points2D[k];
      const int o = obs_of[i][k];
      p.xy = o >= 0 ? imp.observations[o].x : sc.Undistort(p.xy);
      im.points2D.push_back(p);
    }
    m.images.push_back(im);
  }
  // Points the metric fit left out, and observations it dropped as outliers, are not written.
  std::unordered_set<std::uint64_t> kept;
  kept.reserve(source.points3D.size());
  for (size_t k = 0; k < source.points3D.size(); ++k) {
    Point3D p = source.points3D[k];
    const Eigen::Vector4d X = r.points[k];
    std::vector<TrackElement> track;
    for (const auto& e : p.track)
      if (!outlier(index_of.at(e.image_id), static_cast<int>(e.point2D_idx))) track.push_back(e);
    if (X(3) == 0.0 || track.size() < 2) continue;
    p.track = std::move(track);
    p.xyz = X.hnormalized();
    kept.insert(p.point3D_id);
    m.points3D.push_back(p);
  }
  for (size_t i = 0; i < m.images.size(); ++i)
    for (size_t k = 0; k < m.images[i].points2D.size(); ++k) {
      auto& id = m.images[i].points2D[k].point3D_id;
      if (id != kInvalidPoint3DId &&
          (!kept.count(id) || outlier(static_cast<int>(i), static_cast<int>(k))))
        id = kInvalidPoint3DId;
    }
  return m;
}

void ReconstructOptions::Check() const {
  STRATVIEW_CHECK(
      intrinsics == "constant" || intrinsics == "per_image" || intrinsics == "auto",
      "intrinsics must be 'constant', 'per_image' or 'auto', got '" << intrinsics << "'");
  STRATVIEW_CHECK(min_inliers >= 8, "min_inliers must be ≥ 8");
  STRATVIEW_CHECK(std::isfinite(outlier_threshold) && outlier_threshold > 0.0,
                  "outlier_threshold must be positive");
  for (double t : retry_outlier_thresholds)
    STRATVIEW_CHECK(std::isfinite(t) && t > 0.0, "retry_outlier_thresholds must be positive");
  STRATVIEW_CHECK(min_track_length >= 2, "min_track_length must be ≥ 2");
  STRATVIEW_CHECK(ladder_min_track_views >= 2, "ladder_min_track_views must be ≥ 2");
  STRATVIEW_CHECK(metric_after_views == -1 || metric_after_views == 0 || metric_after_views >= 3,
                  "metric_after_views must be −1 (automatic), 0 (off) or ≥ 3");
  projective.Check();
}

int ReconstructOptions::MetricAfterViews(int num_images) const {
  const int n = metric_after_views >= 0 ? metric_after_views : std::clamp(num_images / 3, 5, 100);
  return intrinsics == "constant" && n > 0 && num_images >= 2 * n ? n : 0;
}

namespace {

std::string Num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

const DatabaseImage& DbImage(const Database& db, std::uint32_t id) {
  for (const auto& x : db.images)
    if (x.image_id == id) return x;
  STRATVIEW_CHECK(false, "the database has no image " << id);
  return db.images.front();
}

const Camera& DbCamera(const Database& db, std::uint32_t image_id) {
  const std::uint32_t cid = DbImage(db, image_id).camera_id;
  for (const auto& c : db.cameras)
    if (c.camera_id == cid) return c;
  STRATVIEW_CHECK(false, "image " << image_id << " has no camera row (camera " << cid << ")");
  return db.cameras.front();
}

// The tracks the ladder fits (ReconstructOptions::ladder_min_track_views): per point, whether it
// is seen in at least min_views views — when those tracks hold ≥ 30 % of the observations and
// ≥ 30 of every view's; otherwise every track (empty result: all).
std::vector<char> LadderTracks(const std::vector<Observation>& obs, size_t num_points,
                               size_t num_views, int min_views) {
  if (min_views <= 2) return {};
  std::vector<int> len(num_points, 0), per_view(num_views, 0);
  for (const Observation& o : obs) ++len[static_cast<size_t>(o.point)];
  std::vector<char> keep(num_points, 0);
  size_t kept = 0;
  for (size_t p = 0; p < num_points; ++p) keep[p] = len[p] >= min_views;
  for (const Observation& o : obs)
    if (keep[static_cast<size_t>(o.point)]) ++kept, ++per_view[static_cast<size_t>(o.camera)];
  const bool enough =
      10 * kept >= 3 * obs.size() && *std::min_element(per_view.begin(), per_view.end()) >= 30;
  return enough ? keep : std::vector<char>{};
}

// A track the ladder did not fit, placed by the metric cameras: each observation undistorted,
// the point triangulated by least squares, then kept only if it lies in front of every camera and
// every distorted reprojection is within gate pixels (a two-view track has one redundant
// coordinate: an observation beyond the gate leaves the point undetermined). W = 0: dropped.
Eigen::Vector4d PlaceTrack(const SelfCalibrationResult& r,
                           const std::vector<CameraDecomposition>& dec,
                           const std::vector<Observation>& obs, const std::vector<size_t>& ks,
                           double gate) {
  Matrix34dList Rt;
  Vector3dList xs;
  for (size_t k : ks) {
    const Observation& o = obs[k];
    const CameraDecomposition& d = dec[static_cast<size_t>(o.camera)];
    const Eigen::Vector3d n = d.A.inverse() * o.x.homogeneous();
    const std::optional<Eigen::Vector2d> u =
        UndistortNormalized(DistortionOf(r, static_cast<size_t>(o.camera)), n.hnormalized());
    if (!u) return Eigen::Vector4d::Zero();
    Matrix3x4d P;
    P << d.R, d.T;
    Rt.push_back(P);
    xs.push_back(u->homogeneous());
  }
  Eigen::Vector4d X;
  try {
    X = TriangulatePointRefined(Rt, xs);
  } catch (const std::invalid_argument&) {
    return Eigen::Vector4d::Zero();
  }
  if (!(std::abs(X(3)) > 1e-12 * X.norm())) return Eigen::Vector4d::Zero();
  const Eigen::Vector3d Xe = X.hnormalized();
  for (size_t k : ks) {
    const Observation& o = obs[k];
    const CameraDecomposition& d = dec[static_cast<size_t>(o.camera)];
    const Eigen::Vector3d Xc = d.R * Xe + d.T;
    if (!(Xc(2) > 0.0) ||
        !((ProjectWithDistortion(d.A, DistortionOf(r, static_cast<size_t>(o.camera)), Xc) - o.x)
              .norm() <= gate))
      return Eigen::Vector4d::Zero();
  }
  return Xe.homogeneous();
}

}  // namespace

void UpgradeOptions::Check() const {
  SelfCalibrationOptions o = ladder;  // as UpgradeModel runs it (its intrinsics from here)
  o.intrinsics = intrinsics;
  o.Check();
}

UpgradeResult UpgradeModel(const Model& model, const UpgradeOptions& options) {
  options.Check();
  const ProjectiveImport imp = ImportProjective(model, RandomSpaceHomography(options.seed));
  SelfCalibrationOptions o = options.ladder;
  o.intrinsics = options.intrinsics;
  o.calibration.square_pixels = o.bundle.square_pixels = true;
  o.camera_model = options.camera_model;
  o.principal_points.clear();
  for (const auto& im : model.images) {
    const Camera& c = model.CameraById(im.camera_id);
    o.principal_points.emplace_back(0.5 * c.width, 0.5 * c.height);
  }
  UpgradeResult r;
  r.ladder = SelfCalibrate(imp.cameras, imp.points, imp.observations, o);
  if (r.ladder.HasMetricModel()) r.model = MetricModel(model, imp, r.ladder);
  return r;
}

ReconstructResult ReconstructFromDatabase(const Database& db, const ReconstructOptions& options) {
  options.Check();
  ReconstructResult res;
  ReportProgress(options.progress, "tracks", 0, 0);
  // Verified pairs (not undefined, degenerate or watermark) with enough inliers.
  std::vector<std::pair<std::pair<std::uint32_t, std::uint32_t>, const TwoViewGeometry*>> pairs;
  std::set<std::uint32_t> used;
  for (const auto& [ids, g] : db.two_view_geometries) {
    if (g.config == 0 || g.config == 1 || g.config == 7) continue;
    if (static_cast<int>(g.inlier_matches.size()) < options.min_inliers) continue;
    if (!db.keypoints.count(ids.first) || !db.keypoints.count(ids.second)) continue;
    pairs.push_back({ids, &g});
    used.insert(ids.first);
    used.insert(ids.second);
  }
  STRATVIEW_CHECK(pairs.size() >= 1 && used.size() >= 2,
                  "the database has no verified image pair with ≥ " << options.min_inliers
                                                                    << " inlier matches");
  std::map<std::uint32_t, int> view;
  for (const auto& im : db.images)
    if (used.count(im.image_id))
      view[im.image_id] = static_cast<int>(res.image_ids.size()),
      res.image_ids.push_back(im.image_id);
  // Nodes = (view, keypoint); tracks grown from the inlier matches, best-supported first, never
  // two keypoints of one image in a track (projective/tracks.h).
  std::vector<int> offset(res.image_ids.size() + 1, 0);
  for (size_t v = 0; v < res.image_ids.size(); ++v)
    offset[v + 1] = offset[v] + static_cast<int>(db.keypoints.at(res.image_ids[v]).size());
  std::vector<int> node_view(offset.back());
  for (size_t v = 0; v < res.image_ids.size(); ++v)
    std::fill(node_view.begin() + offset[v], node_view.begin() + offset[v + 1],
              static_cast<int>(v));
  std::vector<std::pair<int, int>> matches;
  for (const auto& [ids, g] : pairs) {
    const int va = view.at(ids.first), vb = view.at(ids.second);
    const int na = offset[va + 1] - offset[va], nb = offset[vb + 1] - offset[vb];
    for (const auto& [a, b] : g->inlier_matches) {
      STRATVIEW_CHECK(static_cast<int>(a) < na && static_cast<int>(b) < nb,
                      "inlier match (" << a << ", " << b << ") out of range for images "
                                       << ids.first << ", " << ids.second);
      matches.emplace_back(offset[va] + static_cast<int>(a), offset[vb] + static_cast<int>(b));
    }
  }
  res.num_pairs = static_cast<int>(pairs.size());
  const std::vector<std::vector<int>> tracks =
      BuildTracks(node_view, matches, options.min_track_length, &res.track_statistics);
  std::vector<std::pair<int, int>>().swap(matches);
  std::vector<Observation> obs;
  std::vector<std::pair<int, int>> obs_kp;  // (view, keypoint)
  int track_id = 0;
  for (const std::vector<int>& nodes : tracks) {
    for (int node : nodes) {
      const int v = node_view[node];
      const int k = node - offset[v];
      obs.push_back({v, track_id, db.keypoints.at(res.image_ids[v])[k]});
      obs_kp.emplace_back(v, k);
    }
    ++track_id;
  }
  res.num_tracks = track_id;
  res.num_observations = static_cast<int>(obs.size());
  // The projective stage under each gate in turn until a camera model fits (see
  // ReconstructOptions::retry_outlier_thresholds); the last attempt is kept if none does.
  std::vector<double> gates{options.outlier_threshold};
  gates.insert(gates.end(), options.retry_outlier_thresholds.begin(),
               options.retry_outlier_thresholds.end());
  Matrix34dList Ps;
  Vector4dList X;
  std::vector<std::uint32_t> reg_ids;
  std::vector<Observation> used_obs;
  std::vector<std::pair<int, int>> used_kp;
  bool ladder_subset = false;  // the ladder fitted a subset of the tracks (LadderTracks)
  std::vector<int> lpoint;     // per point of X: its index among the ladder's points, or −1
  std::string earlier;         // the attempts that found no model
  // Shared by every attempt: the image centres (principal-point priors, per view), the ladder's
  // options with the square-pixel choice, and the metric hooks' options (state: one per attempt).
  const int num_views = static_cast<int>(res.image_ids.size());
  std::vector<Eigen::Vector2d> centres;
  for (std::uint32_t id : res.image_ids) {
    const Camera& cam = DbCamera(db, id);
    centres.emplace_back(0.5 * static_cast<double>(cam.width),
                         0.5 * static_cast<double>(cam.height));
  }
  SelfCalibrationOptions base = options.ladder;
  base.calibration.square_pixels = base.calibration.square_pixels || options.square_pixels;
  base.bundle.square_pixels = base.bundle.square_pixels || options.square_pixels;
  const int metric_after = options.MetricAfterViews(num_views);
  IncrementalMetricOptions mo;
  if (metric_after > 0) {
    mo.upgrade_after_views = metric_after;
    mo.self_calibration = base;
    if (base.principal_points.empty()) mo.principal_points = centres;
  }
  // The last attempt, when no gate gave a model (constant intrinsics): the calibrated start at the
  // focal guess (ReconstructOptions::calibrated_fallback), under the first gate.
  const double f_guess = FocalGuess(base, centres[0]);
  const bool fallback = options.calibrated_fallback && options.intrinsics == "constant";
  if (fallback) gates.push_back(options.outlier_threshold);
  for (size_t g = 0; g < gates.size(); ++g) {
    Ps.clear(), X.clear(), reg_ids.clear(), used_obs.clear(), used_kp.clear();
    const bool calibrated = fallback && g + 1 == gates.size();
    res.outlier_threshold = gates[g];
    IncrementalOptions io = options.projective;
    io.outlier_threshold = gates[g];
    io.progress = options.progress;
    if (metric_after > 0) io.stratum = MetricStratumHooks(mo);
    if (calibrated) {
      IncrementalMetricOptions co = mo;
      co.self_calibration = base;
      co.upgrade_after_views = 2;
      co.calibrated_focal = f_guess;
      if (base.principal_points.empty()) co.principal_points = centres;
      io.stratum = MetricStratumHooks(co);
    }
    res.projective = ReconstructProjective(num_views, obs, io);
    const ProjectiveReconstruction& pr = res.projective;
    // The registered views and triangulated tracks, reindexed.
    std::vector<int> vmap(res.image_ids.size(), -1), pmap(track_id, -1);
    for (size_t v = 0; v < res.image_ids.size(); ++v)
      if (pr.registered[v])
        vmap[v] = static_cast<int>(Ps.size()), Ps.push_back(pr.cameras[v]),
        reg_ids.push_back(res.image_ids[v]);
    for (int p = 0; p < track_id; ++p)
      if (pr.triangulated[p]) pmap[p] = static_cast<int>(X.size()), X.push_back(pr.points[p]);
    for (size_t k = 0; k < obs.size(); ++k) {
      if (!pr.inlier[k] || vmap[obs[k].camera] < 0 || pmap[obs[k].point] < 0) continue;
      used_obs.push_back({vmap[obs[k].camera], pmap[obs[k].point], obs[k].x});
      used_kp.push_back(obs_kp[k]);
    }
    SelfCalibrationOptions lo = base;
    // The projective stage ended with a global adjustment: the ladder does not repeat it.
    lo.projective_refine = false;
    lo.intrinsics = options.intrinsics;
    lo.camera_model = options.camera_model;
    // A metric frame already (StratumHooks): the plane at infinity is known — self-calibrated
    // from the first views, so a critical motion of the whole set still applies.
    if (pr.metric_from_views > 0) {
      lo.plane_at_infinity = Eigen::Vector4d::UnitW();
      lo.plane_at_infinity_self_calibrated = !calibrated;
    }
    if (lo.principal_points.empty())
      for (std::uint32_t id : reg_ids) lo.principal_points.push_back(centres[view.at(id)]);
    if (Ps.size() < 2) {
      res.status = "failed: fewer than two views registered (" + pr.status + ")";
      res.ladder = SelfCalibrationResult{};
      if (g + 1 < gates.size()) {
        earlier += " gate " + Num(gates[g]) + " px: " + res.status + ";";
        continue;
      }
      if (!earlier.empty()) res.status += " (also tried:" + earlier + ")";
      return res;
    }
    // The ladder fits the tracks seen in ≥ ladder_min_track_views views (LadderTracks); the
    // others are placed by its metric cameras after the loop (PlaceTrack).
    const std::vector<char> in_ladder =
        LadderTracks(used_obs, X.size(), Ps.size(), options.ladder_min_track_views);
    ladder_subset = !in_ladder.empty();
    Vector4dList lX;
    std::vector<Observation> lobs;
    lpoint.assign(X.size(), -1);
    for (size_t p = 0; p < X.size(); ++p)
      if (!ladder_subset || in_ladder[p])
        lpoint[p] = static_cast<int>(lX.size()), lX.push_back(X[p]);
    for (const Observation& o : used_obs)
      if (lpoint[static_cast<size_t>(o.point)] >= 0)
        lobs.push_back({o.camera, lpoint[static_cast<size_t>(o.point)], o.x});
    res.ladder_cameras = Ps;
    res.ladder_points = lX;
    res.ladder_observations = lobs;
    ReportProgress(options.progress, "self-calibration", static_cast<int>(Ps.size()),
                   static_cast<int>(res.image_ids.size()));
    lo.Check();  // a bad option is the caller's error, thrown
    try {
      res.ladder = SelfCalibrate(Ps, lX, lobs, lo);
    } catch (const std::invalid_argument& e) {
      // The options are checked: what the ladder refuses is the projective reconstruction this
      // stage built (e.g. two views whose centres coincide — entry-P10, a nearly planar scene,
      // on one pycolmap database). A failure of this attempt, not of the call.
      res.ladder = SelfCalibrationResult{};
      res.ladder.reason = std::string("the projective reconstruction is degenerate: ") + e.what();
    }
    if (calibrated && res.ladder.HasMetricModel()) {
      // Not self-calibrated: the frame rests on the focal guess (the adjustments refine f).
      res.ladder.status = SelfCalibrationStatus::kNearCritical;
      res.ladder.fixed.push_back(
          "the plane at infinity: from a calibrated start at the focal guess f = " + Num(f_guess) +
          " px and the image centre (no self-calibration succeeded), f refined by bundle "
          "adjustment");
      res.ladder.reason =
          "self-calibration found no metric model; the metric frame comes from a "
          "calibrated start at the focal guess " +
          Num(f_guess) +
          " px (the essential matrix of the pair sharing most "
          "tracks), refined with the camera model — as COLMAP's mapper does" +
          (res.ladder.reason.empty() ? "" : "; " + res.ladder.reason);
    }
    if (res.ladder.HasMetricModel()) break;
    if (g + 1 < gates.size())
      earlier += " gate " + Num(gates[g]) + " px: " + res.ladder.StatusName() + " (" +
                 res.ladder.reason + ");";
    // A critical motion of all the views is the cameras' path, not the gate's: the looser gates
    // would find it again (the rendered orbit: 6 s of 26), so the calibrated start comes next.
    if (fallback && !calibrated && res.ladder.status == SelfCalibrationStatus::kCritical &&
        static_cast<int>(Ps.size()) == num_views)
      for (; g + 2 < gates.size(); ++g)
        earlier += " gate " + Num(gates[g + 1]) +
                   " px: not tried (a critical motion of all the views does not depend on the "
                   "outlier gate);";
  }
  if (!earlier.empty())
    res.ladder.reason += (res.ladder.reason.empty() ? "" : "; ") + std::string("projective gate ") +
                         Num(res.outlier_threshold) + " px after:" + earlier;
  res.status = res.ladder.StatusName();
  ReportProgress(options.progress, "metric model", 0, 0);
  if (!res.ladder.HasMetricModel()) return res;
  std::vector<CameraDecomposition> dec;  // per view: the metric camera A [R | T]
  for (const Matrix3x4d& P : res.ladder.cameras) dec.push_back(DecomposeCamera(P));
  if (ladder_subset) {
    // Every track in the model: the ladder's, then the others placed by its metric cameras and
    // kept within the metric stage's outlier gate (plain least squares: the projective gate).
    double gate = options.ladder.MetricOutlierGate(res.ladder.projective_rms);
    if (gate == 0.0) gate = res.outlier_threshold;
    Vector4dList points(X.size(), Eigen::Vector4d::Zero());
    std::vector<bool> inlier(used_obs.size(), false);
    std::vector<std::vector<size_t>> of_point(X.size());
    size_t li = 0;  // the ladder's observations are used_obs' of its points, in order
    for (size_t k = 0; k < used_obs.size(); ++k) {
      const size_t p = static_cast<size_t>(used_obs[k].point);
      if (lpoint[p] < 0) {
        of_point[p].push_back(k);
        continue;
      }
      inlier[k] = res.ladder.inlier.empty() || res.ladder.inlier[li];
      ++li;
      points[p] = res.ladder.points[static_cast<size_t>(lpoint[p])];
    }
    int placed = 0, dropped = 0, placed_obs = 0;
    for (size_t p = 0; p < X.size(); ++p) {
      if (lpoint[p] >= 0 || of_point[p].empty()) continue;
      points[p] = PlaceTrack(res.ladder, dec, used_obs, of_point[p], gate);
      if (points[p](3) == 0.0) {
        ++dropped;
        continue;
      }
      ++placed, placed_obs += static_cast<int>(of_point[p].size());
      for (size_t k : of_point[p]) inlier[k] = true;
    }
    res.ladder.points = std::move(points);
    res.ladder.inlier = std::move(inlier);
    res.ladder_points = X;
    res.ladder_observations = used_obs;
    StageReport st{"tracks after the ladder",
                   "the tracks in fewer than " + Num(options.ladder_min_track_views) +
                       " views: triangulated with the metric cameras (least squares on the "
                       "undistorted observations), kept within the outlier gate",
                   "ok",
                   "the camera model, plane at infinity and metric adjustment use only the "
                   "tracks in more views: a two-view track has one redundant coordinate, and "
                   "mismatches along the epipolar lines (repeated structure) bend the intrinsics",
                   {{"tracks fitted by the ladder",
                     static_cast<double>(std::count_if(lpoint.begin(), lpoint.end(),
                                                       [](int q) { return q >= 0; }))},
                    {"tracks placed", static_cast<double>(placed)},
                    {"observations placed", static_cast<double>(placed_obs)},
                    {"tracks dropped", static_cast<double>(dropped)},
                    {"gate (px)", gate}}};
    res.ladder.stages.push_back(st);
  }
  // The metric model: one image per registered view, one point per triangulated track.
  std::set<std::uint32_t> written;
  Model& m = res.model;
  std::map<std::pair<int, int>, std::uint64_t> point_of;  // (view, keypoint) → point3D_id
  // Observations the metric fit dropped as outliers are not part of any track.
  auto metric_inlier = [&](size_t k) { return res.ladder.inlier.empty() || res.ladder.inlier[k]; };
  for (size_t k = 0; k < used_obs.size(); ++k)
    if (metric_inlier(k)) point_of[used_kp[k]] = static_cast<std::uint64_t>(used_obs[k].point) + 1;
  for (size_t v = 0; v < Ps.size(); ++v) {
    const std::uint32_t id = reg_ids[v];
    const int vi = view.at(id);
    const Camera& dcam = DbCamera(db, id);
    const CameraDecomposition& d = dec[v];
    const std::uint32_t cid = CameraIdOf(res.ladder, v);
    if (!written.count(cid) && written.insert(cid).second)
      m.cameras.push_back(MetricCamera(cid, res.ladder.camera_model, d.A,
                                       DistortionOf(res.ladder, v), dcam.width, dcam.height));
    Image im;
    im.image_id = id;
    im.name = DbImage(db, id).name;
    im.camera_id = cid;
    im.qvec = Quaternion(d.R);
    im.tvec = d.T;
    const auto& kps = db.keypoints.at(id);
    for (size_t k = 0; k < kps.size(); ++k) {
      const auto it = point_of.find({vi, static_cast<int>(k)});
      im.points2D.push_back({kps[k], it == point_of.end() ? kInvalidPoint3DId : it->second});
    }
    m.images.push_back(im);
  }
  std::vector<Point3D> pts(X.size());
  for (size_t p = 0; p < X.size(); ++p) pts[p].point3D_id = p + 1;
  std::vector<double> err2(X.size(), 0.0);
  for (size_t k = 0; k < used_obs.size(); ++k) {
    if (!metric_inlier(k)) continue;
    const auto& o = used_obs[k];
    pts[o.point].track.push_back(
        {reg_ids[o.camera], static_cast<std::uint32_t>(used_kp[k].second)});
    const Eigen::Vector4d& Xm = res.ladder.points[o.point];
    if (Xm(3) == 0.0) continue;
    const CameraDecomposition& dc = dec[static_cast<size_t>(o.camera)];
    const Eigen::Vector3d Xc = dc.R * Xm.hnormalized() + dc.T;
    err2[o.point] +=
        (ProjectWithDistortion(dc.A, DistortionOf(res.ladder, o.camera), Xc) - o.x).squaredNorm();
  }
  for (size_t p = 0; p < X.size(); ++p) {
    const Eigen::Vector4d& Xm = res.ladder.points[p];
    if (Xm(3) == 0.0 || pts[p].track.size() < 2) continue;
    pts[p].xyz = Xm.hnormalized();
    pts[p].error = std::sqrt(err2[p] / pts[p].track.size());
    m.points3D.push_back(pts[p]);
  }
  // Keypoints whose point was dropped (at infinity) lose their reference.
  std::set<std::uint64_t> kept;
  for (const auto& p : m.points3D) kept.insert(p.point3D_id);
  for (auto& im : m.images)
    for (auto& p : im.points2D)
      if (p.point3D_id != kInvalidPoint3DId && !kept.count(p.point3D_id))
        p.point3D_id = kInvalidPoint3DId;
  m.Validate();
  return res;
}

}  // namespace stratview::colmap
