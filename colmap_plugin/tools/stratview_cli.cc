// stratview — command-line tool in COLMAP's style of flags:
//   stratview upgrade     --input_path MODEL --output_path DIR [--assume constant|per_image|auto]
//   stratview reconstruct --database_path DB --output_path DIR [--assume …]
//   stratview analyze     --input_path MODEL | --database_path DB
//   stratview index       build | query | info (invariant index of planar or 3D point models)
//   stratview batch       reconstruct | upgrade many inputs on a Dask cluster; like
//                         `index build --shards N` and `index query` of a shard folder, it runs
//                         the Python package (python -m stratview.distributed)
// Every command accepts --help. Errors print a message and exit with status 1 (2 for usage
// errors; 3 when reconstruct finds no metric model and writes the projective one). Databases are
// opened read-only.
#include <unistd.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "stratview/affine/affine_calibration.h"
#include "stratview/colmap/database.h"
#include "stratview/colmap/model.h"
#include "stratview/colmap/pipeline.h"
#include "stratview/metric/self_calibration.h"
#include "stratview/recognition/index.h"
#ifdef STRATVIEW_CLI_VISION
#include "stratview/vision/image_features.h"
#include "stratview/vision/keypoints.h"
#endif

namespace {

using namespace stratview;
using namespace stratview::colmap;

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Flags {
  std::map<std::string, std::string> values;
  bool help = false;
  bool quiet = false;  // --quiet: no progress lines on stderr
};

bool g_quiet = false;  // --quiet on any command: set by Parse before any work

Flags Parse(int argc, char** argv, int first, const std::set<std::string>& allowed) {
  Flags f;
  for (int i = first; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      f.help = true;
      continue;
    }
    if (a == "--quiet") {
      f.quiet = g_quiet = true;
      continue;
    }
    if (a.rfind("--", 0) != 0) throw UsageError("unexpected argument '" + a + "'");
    std::string key = a.substr(2), value;
    const size_t eq = key.find('=');
    if (eq != std::string::npos) {
      value = key.substr(eq + 1);
      key = key.substr(0, eq);
    } else {
      if (i + 1 >= argc) throw UsageError("--" + key + " needs a value");
      value = argv[++i];
    }
    if (!allowed.count(key)) throw UsageError("unknown option --" + key);
    f.values[key] = value;
  }
  return f;
}

std::string Get(const Flags& f, const std::string& key, const std::string& fallback = "") {
  const auto it = f.values.find(key);
  return it == f.values.end() ? fallback : it->second;
}

std::string Require(const Flags& f, const std::string& key) {
  const std::string v = Get(f, key);
  if (v.empty()) throw UsageError("--" + key + " is required");
  return v;
}

void Progress(const std::string& msg) {
  if (g_quiet) return;
  static const auto start = std::chrono::steady_clock::now();
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cerr << "[stratview " << std::fixed;
  std::cerr.precision(1);
  std::cerr << s << " s] " << msg << std::endl;
}

std::string Assume(const Flags& f) {
  const std::string a = Get(f, "assume", "constant");
  if (a != "constant" && a != "per_image" && a != "auto")
    throw UsageError("--assume must be constant, per_image or auto, got '" + a + "'");
  return a;
}

void Write(const Model& m, const std::string& dir, const std::string& type) {
  if (type == "BIN" || type == "bin")
    WriteModelBinary(m, dir);
  else if (type == "TXT" || type == "txt")
    WriteModelText(m, dir);
  else
    throw UsageError("--output_type must be BIN or TXT, got '" + type + "'");
}

void PrintSummary(const SelfCalibrationResult& r) {
  std::cout << r.Report();
  if (!r.A.empty()) {
    std::cout << "\nrecovered intrinsics (view 0): f = (" << r.A[0](0, 0) << ", " << r.A[0](1, 1)
              << "), principal point = (" << r.A[0](0, 2) << ", " << r.A[0](1, 2) << ")\n";
    if (r.projective_rms >= 0)
      std::cout << "reprojection RMS: projective " << r.projective_rms << " px, metric "
                << r.metric_rms << " px\n";
  }
  for (const auto& u : r.unobservable) std::cout << "unobservable: " << u << "\n";
}

