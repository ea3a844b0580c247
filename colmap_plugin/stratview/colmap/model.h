// COLMAP sparse models (cameras, images, points3D and, for COLMAP ≥ 3.12 / 4.x, rigs and frames)
// in COLMAP's binary (little-endian) and text formats — our own reader and writer, no COLMAP
// library. Records are kept in file order, so a binary model read and written back is
// byte-identical; text is value-identical (17 significant digits).
//
// Conventions (COLMAP's): an image's pose is cam_from_world, x_cam = R(q) x_world + t with the
// unit quaternion q = (qw, qx, qy, qz); pixel coordinates have the centre of the top-left pixel
// at (0.5, 0.5); point3D_id = 2⁶⁴ − 1 (−1 in text) marks an unmatched keypoint.
// Every reader checks every length against the bytes that remain: truncated or corrupted files
// raise std::invalid_argument naming the file and the offset, never read out of bounds.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace stratview::colmap {

inline constexpr std::uint64_t kInvalidPoint3DId = ~std::uint64_t{0};

// COLMAP camera model ids (sensor/models.h) and their parameter counts.
enum class CameraModelId : int {
  kSimplePinhole = 0,
  kPinhole = 1,
  kSimpleRadial = 2,
  kRadial = 3,
  kOpenCV = 4,
  kOpenCVFisheye = 5,
  kFullOpenCV = 6,
  kFOV = 7,
  kSimpleRadialFisheye = 8,
  kRadialFisheye = 9,
  kThinPrismFisheye = 10,
  kRadTanThinPrismFisheye = 11,
  kSimpleDivision = 12,
  kDivision = 13,
  kSimpleFisheye = 14,
  kFisheye = 15,
  kEUCM = 16,
  kEquirectangular = 17,
};
// −1 for an unknown id / name.
int CameraModelNumParams(int model_id);
std::string CameraModelName(int model_id);
int CameraModelIdFromName(const std::string& name);

struct Camera {
  std::uint32_t camera_id = 0;
  int model_id = 0;
  std::uint64_t width = 0, height = 0;
  std::vector<double> params;
  // Ideal pinhole intrinsics A = [fx 0 cx; 0 fy cy; 0 0 1] of the model (its focal lengths and
  // principal point, COLMAP's pixel convention). Throws for models without a pinhole core.
  Eigen::Matrix3d PinholeIntrinsics() const;
  // Distorted pixel → ideal (undistorted) pinhole pixel of PinholeIntrinsics(), by inverting the
  // model's distortion (Newton). Throws for unsupported models or no convergence.
  Eigen::Vector2d Undistort(const Eigen::Vector2d& pixel) const;
  // Ideal pinhole pixel → distorted pixel (the model's projection).
  Eigen::Vector2d Distort(const Eigen::Vector2d& ideal_pixel) const;
};

struct Point2D {
  Eigen::Vector2d xy = Eigen::Vector2d::Zero();
  std::uint64_t point3D_id = kInvalidPoint3DId;
};

struct Image {
  std::uint32_t image_id = 0;
  Eigen::Vector4d qvec = Eigen::Vector4d(1, 0, 0, 0);  // (qw, qx, qy, qz), cam_from_world
  Eigen::Vector3d tvec = Eigen::Vector3d::Zero();
  std::uint32_t camera_id = 0;
  std::string name;
  std::vector<Point2D> points2D;
  Eigen::Matrix3d Rotation() const;  // R(q), normalised q
};

struct TrackElement {
  std::uint32_t image_id = 0;
  std::uint32_t point2D_idx = 0;
};

struct Point3D {
  std::uint64_t point3D_id = 0;
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero();
  std::uint8_t rgb[3] = {0, 0, 0};
  double error = 0.0;
  std::vector<TrackElement> track;
};

struct SensorId {
  std::int32_t type = 0;  // 0 = CAMERA, 1 = IMU
  std::uint32_t id = 0;
};

struct RigSensor {
  SensorId sensor;
  bool has_pose = false;
  Eigen::Vector4d qvec = Eigen::Vector4d(1, 0, 0, 0);  // sensor_from_rig
  Eigen::Vector3d tvec = Eigen::Vector3d::Zero();
};

struct Rig {
  std::uint32_t rig_id = 0;
  SensorId ref_sensor;
  std::vector<RigSensor> sensors;  // the non-reference sensors
};

struct FrameData {
  SensorId sensor;
  std::uint64_t data_id = 0;
};

struct Frame {
  std::uint32_t frame_id = 0;
  std::uint32_t rig_id = 0;
  Eigen::Vector4d qvec = Eigen::Vector4d(1, 0, 0, 0);  // rig_from_world
  Eigen::Vector3d tvec = Eigen::Vector3d::Zero();
  std::vector<FrameData> data;
};

struct Model {
  std::vector<Camera> cameras;  // file order
  std::vector<Image> images;
  std::vector<Point3D> points3D;
  std::vector<Rig> rigs;  // empty for COLMAP ≤ 3.11 models
  std::vector<Frame> frames;
  bool has_rigs_and_frames = false;

  const Camera& CameraById(std::uint32_t id) const;  // throws if absent
  const Image& ImageById(std::uint32_t id) const;
  // Consistency: every image's camera exists, every track element points at an existing image
  // and keypoint whose point3D_id is this point. Throws std::invalid_argument describing the
  // first problem.
  void Validate() const;
};

// Reads <dir>/{cameras,images,points3D}.bin or .txt (binary preferred when both exist), plus
// rigs/frames when present. Throws for a missing directory/file or malformed content.
Model ReadModel(const std::string& dir);
Model ReadModelBinary(const std::string& dir);
Model ReadModelText(const std::string& dir);
// Writes the model (creating dir); rigs/frames only if has_rigs_and_frames.
void WriteModelBinary(const Model& model, const std::string& dir);
void WriteModelText(const Model& model, const std::string& dir);

// Parsers of single files from memory (for tests and fuzzing).
std::vector<Camera> ParseCamerasBinary(const std::string& bytes,
                                       const std::string& name = "cameras.bin");
std::vector<Image> ParseImagesBinary(const std::string& bytes,
                                     const std::string& name = "images.bin");
std::vector<Point3D> ParsePoints3DBinary(const std::string& bytes,
                                         const std::string& name = "points3D.bin");
std::vector<Rig> ParseRigsBinary(const std::string& bytes, const std::string& name = "rigs.bin");
std::vector<Frame> ParseFramesBinary(const std::string& bytes,
                                     const std::string& name = "frames.bin");

}  // namespace stratview::colmap
