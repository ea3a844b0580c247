/*
 * stratview C API (C99): stratified multi-view geometry for programs and languages that speak C.
 *
 * Conventions (docs/c_api.md):
 *   - Every entry point returns an int status: SV_OK (0) or a negative SV_ERROR_*; on error the
 *     context's last error message says why (sv_context_last_error). Nothing throws, nothing aborts.
 *   - Matrices are row-major double arrays: a 3×4 camera P is P[0..3] = first row, …; a 3×3 F or K
 *     likewise. Point and observation lists are row-major n × k arrays (documented per function).
 *   - Ownership: the caller owns every array it passes and every handle it gets from a *_create or
 *     from a function returning a handle, and frees handles with the matching *_destroy
 *     (NULL is accepted there). Strings returned as const char* belong to the object they come from
 *     and live until it is destroyed or next used.
 *   - Thread safety: no global state; use one context per thread. Handles are not shared between
 *     threads while in use.
 *   - Options structs are filled with their defaults by an *_init function; fields are only added
 *     at the end, and their struct_size member tells the library which version the caller has.
 * Camera convention: x ∼ P X (pixels); fundamental matrices x2ᵀ F x1 = 0 (seed 001 §2, eq. 13).
 */
#ifndef STRATVIEW_STRATVIEW_H_
#define STRATVIEW_STRATVIEW_H_

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#if defined(__GNUC__) || defined(__clang__)
#define SV_API __attribute__((visibility("default")))
#else
#define SV_API
#endif

#define SV_VERSION_MAJOR 0
#define SV_VERSION_MINOR 1
#define SV_VERSION_PATCH 0
#define SV_VERSION_STRING "0.1.0"

/* Status codes. */
#define SV_OK 0
#define SV_ERROR_INVALID_ARGUMENT (-1) /* NULL pointer, NaN, wrong count or option value */
#define SV_ERROR_DEGENERATE (-2)       /* legal input whose geometry determines no answer */
#define SV_ERROR_IO (-3)               /* unreadable or unwritable file */
#define SV_ERROR_INTERNAL (-4)         /* a bug: please report the message */

/* Self-calibration outcome (sv_upgrade_result_status). */
#define SV_STATUS_OK 0            /* the general camera model fitted: metric cameras returned */
#define SV_STATUS_NEAR_CRITICAL 1 /* only a constrained model fitted, or the motion is nearly */
                                  /* critical: metric cameras returned, see the reason */
#define SV_STATUS_CRITICAL 2      /* a critical motion: the intrinsics are not determined */
#define SV_STATUS_FAILED 3        /* no camera model fits */

/* Intrinsics models and camera models (as COLMAP's names). */
#define SV_INTRINSICS_CONSTANT 0
#define SV_INTRINSICS_PER_IMAGE 1
#define SV_INTRINSICS_AUTO 2
#define SV_CAMERA_SIMPLE_PINHOLE 0
#define SV_CAMERA_PINHOLE 1
#define SV_CAMERA_SIMPLE_RADIAL 2
#define SV_CAMERA_RADIAL 3
#define SV_CAMERA_OPENCV 4

typedef struct sv_context sv_context;
typedef struct sv_upgrade_result sv_upgrade_result;

/* "0.1.0" (static storage). */
SV_API const char *sv_version(void);

/* A new context (NULL only when out of memory); destroy with sv_context_destroy. */
SV_API sv_context *sv_context_create(void);
SV_API void sv_context_destroy(sv_context *ctx);
/* The message of the last error on ctx ("" if none); owned by ctx. */
SV_API const char *sv_context_last_error(const sv_context *ctx);

/* F with x2ᵀ F x1 = 0 from two 3×4 cameras (row-major), with the scale of eq. 13,
 * F = [e2]ₓ P2 P1⁺ (as Python's fundamental_from_projections). SV_ERROR_DEGENERATE when the
 * optical centres coincide. */
SV_API int sv_fundamental_from_projections(sv_context *ctx, const double P1[12], const double P2[12],
                                           double F[9]);

/* The three projective invariants of six points in space (X: 6 × 3 row-major, Euclidean), eq. 24:
 * I(1;2,3|4;5,6), I(2;1,3|5;4,6), I(3;1,2|6;4,5) — the default form of Python's
 * six_point_invariants. SV_ERROR_DEGENERATE when four of the points are coplanar. */
SV_API int sv_six_point_invariants(sv_context *ctx, const double X[18], double invariants[3]);

typedef struct sv_upgrade_options {
  size_t struct_size;          /* set by sv_upgrade_options_init */
  int intrinsics;              /* SV_INTRINSICS_* (default constant) */
  int camera_model;            /* SV_CAMERA_* of the metric stage (default PINHOLE) */
  int projective_refine;       /* projective bundle adjustment first (default 1) */
  int metric_refine;           /* metric bundle adjustment last (default 1) */
  double max_metric_rms_ratio; /* metric RMS ≤ ratio · projective RMS + 1e-3 px (default 1.5) */
} sv_upgrade_options;

SV_API void sv_upgrade_options_init(sv_upgrade_options *options);

/* The stratified upgrade (self-calibration ladder) of a projective reconstruction:
 *   cameras: n_cameras × 12 (row-major 3×4 P_i); points: n_points × 3 (Euclidean coordinates in the
 *   projective frame; may be NULL when n_points = 0); observations: n_observations × 4 rows
 *   (camera index, point index, x, y pixels; may be NULL when 0). options: NULL = defaults.
 * On SV_OK *result is a new handle (destroy with sv_upgrade_result_destroy) whatever the
 * self-calibration status — read it with sv_upgrade_result_status. */
SV_API int sv_upgrade(sv_context *ctx, size_t n_cameras, const double *cameras, size_t n_points,
                      const double *points, size_t n_observations, const double *observations,
                      const sv_upgrade_options *options, sv_upgrade_result **result);

/* SV_STATUS_* (a negative SV_ERROR_INVALID_ARGUMENT for a NULL result). */
SV_API int sv_upgrade_result_status(const sv_upgrade_result *result);
/* Number of metric cameras (0 unless the status is OK or NEAR_CRITICAL). */
SV_API size_t sv_upgrade_result_num_cameras(const sv_upgrade_result *result);
/* Metric camera i (3×4, row-major; x ∼ A [R | t] X) and its intrinsics K (3×3, row-major, K[8] = 1);
 * either output may be NULL. */
SV_API int sv_upgrade_result_camera(const sv_upgrade_result *result, size_t i, double P[12], double K[9]);
/* Metric point j (Euclidean, 3 values); SV_ERROR_DEGENERATE for a point at infinity. */
SV_API int sv_upgrade_result_point(const sv_upgrade_result *result, size_t j, double X[3]);
/* RMS reprojection errors in pixels (−1 without observations). */
SV_API double sv_upgrade_result_metric_rms(const sv_upgrade_result *result);
SV_API double sv_upgrade_result_projective_rms(const sv_upgrade_result *result);
/* Why the status is not OK ("" when it is), and the stage report (Markdown); owned by result. */
SV_API const char *sv_upgrade_result_reason(const sv_upgrade_result *result);
SV_API const char *sv_upgrade_result_report(const sv_upgrade_result *result);
SV_API void sv_upgrade_result_destroy(sv_upgrade_result *result);

#ifdef __cplusplus
}
#endif

#endif /* STRATVIEW_STRATVIEW_H_ */