const char* kUpgradeHelp =
    "stratview upgrade --input_path MODEL --output_path DIR [options]\n"
    "  Discards the metric frame of a COLMAP model (random 4×4 H), upgrades the projective\n"
    "  reconstruction to metric (self-calibration ladder) and writes a model of --camera_model.\n"
    "  --assume constant|per_image|auto   intrinsics model (default constant)\n"
    "  --camera_model SIMPLE_PINHOLE|PINHOLE|SIMPLE_RADIAL|RADIAL|OPENCV  (default SIMPLE_RADIAL;\n"
    "                                     lens distortion is estimated in the metric BA)\n"
    "  --output_type BIN|TXT              (default BIN)\n"
    "  --seed N                           seed of the random H (default 0)\n"
    "  --distortion_rung 0|1              the chosen camera model also without lens distortion,\n"
    "                                     BIC keeps the distortion only when the data pay for it\n"
    "                                     (default 1)\n";
const char* kReconstructHelp =
    "stratview reconstruct --database_path DB --output_path DIR [options]\n"
    "  Uncalibrated SfM from a COLMAP database alone (opened read-only): tracks from the verified\n"
    "  inlier matches, projective reconstruction, self-calibration, metric bundle adjustment.\n"
    "  Exit status 0: a metric model was written (status ok or near-critical); 3: no camera model\n"
    "  fits (status failed/critical) — the projective reconstruction is written instead, as\n"
    "  DIR/projective/cameras.txt (NAME and the 3×4 P row-major per line) and points.txt (X Y Z "
    "W).\n"
    "  --assume constant|per_image|auto   intrinsics model (default constant)\n"
    "  --camera_model SIMPLE_PINHOLE|PINHOLE|SIMPLE_RADIAL|RADIAL|OPENCV  (default SIMPLE_RADIAL;\n"
    "                                     lens distortion is estimated in the metric BA)\n"
    "  --output_type BIN|TXT              (default BIN)\n"
    "  --min_inliers N                    verified pairs with fewer inliers are ignored (15)\n"
    "  --max_reprojection_error PX        outlier gate of the projective stage (2; if no camera\n"
    "                                     model fits, once more at 4; the metric stage drops\n"
    "                                     ≤ 2 % more, mismatches the projective fit absorbed)\n"
    "  --metric_after_views N             constant intrinsics, ≥ 2N images: leave the projective\n"
    "                                     stratum once N views self-calibrate; 0: never; -1\n"
    "                                     (default): a third of the images, 5 to 100\n"
    "  --calibrated_fallback 0|1          constant intrinsics: when self-calibration gives no\n"
    "                                     model, a calibrated start at the focal guess\n"
    "                                     1.2·max(w, h) (near-critical, stated; default 1)\n"
    "  --ladder_min_track_views N         self-calibration fits the tracks seen in ≥ N views\n"
    "                                     when they are plentiful; the others are placed by\n"
    "                                     its metric cameras after (default 3; 2: all tracks)\n"
    "  --distortion_rung 0|1              the chosen camera model also without lens distortion,\n"
    "                                     BIC keeps the distortion only when the data pay for it\n"
    "                                     (default 1)\n"
    "  --quiet                            no progress lines (stage, views registered, elapsed) on "
    "stderr\n";
const char* kAnalyzeHelp =
    "stratview analyze --input_path MODEL | --database_path DB [--assume …]\n"
    "  Stratified diagnostics: per-pair constant-intrinsics test (eigenvalue moduli of H∞),\n"
    "  critical motions, the plane at infinity, reprojection errors. Writes nothing.\n";
