/*
 * stratview C API (C99): stratified multi-view geometry for programs and languages that speak C.
 *
 * Conventions (docs/c_api.md):
 *   - Every entry point returns an int status: SV_OK (0) or a negative SV_ERROR_*; on error the
 *     context's last error message says why (sv_context_last_error). Nothing throws, nothing
 * aborts.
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

/* Strata (levels) of canonical forms and of the invariant index. */
#define SV_LEVEL_PROJECTIVE 0
#define SV_LEVEL_AFFINE 1
#define SV_LEVEL_EUCLIDEAN 2 /* the index calls it similarity (Euclidean up to scale) */

/* Invariant index kinds and look-up structures. */
#define SV_INDEX_PLANE 0
#define SV_INDEX_SPACE 1
#define SV_INDEX_KDTREE 0
#define SV_INDEX_HASH 1

typedef struct sv_context sv_context;
typedef struct sv_upgrade_result sv_upgrade_result;
typedef struct sv_index sv_index;
typedef struct sv_query_result sv_query_result;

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
SV_API int sv_fundamental_from_projections(sv_context *ctx, const double P1[12],
                                           const double P2[12], double F[9]);

/* The three projective invariants of six points in space (X: 6 × 3 row-major, Euclidean), eq. 24:
 * I(1;2,3|4;5,6), I(2;1,3|5;4,6), I(3;1,2|6;4,5) — the default form of Python's
 * six_point_invariants. SV_ERROR_DEGENERATE when four of the points are coplanar. */
SV_API int sv_six_point_invariants(sv_context *ctx, const double X[18], double invariants[3]);

/* The pose of a calibrated camera — intrinsics K (3×3 row-major, upper triangular, K[8] = 1) and
 * lens distortion (k1, k2, p1, p2; NULL: none) — from n ≥ 4 points X (n × 3 row-major) and their
 * pixels x (n × 2): RANSAC over P3P with inlier threshold max_error pixels (≤ 0: 2), then least
 * squares on the inliers (Python's estimate_absolute_pose). Outputs R (3×3 row-major, world →
 * camera) and t with x ∼ K distort(π(R X + t)); inlier (n flags, may be NULL) and num_inliers
 * (may be NULL). SV_ERROR_DEGENERATE when no pose has four inliers. */
SV_API int sv_absolute_pose(sv_context *ctx, const double K[9], const double distortion[4],
                            size_t n, const double *X, const double *x, double max_error,
                            double R[9], double t[3], unsigned char *inlier, size_t *num_inliers);

