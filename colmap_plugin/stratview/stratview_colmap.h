/*
 * stratview C API, COLMAP plugin (C99): uncalibrated reconstruction from a COLMAP database.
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
} sv_reconstruct_options;

SV_API void sv_reconstruct_options_init(sv_reconstruct_options *options);

/* Uncalibrated SfM from the COLMAP database at database_path (opened read-only, never modified):
 * projective reconstruction, self-calibration ladder, metric bundle adjustment; the metric model
 * is written to the directory output_path (created if needed). options: NULL = defaults.
 * SV_OK: a metric model was written (status ok or near-critical); SV_ERROR_DEGENERATE: no camera
 * model fits the data (nothing written; the message says why); SV_ERROR_IO: the database cannot
 * be read or the model not written. */
SV_API int sv_colmap_reconstruct(sv_context *ctx, const char *database_path, const char *output_path,
                          const sv_reconstruct_options *options);

#ifdef __cplusplus
}
#endif

#endif /* STRATVIEW_STRATVIEW_COLMAP_H_ */