const char* kMainHelp =
    "stratview — stratified (projective → affine → metric) geometry for COLMAP data\n"
    "usage: stratview <command> [options]   (stratview <command> --help)\n"
    "commands:\n"
    "  upgrade      projective → metric upgrade of a COLMAP model\n"
    "  reconstruct  uncalibrated SfM from a COLMAP database\n"
    "  analyze      stratified diagnostics of a model or a database\n"
    "  index        invariant index of planar or 3D point models: build | query | info\n"
    "               (build --shards N: a sharded index on a Dask cluster)\n"
    "  batch        reconstruct | upgrade: one task per database / model on a Dask cluster\n"
    "               (--database_paths DB… | --input_paths MODEL… --output_path DIR [--scheduler "
    "ADDR])\n";

const char* kIndexHelp =
    "stratview index build --models FILE[,FILE…]|DIR | --model_path MODEL[,MODEL…] --output INDEX\n"
    "                      [--kind plane|space] [--level projective|affine|similarity]\n"
    "                      [--sigma PX] [--structure kdtree|hash] [--neighbours N] [--group 5|6]\n"
    "                      [--local_affine 1|0] (projective: affine codes of the groups)\n"
    "                      [--max_corners N] [--image_features "
    "all|corners,segments,ellipses,regions]\n"
    "stratview index query --index INDEX --points FILE | --image IMG | --model_path MODEL [--top_k "
    "K]\n"
    "                      [--accept_log_lr T] [--max_corners N] [--image_features …]\n"
    "stratview index info  --index INDEX\n"
    "With --shards N, build writes N shard files and index.json to the folder --output, one task\n"
    "per shard on a Dask cluster (--scheduler ADDR, else a local one); query --index FOLDER then\n"
    "asks every shard (both run the Python package: python -m stratview.distributed).\n"
    "Point files: one 'x y' (plane) or 'x y z' (space) per line ('#' comments); a model is named\n"
    "after its file (stem). Image files (png, jpg, tif, bmp, pgm, ppm) give plane models and\n"
    "queries from their features: Shi–Tomasi corners (sub-pixel; --max_corners, default 300),\n"
    "crossings of LSD line segments and ellipse centres (affine/similarity levels), merged within\n"
    "3 px (--image_features all | a comma list of corners, segments, ellipses, regions — MSER\n"
    "centres, the repeatable choice for real photographs). A directory\n"
    "means every *.txt and image in it. --model_path: COLMAP sparse models\n"
    "(cameras/images/points3D .bin or .txt, read-only): for build, their 3D points are space\n"
    "models (named after the directory); for query, the model — points, cameras and undistorted\n"
    "observations — is the query of a space index. query prints rank, name, score (log likelihood\n"
    "ratio), accepted, inliers/points and the transform (plane: 3×3 model → query; space: the\n"
    "3×4 camera projecting the model into the query's first image); exit 0 if a model is\n"
    "accepted, 3 if none is, 1 on errors, 2 on usage errors.\n";

// Rows of `dims` numbers (2 or 3), one point per line.
std::vector<Eigen::Vector3d> ReadPointRows(const std::string& path, int dims) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("cannot open point file " + path);
  std::vector<Eigen::Vector3d> pts;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    const size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream ss(line);
    Eigen::Vector3d x = Eigen::Vector3d::Zero();
    std::string extra;
    bool ok = true;
    for (int k = 0; k < dims; ++k) ok = ok && static_cast<bool>(ss >> x(k)) && std::isfinite(x(k));
    if (!ok || (ss >> extra))
      throw std::invalid_argument(path + ":" + std::to_string(n) +
                                  (dims == 2 ? ": expected 'x y'" : ": expected 'x y z'"));
    pts.push_back(x);
  }
  return pts;
}

Vector2dList ReadPointFile(const std::string& path) {
  Vector2dList out;
  for (const auto& p : ReadPointRows(path, 2)) out.push_back(p.head<2>());
  return out;
}

bool IsImageFile(const std::string& path) {
#ifdef STRATVIEW_CLI_VISION
  return vision::IsImagePath(path);
#else
  (void)path;
  return false;
#endif
}