typedef struct sv_upgrade_options {
  size_t struct_size;          /* set by sv_upgrade_options_init */
  int intrinsics;              /* SV_INTRINSICS_* (default constant) */
  int camera_model;            /* SV_CAMERA_* of the metric stage (default PINHOLE) */
  int projective_refine;       /* projective bundle adjustment first (default 1) */
  int metric_refine;           /* metric bundle adjustment last (default 1) */
  double max_metric_rms_ratio; /* metric RMS ≤ ratio · projective RMS + 1e-3 px (default 1.5) */
  /* The search's budget (C++ SelfCalibrationOptions, same names and defaults): random modulus
   * starts after the seeded ones once a start verified by metric BA gave a positive definite K
   * (0: none once a seeded one did); hypotheses adjusted to convergence after screening (2; 0: all
   * of them, unscreened); screening LM iterations (10) on at most screen_points_per_view tracks per
   * view (20). */
  int verified_modulus_starts;
  int hypotheses_refined;
  int screen_iterations;
  int screen_points_per_view;
  /* The modulus search (C++ PlaneAtInfinityOptions): random starts without observations or at
   * most (1000), and the spread of the H∞ eigenvalue moduli beyond which a minimum is a spurious
   * root of the modulus polynomial (2; 0: keep every minimum; else ≥ 1). Added after the fields
   * above: a struct_size that ends before them keeps their defaults. */
  int modulus_num_starts;
  double modulus_max_moduli_ratio;
  /* With observations and the dual quadric's plane: random modulus starts after which the search
   * gives up when none reached an admissible plane (64; 0: modulus_num_starts). Added last: a
   * struct_size ending before it keeps the default. */
  int modulus_give_up_starts;
  /* The ladder skips the principal-point-at-prior rung when its Gauss–Newton predicted cost
   * cannot pass the gate or win by BIC, and — with a calibration subset — does not adjust on the
   * subset a square-pixels or principal-point rung predicted to win (the adjustment on every
   * track fits it) (1; 0: fit every rung). Added last, like the field above. */
  int predict_rungs;
  /* The first trust region of the upgrade's adjustments (1e8: nearly Gauss–Newton steps from
   * their near-optimal starts; Ceres' default 1e4; > 0). Added last, like the fields above. */
  double trust_region_radius;
  /* The calibration subset: the self-calibration works on at most this many tracks per view (the
   * longest, spread over each view), the final adjustment on every track (-1: automatic — 200
   * from 500 views on, else every track; 0: every track). Added last, like the fields above. */
  int calibration_points_per_view;
  /* Camera models with distortion: the model the ladder chose is also fitted without its
   * distortion terms, and BIC keeps the distortion only when the data pay for it (1; 0: keep the
   * camera model's terms). Added last, like the fields above. */
  int distortion_rung;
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
/* Metric camera i (3×4, row-major; x ∼ A [R | t] X) and its intrinsics K (3×3, row-major, K[8] =
 * 1); either output may be NULL. */
SV_API int sv_upgrade_result_camera(const sv_upgrade_result *result, size_t i, double P[12],
                                    double K[9]);
/* Metric point j (Euclidean, 3 values); SV_ERROR_DEGENERATE for a point at infinity. */
SV_API int sv_upgrade_result_point(const sv_upgrade_result *result, size_t j, double X[3]);
/* RMS reprojection errors in pixels (−1 without observations). */
SV_API double sv_upgrade_result_metric_rms(const sv_upgrade_result *result);
SV_API double sv_upgrade_result_projective_rms(const sv_upgrade_result *result);
/* Relative 1σ of the focal length (Gauss–Newton at the metric optimum; −1: not computed, e.g.
 * without observations, on exact data or with a focal prior). */
SV_API double sv_upgrade_result_focal_uncertainty(const sv_upgrade_result *result);
/* 1σ of the first view's principal point (x, y) in pixels, Gauss–Newton like the focal 1σ;
 * sigma[k] = −1 when not computed, held by the chosen model or not determined. Statistical only:
 * on real photographs the model's omissions dominate. SV_ERROR_INVALID_ARGUMENT for NULL. */
SV_API int sv_upgrade_result_principal_point_uncertainty(const sv_upgrade_result *result,
                                                         double sigma[2]);
/* Why the status is not OK ("" when it is), and the stage report (Markdown); owned by result. */
SV_API const char *sv_upgrade_result_reason(const sv_upgrade_result *result);
SV_API const char *sv_upgrade_result_report(const sv_upgrade_result *result);
SV_API void sv_upgrade_result_destroy(sv_upgrade_result *result);

/* ---- Stratification (seed 000, Tables 2 and 4) ------------------------------------------- */

/* The canonical form of two cameras at a level: P1 = first · T, P2 = second · T exactly (scale
 * included). first, second: 3×4 row-major; T: 4×4 row-major; any output may be NULL.
 * Projective: first = [I | 0], second = [S | e2_N]; affine: second = [H∞ | e2_N] (H∞ = its first
 * three columns); Euclidean: first = A1 [I | 0], second = ρ A2 [R | t] (the cameras must then
 * be metric). SV_ERROR_DEGENERATE when the optical centres coincide or the decomposition does
 * not exist. */
SV_API int sv_canonical_two_view(sv_context *ctx, int level, const double P1[12],
                                 const double P2[12], double first[12], double second[12],
                                 double T[16]);

/* The canonical form of n ≥ 2 cameras (cameras: n × 12 row-major) at a level: cameras[i] =
 * canonical[i] · T exactly; canonical: n × 12 row-major (caller-allocated), T: 4×4; canonical
 * or T may be NULL. */
SV_API int sv_canonical_n_view(sv_context *ctx, int level, size_t n, const double *cameras,
                               double *canonical, double T[16]);

/* Hartley's quasi-affine test of a candidate plane at infinity (stratview/affine/chirality.h):
 * whether `plane` (4-vector) can be the plane at infinity of a frame in which every observed
 * point lies in front of its cameras. cameras: n_cameras × 12 row-major; points: n_points × 4
 * homogeneous (the projective frame's); observations: n_observations × 4 rows (camera, point,
 * x, y). Outputs (any may be NULL): the points counted (observed, without an inconsistent
 * observation), those beyond the plane, the centres beyond it; the plane passes when both
 * violation counts are 0. */
SV_API int sv_check_quasi_affine(sv_context *ctx, size_t n_cameras, const double *cameras,
                                 size_t n_points, const double *points, size_t n_observations,
                                 const double *observations, const double plane[4],
                                 int *points_counted, int *point_violations,
                                 int *camera_violations);

/* ---- Invariants with their first-order covariance (seed 001 §5) --------------------------- */

/* The two projective invariants of five coplanar points (x: 5 × 2 row-major, pixels), eq. 14,
 * as Python's five_point_invariants. SV_ERROR_DEGENERATE when three of the points are collinear. */
SV_API int sv_five_point_invariants(sv_context *ctx, const double x[10], double invariants[2]);

/* The same invariants with their covariance Σ = J Σ_x Jᵀ (first order, J by central differences):
 * input_covariance is 10 × 10 row-major over (x1, y1, x2, …), or NULL for independent isotropic
 * noise of standard deviation sigma (pixels, ≥ 0). covariance: 2 × 2 row-major (may be NULL). */
SV_API int sv_five_point_invariants_with_covariance(sv_context *ctx, const double x[10],
                                                    const double *input_covariance, double sigma,
                                                    double invariants[2], double covariance[4]);

/* sv_six_point_invariants with covariance: input_covariance 18 × 18 over (X1, Y1, Z1, X2, …) or
 * NULL for isotropic noise sigma; covariance 3 × 3 row-major (may be NULL). */
SV_API int sv_six_point_invariants_with_covariance(sv_context *ctx, const double X[18],
                                                   const double *input_covariance, double sigma,
                                                   double invariants[3], double covariance[9]);

/* ---- Transfer (seed 001 §7) ----------------------------------------------------------------- */

/* Epipolar transfer: the point of view 3 matching x1 (view 1) and x2 (view 2), pixels, from
 * F13 (x3ᵀ F13 x1 = 0) and F23 (x3ᵀ F23 x2 = 0), row-major. SV_ERROR_DEGENERATE when the two
 * epipolar lines in view 3 are nearly parallel (|sin| < 0.01: the trifocal plane). */
SV_API int sv_epipolar_transfer(sv_context *ctx, const double F13[9], const double F23[9],
                                const double x1[2], const double x2[2], double x3[2]);

/* Trifocal transfer from three cameras (3 × 4 row-major each): the image in view 3 of the point
 * seen at x1 and x2. SV_ERROR_DEGENERATE when x1, x2 are inconsistent or on the critical set. */
SV_API int sv_trifocal_transfer(sv_context *ctx, const double P1[12], const double P2[12],
                                const double P3[12], const double x1[2], const double x2[2],
                                double x3[2]);

/* ---- The invariant index (seed 001 §8) ------------------------------------------------------ */

typedef struct sv_index_options {
  size_t struct_size; /* set by sv_index_options_init */
  int kind;           /* SV_INDEX_PLANE (default) or SV_INDEX_SPACE */
  int level;          /* SV_LEVEL_* the queries may differ by (default projective) */
  double sigma;       /* expected noise of query image points, pixels (default 1) */
  int structure;      /* SV_INDEX_KDTREE (default) or SV_INDEX_HASH */
  int group; /* points per feature group (0: the level's default — 6 projective planes and space,
                else 5) */
  int neighbours;   /* grouping neighbourhood (0: default) */
  int local_affine; /* projective level: 1 (default) affine codes of the groups verified by
                       homographies (a perspective view is affine over a group's few pixels; space
                       queries coded in their first camera's inverse-depth frame), 0 the groups'
                       projective codes; ignored otherwise */
} sv_index_options;

SV_API void sv_index_options_init(sv_index_options *options);

/* A new, empty index (options NULL = defaults); destroy with sv_index_destroy. */
SV_API int sv_index_create(sv_context *ctx, const sv_index_options *options, sv_index **index);
/* Adds a model: points n × 2 (plane, n ≥ 5) or n × 3 (space, n ≥ 6), row-major; name copied. */
SV_API int sv_index_add_model(sv_context *ctx, sv_index *index, const char *name, size_t n,
                              const double *points);
/* Builds the look-up structure (after the last sv_index_add_model, before queries). */
SV_API int sv_index_build(sv_context *ctx, sv_index *index);
SV_API int sv_index_save(sv_context *ctx, const sv_index *index, const char *path);
/* A built index from a file written by sv_index_save (or Python's InvariantIndex.save). */
SV_API int sv_index_load(sv_context *ctx, const char *path, sv_index **index);
SV_API size_t sv_index_num_models(const sv_index *index);
SV_API size_t sv_index_num_codes(const sv_index *index);
SV_API void sv_index_destroy(sv_index *index);

typedef struct sv_query_options {
  size_t struct_size;      /* set by sv_query_options_init */
  int top_k;               /* matches returned (default 5) */
  double tolerance_sigmas; /* code tolerance in propagated σ's (default 3) */
  double accept_log_lr;    /* log likelihood ratio needed, plus log #hypotheses (default 10) */
  int max_models;          /* models verified, most voted first (0: max(4 top_k, 64)) */
  int max_votes_per_code;  /* default 200 */
  int max_hits_per_code;   /* default 2000 */
  double affine_deviation; /* local affine codes: a view's deviation from an affinity over a group,
                              as a fraction of its radius (default 0.02) */
} sv_query_options;

SV_API void sv_query_options_init(sv_query_options *options);

/* Query of a plane index: points n × 2 row-major (pixels). On SV_OK *result is a new handle
 * (sv_query_result_destroy), possibly with no match (sv_query_result_status says why). */
SV_API int sv_index_query(sv_context *ctx, const sv_index *index, size_t n, const double *points,
                          const sv_query_options *options, sv_query_result **result);
/* Query of a space index: a reconstruction in the frame of the index level — points n_points × 3
 * — with its cameras (n_cameras × 12) and observations (n_cameras × n_points × 2 row-major:
 * point j in camera c at [2 (c n_points + j)]; NaN where camera c does not see point j). */
SV_API int sv_index_query_space(sv_context *ctx, const sv_index *index, size_t n_points,
                                const double *points, size_t n_cameras, const double *cameras,
                                const double *observations, const sv_query_options *options,
                                sv_query_result **result);
SV_API size_t sv_query_result_num_matches(const sv_query_result *result);
/* Match i (0 = best): its model name (owned by result), score (log likelihood ratio), accepted
 * (0/1), inliers, and transform: plane — the 3×3 homography model → query in transform[0..8];
 * space — the 3×4 camera projecting the model into the query's first view in transform[0..11].
 * Any output may be NULL. */
SV_API int sv_query_result_match(const sv_query_result *result, size_t i, const char **name,
                                 double *score, int *accepted, int *inliers, double transform[12]);
/* "ok", or why nothing could be looked up; owned by result. */
SV_API const char *sv_query_result_status(const sv_query_result *result);
SV_API void sv_query_result_destroy(sv_query_result *result);

/* ---- Feature tracks from pairwise matches (projective/tracks.h: matches merged by decreasing
   support — the triangles they close —, a merge putting two features of one view in a track
   refused, the tracks of a refused supported match dropped). n_nodes features, node_view[i] ≥ 0
   the view of feature i; n_matches matches, matches[2k] and matches[2k + 1] features of two
   different views; tracks of at least min_length (≥ 2) features, at most one per view, each
   sorted, ordered by their first feature. A feature out of range, a negative view, a match within
   one view or min_length < 2: SV_ERROR_INVALID_ARGUMENT. */
typedef struct sv_tracks sv_tracks;
SV_API int sv_build_tracks(sv_context *ctx, size_t n_nodes, const int *node_view, size_t n_matches,
                           const int *matches, int min_length, sv_tracks **tracks);
SV_API size_t sv_tracks_count(const sv_tracks *tracks);
/* The number of features of track i (0 when i is out of range), and the features themselves
   (sv_tracks_length(tracks, i) entries). */
SV_API size_t sv_tracks_length(const sv_tracks *tracks, size_t i);
SV_API int sv_tracks_features(const sv_tracks *tracks, size_t i, int *features);
/* matches, supported, refused, ambiguous, ambiguous_features, tracks (TrackStatistics). */
SV_API int sv_tracks_statistics(const sv_tracks *tracks, int statistics[6]);
SV_API void sv_tracks_destroy(sv_tracks *tracks);

#ifdef __cplusplus
}
#endif

#endif /* STRATVIEW_STRATVIEW_H_ */
