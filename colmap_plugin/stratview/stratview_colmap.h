/*
 * stratview C API, COLMAP plugin (C99): uncalibrated reconstruction from a COLMAP database, the
 * upgrade of a COLMAP model, and COLMAP models and databases read (databases read-only).
 * Conventions as in <stratview/stratview.h> (status codes, contexts, ownership).
 */
#ifndef STRATVIEW_STRATVIEW_COLMAP_H_
#define STRATVIEW_STRATVIEW_COLMAP_H_

#include <stratview/stratview.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct sv_reconstruct_options {
  size_t struct_size; /* set by sv_reconstruct_options_init */
  int intrinsics;     /* SV_INTRINSICS_* (default constant) */
  int camera_model;   /* SV_CAMERA_* of the model written (default SIMPLE_RADIAL, as COLMAP) */
  int min_inliers;    /* verified pairs with fewer inlier matches are ignored (default 15) */
  int text_output;    /* 1: cameras.txt / images.txt / points3D.txt; 0: binary (default) */
  double max_reprojection_error; /* pixels, outlier gate of the projective stage (default 2) */
  int metric_after_views;  /* constant intrinsics, >= 2N images: metric once N views self-calibrate
                              (default -1: a third of the images, 5 to 100; 0: projective
                              throughout) */
  int calibrated_fallback; /* 1 (default): constant intrinsics, when self-calibration gives no
                              model, a calibrated start at the focal guess 1.2 max(w, h) (status
                              near-critical, the guess stated); 0: none */
  int ladder_min_track_views; /* the self-calibration ladder fits the tracks seen in at least this
                                 many views when they are plentiful, the others are placed by its
                                 metric cameras after (default 3; 2: every track) */
  int distortion_rung; /* 1 (default): the camera model the ladder chose is also fitted without
                          its lens distortion, BIC keeps the distortion only when the data pay
                          for it; 0: keep the camera model's distortion terms */
} sv_reconstruct_options;

SV_API void sv_reconstruct_options_init(sv_reconstruct_options *options);

/* Uncalibrated SfM from the COLMAP database at database_path (opened read-only, never modified):
 * projective reconstruction, self-calibration ladder, metric bundle adjustment; the metric model
 * is written to the directory output_path (created if needed). options: NULL = defaults.
 * SV_OK: a metric model was written (status ok or near-critical); SV_ERROR_DEGENERATE: no camera
 * model fits the data (nothing written; the message says why); SV_ERROR_IO: the database cannot
 * be read or the model not written. */
SV_API int sv_colmap_reconstruct(sv_context *ctx, const char *database_path,
                                 const char *output_path, const sv_reconstruct_options *options);

typedef struct sv_colmap_upgrade_options {
  size_t struct_size;      /* set by sv_colmap_upgrade_options_init */
  int intrinsics;          /* SV_INTRINSICS_* (default constant) */
  int camera_model;        /* SV_CAMERA_* of the model written (default SIMPLE_RADIAL) */
  unsigned long long seed; /* of the homography that discards the metric frame (default 0) */
  int text_output;         /* 1: text files; 0: binary (default) */
  int distortion_rung;     /* 1 (default): the camera model the ladder chose is also fitted
                              without its lens distortion, BIC keeps the distortion only when the
                              data pay for it; 0: keep the camera model's distortion terms */
} sv_colmap_upgrade_options;

SV_API void sv_colmap_upgrade_options_init(sv_colmap_upgrade_options *options);

/* `stratview upgrade`: the COLMAP model in input_path (read-only) with its metric frame discarded
 * (a random space homography), upgraded back by the self-calibration ladder; the metric model is
 * written to output_path. SV_OK: written; SV_ERROR_DEGENERATE: no camera model fits (nothing
 * written); SV_ERROR_IO: unreadable model or unwritable output. */
SV_API int sv_colmap_upgrade(sv_context *ctx, const char *input_path, const char *output_path,
                             const sv_colmap_upgrade_options *options);

/* ---- COLMAP models (cameras/images/points3D .bin or .txt; rigs and frames kept) ---------- */

typedef struct sv_colmap_model sv_colmap_model;

/* Reads the model folder at path (binary preferred); destroy with sv_colmap_model_destroy. */
SV_API int sv_colmap_model_read(sv_context *ctx, const char *path, sv_colmap_model **model);
/* Writes it to the folder path (created), binary (text = 0) or text (1). */
SV_API int sv_colmap_model_write(sv_context *ctx, const sv_colmap_model *model, const char *path,
                                 int text);
SV_API size_t sv_colmap_model_num_images(const sv_colmap_model *model);
SV_API size_t sv_colmap_model_num_points(const sv_colmap_model *model);
/* Image i (file order): its name (owned by model), its camera P = A [R | t] (3×4 row-major, the
 * pinhole core A of its camera, cam_from_world pose; x ∼ P X for undistorted pixels) and A (3×3).
 * Any output may be NULL; SV_ERROR_INVALID_ARGUMENT for a camera model without a pinhole core. */
SV_API int sv_colmap_model_image(const sv_colmap_model *model, size_t i, const char **name,
                                 double P[12], double K[9]);
/* 3D point j (file order) and the number of images that see it (either may be NULL). */
SV_API int sv_colmap_model_point(const sv_colmap_model *model, size_t j, double X[3],
                                 size_t *track_length);
SV_API void sv_colmap_model_destroy(sv_colmap_model *model);

/* ---- COLMAP databases (opened read-only, never modified) --------------------------------- */

typedef struct sv_colmap_database sv_colmap_database;

SV_API int sv_colmap_database_read(sv_context *ctx, const char *path,
                                   sv_colmap_database **database);
SV_API size_t sv_colmap_database_num_images(const sv_colmap_database *database);
SV_API size_t sv_colmap_database_num_two_view_geometries(const sv_colmap_database *database);
/* Image i (id order): its name (owned by database), image id and number of keypoints (outputs may
 * be NULL). */
SV_API int sv_colmap_database_image(const sv_colmap_database *database, size_t i, const char **name,
                                    unsigned int *image_id, size_t *num_keypoints);
SV_API void sv_colmap_database_destroy(sv_colmap_database *database);

#ifdef __cplusplus
}
#endif

#endif /* STRATVIEW_STRATVIEW_COLMAP_H_ */