// Plane points of a point file or, for an image, its features at the index level: corners,
// segment crossings and ellipse centres, or the subset `features` ("all" or a comma list).
Vector2dList ReadPlanePoints(const std::string& path, int max_corners, Stratum level,
                             const std::string& features) {
#ifdef STRATVIEW_CLI_VISION
  if (vision::IsImagePath(path)) {
    vision::ImageFeatureOptions o;
    o.corner.max_corners = max_corners;
    if (features != "all") {
      o.corners = o.segments = o.ellipses = false;
      std::stringstream ss(features);
      std::string item;
      while (std::getline(ss, item, ',')) {
        if (item == "corners")
          o.corners = true;
        else if (item == "segments")
          o.segments = true;
        else if (item == "ellipses")
          o.ellipses = true;
        else if (item == "regions")
          o.regions = true;
        else
          throw UsageError(
              "--image_features is 'all' or a comma list of corners, segments, ellipses, regions; "
              "got '" +
              features + "'");
      }
    }
    return vision::ImageFeaturePoints(path, level, o);
  }
#else
  (void)max_corners;
  (void)level;
  (void)features;
#endif
  return ReadPointFile(path);
}

std::vector<std::string> SplitList(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(item);
  return out;
}

int Index(int argc, char** argv) {
  if (argc < 3 || std::string(argv[2]) == "--help" || std::string(argv[2]) == "-h")
    return std::cout << kIndexHelp, argc < 3 ? 2 : 0;
  const std::string sub = argv[2];
  if (sub == "build") {
    const Flags f = Parse(argc, argv, 3,
                          {"models", "model_path", "output", "kind", "level", "sigma", "structure",
                           "neighbours", "group", "local_affine", "max_corners", "image_features"});
    if (f.help) return std::cout << kIndexHelp, 0;
    IndexOptions o;
    const bool colmap_models = f.values.count("model_path") > 0;
    if (colmap_models == (f.values.count("models") > 0))
      throw UsageError("give exactly one of --models and --model_path");
    o.kind = IndexKindFromName(Get(f, "kind", colmap_models ? "space" : "plane"));
    if (colmap_models && o.kind != IndexKind::space)
      throw UsageError("--model_path models are 3D: --kind space");
    o.level = StratumFromName(Get(f, "level", "projective"));
    o.sigma = std::stod(Get(f, "sigma", "1.0"));
    o.structure = IndexStructureFromName(Get(f, "structure", "kdtree"));
    o.neighbours = std::stoi(Get(f, "neighbours", "0"));
    o.group = std::stoi(Get(f, "group", "0"));
    const std::string local_affine = Get(f, "local_affine", o.local_affine ? "1" : "0");
    if (local_affine != "0" && local_affine != "1") throw UsageError("--local_affine is 1 or 0");
    o.local_affine = local_affine == "1";
    const std::string out = Require(f, "output");
    InvariantIndex index(o);
    size_t n_models = 0;
    if (colmap_models) {
      for (const auto& dir : SplitList(Require(f, "model_path"))) {
        const colmap::Model model = colmap::ReadModel(dir);
        Vector3dList pts;
        for (const auto& p : model.points3D) pts.push_back(p.xyz);
        std::filesystem::path name = std::filesystem::path(dir).lexically_normal();
        if (name.filename().empty()) name = name.parent_path();  // "dir/"
        index.AddModel(name.filename().string(), pts);
        ++n_models;
      }
    } else {
      const std::string models = Require(f, "models");
      std::vector<std::string> files;
      if (std::filesystem::is_directory(models)) {
        for (const auto& e : std::filesystem::directory_iterator(models))
          if (e.path().extension() == ".txt" ||
              (o.kind == IndexKind::plane && IsImageFile(e.path().string())))
            files.push_back(e.path().string());
        std::sort(files.begin(), files.end());
      } else {
        files = SplitList(models);
      }
      if (files.empty()) throw UsageError("--models names no point file");
      for (const auto& file : files) {
        const std::string name = std::filesystem::path(file).stem().string();
        if (o.kind == IndexKind::plane) {
          index.AddModel(name, ReadPlanePoints(file, std::stoi(Get(f, "max_corners", "300")),
                                               o.level, Get(f, "image_features", "all")));
        } else {
          const auto rows = ReadPointRows(file, 3);
          index.AddModel(name, Vector3dList(rows.begin(), rows.end()));
        }
        ++n_models;
      }
    }
    Progress("building the index of " + std::to_string(n_models) + " models");
    index.Build();
    index.Save(out);
    std::cout << "index: " << index.num_models() << " models, " << index.num_codes() << " codes, "
              << IndexKindName(o.kind) << ", level " << StratumName(o.level) << ", "
              << IndexStructureName(o.structure) << " → " << out << "\n";
    return 0;
  }
  if (sub == "query") {
    const Flags f = Parse(argc, argv, 3,
                          {"index", "points", "image", "model_path", "top_k", "accept_log_lr",
                           "max_corners", "image_features"});
    if (f.help) return std::cout << kIndexHelp, 0;
    const InvariantIndex index = InvariantIndex::Load(Require(f, "index"));
    QueryOptions o;
    if (f.values.count("top_k")) o.top_k = std::stoi(Get(f, "top_k"));
    if (f.values.count("accept_log_lr")) o.accept_log_lr = std::stod(Get(f, "accept_log_lr"));
    const bool space = index.options().kind == IndexKind::space;
    QueryResult r;
    if (space) {
      if (!f.values.count("model_path"))
        throw UsageError("a space index is queried with --model_path MODEL");
      r = index.Query(colmap::SpaceQueryFromModel(colmap::ReadModel(Require(f, "model_path"))), o);
    } else {
      if (f.values.count("points") + f.values.count("image") != 1)
        throw UsageError("a plane index is queried with --points FILE or --image IMG");
      if (f.values.count("image")) {
#ifdef STRATVIEW_CLI_VISION
        if (!vision::IsImagePath(Require(f, "image")))
          throw UsageError("--image needs an image file (png, jpg, tif, bmp, pgm, ppm)");
        r = index.Query(
            ReadPlanePoints(Require(f, "image"), std::stoi(Get(f, "max_corners", "300")),
                            index.options().level, Get(f, "image_features", "all")),
            o);
#else
        throw std::invalid_argument(
            "this stratview was built without stratview::vision (OpenCV): --image is unavailable");
#endif
      } else {
        r = index.Query(ReadPointFile(Require(f, "points")), o);
      }
    }
    std::cout << "query: " << r.status << ", " << r.query_codes << " codes, " << r.candidates
              << " candidates\n";
    bool any = false;
    for (size_t i = 0; i < r.matches.size(); ++i) {
      const auto& m = r.matches[i];
      any = any || m.accepted;
      std::cout << i + 1 << " " << m.name << " score " << m.score
                << (m.accepted ? " accepted" : " rejected") << " inliers " << m.inliers << "/"
                << m.model_points;
      if (space) {
        const Matrix3x4d P = m.camera / m.camera.norm();
        std::cout << " P [" << P.row(0) << "; " << P.row(1) << "; " << P.row(2) << "]\n";
      } else {
        const Eigen::Matrix3d T = m.transform / m.transform(2, 2);
        std::cout << " T [" << T.row(0) << "; " << T.row(1) << "; " << T.row(2) << "]\n";
      }
    }
    return any ? 0 : 3;
  }
  if (sub == "info") {
    const Flags f = Parse(argc, argv, 3, {"index"});
    if (f.help) return std::cout << kIndexHelp, 0;
    const InvariantIndex index = InvariantIndex::Load(Require(f, "index"));
    std::cout << "kind " << IndexKindName(index.options().kind) << ", level "
              << StratumName(index.options().level) << ", structure "
              << IndexStructureName(index.options().structure) << ", sigma "
              << index.options().sigma << " px, groups of " << index.options().group
              << " points, neighbours " << index.options().neighbours
              << (index.options().local_affine ? ", local affine codes" : "") << "\n"
              << index.num_models() << " models, " << index.num_codes() << " codes, "
              << index.memory_bytes() / 1e6 << " MB in memory\n";
    for (const auto& n : index.model_names()) std::cout << "  " << n << "\n";
    return 0;
  }
  throw UsageError("index subcommand must be build, query or info, got '" + sub + "'");
}

int Upgrade(const Flags& f) {
  if (f.help) return std::cout << kUpgradeHelp, 0;
  const std::string in = Require(f, "input_path"), out = Require(f, "output_path");
  const std::string assume = Assume(f), type = Get(f, "output_type", "BIN");
  Progress("reading " + in);
  const Model m = ReadModel(in);
  Progress(std::to_string(m.images.size()) + " images, " + std::to_string(m.points3D.size()) +
           " points; importing as projective, self-calibration ladder");
  UpgradeOptions o;
  o.intrinsics = assume;
  o.camera_model = CameraModelFromName(Get(f, "camera_model", "SIMPLE_RADIAL"));
  o.seed = std::stoull(Get(f, "seed", "0"));
  o.ladder.distortion_rung = std::stoi(Get(f, "distortion_rung", "1")) != 0;
  const UpgradeResult u = UpgradeModel(m, o);
  const SelfCalibrationResult& r = u.ladder;
  PrintSummary(r);
  if (!r.HasMetricModel()) {
    std::cerr << "stratview upgrade: " << r.status << ": " << r.reason << "\n";
    return 1;
  }
  Write(u.model, out, type);
  Progress("wrote " + out);
  return 0;
}

// The projective reconstruction of a failed ladder: cameras.txt (image name, P row-major) and
// points.txt (homogeneous points of the triangulated tracks).
void WriteProjective(const Database& db, const ReconstructResult& r, const std::string& dir) {
  std::filesystem::create_directories(dir);
  std::ofstream cams(dir + "/cameras.txt"), pts(dir + "/points.txt");
  if (!cams || !pts) throw std::runtime_error("cannot write " + dir);
  cams.precision(17);
  pts.precision(17);
  cams << "# NAME P00 P01 P02 P03 P10 … P23 (x ∼ P X, pixels; a projective reconstruction)\n";
  for (size_t v = 0; v < r.image_ids.size(); ++v) {
    if (!r.projective.registered[v]) continue;
    std::string name = std::to_string(r.image_ids[v]);
    for (const auto& im : db.images)
      if (im.image_id == r.image_ids[v]) name = im.name;
    cams << name;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 4; ++b) cams << " " << r.projective.cameras[v](a, b);
    cams << "\n";
  }
  pts << "# X Y Z W (homogeneous, the frame of cameras.txt)\n";
  for (size_t p = 0; p < r.projective.points.size(); ++p)
    if (r.projective.triangulated[p])
      pts << r.projective.points[p](0) << " " << r.projective.points[p](1) << " "
          << r.projective.points[p](2) << " " << r.projective.points[p](3) << "\n";
}

int Reconstruct(const Flags& f) {
  if (f.help) return std::cout << kReconstructHelp, 0;
  const std::string db_path = Require(f, "database_path"), out = Require(f, "output_path");
  ReconstructOptions o;
  o.intrinsics = Assume(f);
  o.min_inliers = std::stoi(Get(f, "min_inliers", "15"));
  o.outlier_threshold = std::stod(Get(f, "max_reprojection_error", "2"));
  o.metric_after_views = std::stoi(Get(f, "metric_after_views", "-1"));
  o.calibrated_fallback = std::stoi(Get(f, "calibrated_fallback", "1")) != 0;
  o.ladder_min_track_views = std::stoi(Get(f, "ladder_min_track_views", "3"));
  o.ladder.distortion_rung = std::stoi(Get(f, "distortion_rung", "1")) != 0;
  o.camera_model = CameraModelFromName(Get(f, "camera_model", "SIMPLE_RADIAL"));
  o.Check();  // a bad flag is reported before the database is read
  const std::string type = Get(f, "output_type", "BIN");
  // Stage lines; the projective stage reports views registered / total, at most ~20 lines.
  o.progress = [last = -1](const std::string& stage, int done, int total) mutable {
    if (total <= 0) return Progress(stage);
    const int step = std::max(1, total / 20);
    if (stage == "projective" && done / step == last && done != total) return;
    last = done / step;
    Progress(stage + ": " + std::to_string(done) + " / " + std::to_string(total) + " views");
  };
  Progress("reading " + db_path + " (read-only)");
  const Database db = ReadDatabase(db_path);
  Progress(std::to_string(db.images.size()) + " images, " +
           std::to_string(db.two_view_geometries.size()) + " two-view geometries (schema " +
           db.schema + "); reconstructing");
  const ReconstructResult r = ReconstructFromDatabase(db, o);
  Progress(std::to_string(r.num_tracks) + " tracks (" + std::to_string(r.track_statistics.refused) +
           " merges refused: two keypoints of one image), " + std::to_string(r.num_observations) +
           " observations; projective RMS " + std::to_string(r.projective.rms) + " px");
  PrintSummary(r.ladder);
  if (r.status != "ok" && r.status != "near-critical") {
    std::cerr << "stratview reconstruct: " << r.status << ": " << r.ladder.reason << "\n";
    if (!r.projective.cameras.empty()) {
      WriteProjective(db, r, out + "/projective");
      std::cerr
          << "stratview reconstruct: no metric model; the projective reconstruction was written to "
          << out << "/projective (exit status 3)\n";
    }
    return 3;
  }
  Write(r.model, out, type);
  Progress("wrote " + out + " (" + std::to_string(r.model.images.size()) + " images, " +
           std::to_string(r.model.points3D.size()) + " points)");
  return 0;
}

void PrintModuli(const Matrix34dList& P) {
  std::cout
      << "\nconstant-intrinsics test per pair (eigenvalue moduli of H∞ij, det-normalised; equal "
         "intrinsics ⇒ all 1):\n| pair | moduli | equal? |\n|---|---|---|\n";
  for (size_t i = 0; i < P.size(); ++i)
    for (size_t j = i + 1; j < P.size(); ++j) {
      const Eigen::Matrix3d H = P[j].leftCols<3>() * P[i].leftCols<3>().inverse();
      const Eigen::Vector3d m = InfinityHomographyModuli(H);
      std::cout << "| " << i << "–" << j << " | " << m.transpose() << " | "
                << (ModuliSuggestEqualIntrinsics(H, 1e-2) ? "yes" : "no") << " |\n";
    }
}

int Analyze(const Flags& f) {
  if (f.help) return std::cout << kAnalyzeHelp, 0;
  const std::string in = Get(f, "input_path"), db_path = Get(f, "database_path");
  if (in.empty() == db_path.empty())
    throw UsageError("give exactly one of --input_path and --database_path");
  if (!in.empty()) {
    Progress("reading " + in);
    const Model m = ReadModel(in);
    const ProjectiveImport metric = ImportProjective(m);  // the model's own (metric) frame
    PrintModuli(metric.cameras);
    const ProjectiveImport imp = ImportProjective(m, RandomSpaceHomography(0));
    SelfCalibrationOptions o;
    o.intrinsics = Assume(f);
    o.calibration.square_pixels = o.bundle.square_pixels = true;
    Progress("self-calibration ladder (the model's frame discarded)");
    PrintSummary(SelfCalibrate(imp.cameras, imp.points, imp.observations, o));
    return 0;
  }
  Progress("reading " + db_path + " (read-only)");
  const Database db = ReadDatabase(db_path);
  ReconstructOptions o;
  o.intrinsics = Assume(f);
  const ReconstructResult r = ReconstructFromDatabase(db, o);
  std::cout << "database: schema " << db.schema << ", " << db.images.size() << " images, "
            << r.num_pairs << " usable verified pairs, " << r.num_tracks
            << " tracks; projective reconstruction: " << r.projective.status << ", RMS "
            << r.projective.rms << " px\n";
  if (!r.ladder.cameras.empty()) PrintModuli(r.ladder.cameras);
  PrintSummary(r.ladder);
  return 0;
}

// `batch`, `index build --shards` and `index query` of a shard folder run on Dask, in Python:
// the interpreter of $STRATVIEW_PYTHON, else the python3 beside this executable (a virtualenv's
// bin/, where `pip install .` puts it), else python3 on PATH.
bool RunsInPython(int argc, char** argv) {
  const std::string cmd = argv[1];
  if (cmd == "batch") return true;
  if (cmd != "index" || argc < 3) return false;
  const std::string sub = argv[2];
  for (int i = 3; i < argc; ++i) {
    const std::string a = argv[i];
    if (sub == "build" && (a == "--shards" || a.rfind("--shards=", 0) == 0)) return true;
    if (sub == "query" && (a == "--index" || a.rfind("--index=", 0) == 0)) {
      const std::string v = a == "--index" ? (i + 1 < argc ? argv[i + 1] : "") : a.substr(8);
      return std::filesystem::is_directory(v) &&
             std::filesystem::exists(std::filesystem::path(v) / "index.json");
    }
  }
  return false;
}

int RunPython(int argc, char** argv) {
  std::string python = "python3";
  if (const char* env = std::getenv("STRATVIEW_PYTHON"); env && *env) {
    python = env;
  } else {
    std::error_code ec;
    const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (!ec && std::filesystem::exists(self.parent_path() / "python3"))
      python = (self.parent_path() / "python3").string();
  }
  std::vector<std::string> args = {python, "-m", "stratview.distributed"};
  for (int i = 1; i < argc; ++i) args.push_back(argv[i]);
  std::vector<char*> cargs;
  for (auto& a : args) cargs.push_back(a.data());
  cargs.push_back(nullptr);
  std::cout.flush();
  execvp(cargs[0], cargs.data());
  std::cerr << "stratview " << argv[1] << ": cannot run " << python << " (" << std::strerror(errno)
            << "); it needs Python with the stratview package and dask[distributed] — set "
               "STRATVIEW_PYTHON\n";
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h" ||
      std::string(argv[1]) == "help") {
    std::cout << kMainHelp;
    return argc < 2 ? 2 : 0;
  }
  const std::string cmd = argv[1];
  if (RunsInPython(argc, argv)) return RunPython(argc, argv);
  try {
    if (cmd == "upgrade")
      return Upgrade(Parse(argc, argv, 2,
                           {"input_path", "output_path", "assume", "output_type", "seed",
                            "camera_model", "distortion_rung"}));
    if (cmd == "reconstruct")
      return Reconstruct(
          Parse(argc, argv, 2,
                {"database_path", "output_path", "assume", "output_type", "min_inliers",
                 "max_reprojection_error", "camera_model", "metric_after_views",
                 "calibrated_fallback", "ladder_min_track_views", "distortion_rung"}));
    if (cmd == "analyze")
      return Analyze(Parse(argc, argv, 2, {"input_path", "database_path", "assume"}));
    if (cmd == "index") return Index(argc, argv);
    std::cerr << "stratview: unknown command '" << cmd << "'\n" << kMainHelp;
    return 2;
  } catch (const UsageError& e) {
    std::cerr << "stratview " << cmd << ": " << e.what() << "\n(see stratview " << cmd
              << " --help)\n";
    return 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << "stratview " << cmd << ": error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "stratview " << cmd << ": error: " << e.what() << "\n";
    return 1;
  }
}
