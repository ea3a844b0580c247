/* The C API from C99 (-std=c99 -pedantic -Werror): every entry point, bad input included.
   Files go to the folder given as the first argument (ctest passes its binary folder), else to a
   fresh folder under /tmp (mkdtemp) — never into the current directory. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <stratview/stratview.h>
#include <stratview/stratview_colmap.h>
#include <string.h>

static int failures = 0;
#define CHECK(cond)                                                            \
  do {                                                                         \
    if (!(cond)) {                                                             \
      fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #cond); \
      ++failures;                                                              \
    }                                                                          \
  } while (0)

/* Deterministic uniform numbers in [-1, 1). */
static unsigned long long state = 88172645463325252ULL;
static double uniform(void) {
  state ^= state << 13;
  state ^= state >> 7;
  state ^= state << 17;
  return (double)(state >> 11) / 9007199254740992.0 * 2.0 - 1.0;
}

/* R from an axis-angle vector (Rodrigues), row-major. */
static void rotation(const double w[3], double R[9]) {
  const double th = sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
  const double k[3] = {w[0] / th, w[1] / th, w[2] / th};
  const double c = cos(th), s = sin(th), v = 1.0 - c;
  R[0] = c + k[0] * k[0] * v, R[1] = k[0] * k[1] * v - k[2] * s, R[2] = k[0] * k[2] * v + k[1] * s;
  R[3] = k[1] * k[0] * v + k[2] * s, R[4] = c + k[1] * k[1] * v, R[5] = k[1] * k[2] * v - k[0] * s;
  R[6] = k[2] * k[0] * v - k[1] * s, R[7] = k[2] * k[1] * v + k[0] * s, R[8] = c + k[2] * k[2] * v;
}

static void test_version_and_context(void) {
  sv_context *ctx = sv_context_create();
  CHECK(ctx != NULL);
  CHECK(strcmp(sv_version(), SV_VERSION_STRING) == 0);
  CHECK(strcmp(sv_context_last_error(ctx), "") == 0);
  sv_context_destroy(ctx);
  sv_context_destroy(NULL); /* accepted */
}

static void test_fundamental(void) {
  sv_context *ctx = sv_context_create();
  double P1[12], P2[12], F[9], X[4], x1[3], x2[3], Fx1[3], e;
  int i, r, c, trial;
  for (trial = 0; trial < 20; ++trial) {
    for (i = 0; i < 12; ++i) P1[i] = uniform(), P2[i] = uniform();
    CHECK(sv_fundamental_from_projections(ctx, P1, P2, F) == SV_OK);
    for (i = 0; i < 4; ++i) X[i] = uniform();
    for (r = 0; r < 3; ++r) {
      x1[r] = x2[r] = 0.0;
      for (c = 0; c < 4; ++c) x1[r] += P1[4 * r + c] * X[c], x2[r] += P2[4 * r + c] * X[c];
    }
    for (r = 0; r < 3; ++r) Fx1[r] = F[3 * r] * x1[0] + F[3 * r + 1] * x1[1] + F[3 * r + 2] * x1[2];
    e = x2[0] * Fx1[0] + x2[1] * Fx1[1] + x2[2] * Fx1[2]; /* x2ᵀ F x1 = 0 */
    CHECK(fabs(e) < 1e-9 * sqrt(x1[0] * x1[0] + x1[1] * x1[1] + x1[2] * x1[2]) *
                        sqrt(x2[0] * x2[0] + x2[1] * x2[1] + x2[2] * x2[2]));
  }
  CHECK(sv_fundamental_from_projections(ctx, P1, P1, F) == SV_ERROR_DEGENERATE); /* one centre */
  CHECK(sv_fundamental_from_projections(ctx, NULL, P2, F) == SV_ERROR_INVALID_ARGUMENT);
  CHECK(strstr(sv_context_last_error(ctx), "NULL") != NULL);
  P1[3] = NAN;
  CHECK(sv_fundamental_from_projections(ctx, P1, P2, F) == SV_ERROR_INVALID_ARGUMENT);
  CHECK(sv_fundamental_from_projections(NULL, P1, P2, F) == SV_ERROR_INVALID_ARGUMENT);
  sv_context_destroy(ctx);
}

static void test_six_points(void) {
  sv_context *ctx = sv_context_create();
  double X[18], Y[18], a[3], b[3], H[16];
  int i, r, k;
  for (i = 0; i < 18; ++i) X[i] = uniform();
  CHECK(sv_six_point_invariants(ctx, X, a) == SV_OK);
  /* Invariant under a projective transformation of space (H near the identity, w stays > 0). */
  for (i = 0; i < 16; ++i) H[i] = (i % 5 == 0 ? 1.0 : 0.0) + 0.2 * uniform();
  for (i = 0; i < 6; ++i) {
    double h[4];
    for (r = 0; r < 4; ++r)
      h[r] = H[4 * r] * X[3 * i] + H[4 * r + 1] * X[3 * i + 1] + H[4 * r + 2] * X[3 * i + 2] +
             H[4 * r + 3];
    for (k = 0; k < 3; ++k) Y[3 * i + k] = h[k] / h[3];
  }
  CHECK(sv_six_point_invariants(ctx, Y, b) == SV_OK);
  for (k = 0; k < 3; ++k) CHECK(fabs(a[k] - b[k]) <= 1e-8 * (1.0 + fabs(a[k])));
  /* Four coplanar points (z = 0 for points 1–4): degenerate. */
  for (i = 0; i < 4; ++i) X[3 * i + 2] = 0.0;
  CHECK(sv_six_point_invariants(ctx, X, a) == SV_ERROR_DEGENERATE);
  CHECK(strlen(sv_context_last_error(ctx)) > 0);
  CHECK(sv_six_point_invariants(ctx, NULL, a) == SV_ERROR_INVALID_ARGUMENT);
  X[0] = NAN;
  CHECK(sv_six_point_invariants(ctx, X, a) == SV_ERROR_INVALID_ARGUMENT);
  sv_context_destroy(ctx);
}

enum { kViews = 6, kPoints = 40 };

/* Metric cameras K [R | t] with f = 800, a projective frame X′ = H X with H = [I 0; aᵀ 1]. */
static void make_scene(double *cameras, double *points, double *obs) {
  const double K[9] = {800, 0, 320, 0, 800, 240, 0, 0, 1};
  const double a[3] = {0.05, -0.03, 0.02};
  double Xw[kPoints][3];
  int v, p, r, c, k;
  for (p = 0; p < kPoints; ++p)
    for (k = 0; k < 3; ++k) Xw[p][k] = uniform();
  for (v = 0; v < kViews; ++v) {
    double w[3] = {0.4 * uniform(), 0.4 * uniform(), 0.4 * uniform()}, R[9], t[3], M[12], P[12];
    rotation(w, R);
    for (r = 0; r < 3; ++r) t[r] = 0.3 * uniform() + (r == 2 ? 5.0 : 0.0);
    for (r = 0; r < 3; ++r)
      for (c = 0; c < 4; ++c) {
        M[4 * r + c] = 0.0;
        for (k = 0; k < 3; ++k) M[4 * r + c] += K[3 * r + k] * (c < 3 ? R[3 * k + c] : t[k]);
      }
    /* P′ = P H⁻¹, H⁻¹ = [I 0; −aᵀ 1]: columns 0–2 get −M_col3 aᵀ. */
    for (r = 0; r < 3; ++r) {
      for (c = 0; c < 3; ++c) P[4 * r + c] = M[4 * r + c] - M[4 * r + 3] * a[c];
      P[4 * r + 3] = M[4 * r + 3];
    }
    memcpy(cameras + 12 * v, P, sizeof P);
    for (p = 0; p < kPoints; ++p) {
      double y[3];
      for (r = 0; r < 3; ++r)
        y[r] =
            M[4 * r] * Xw[p][0] + M[4 * r + 1] * Xw[p][1] + M[4 * r + 2] * Xw[p][2] + M[4 * r + 3];
      obs[4 * (v * kPoints + p) + 0] = v;
      obs[4 * (v * kPoints + p) + 1] = p;
      obs[4 * (v * kPoints + p) + 2] = y[0] / y[2];
      obs[4 * (v * kPoints + p) + 3] = y[1] / y[2];
    }
  }
  for (p = 0; p < kPoints; ++p) {
    const double wh = a[0] * Xw[p][0] + a[1] * Xw[p][1] + a[2] * Xw[p][2] + 1.0;
    for (k = 0; k < 3; ++k) points[3 * p + k] = Xw[p][k] / wh;
  }
}

static void test_absolute_pose(void) {
  sv_context *ctx = sv_context_create();
  const double K[9] = {800, 0, 320, 0, 800, 240, 0, 0, 1}, dist[4] = {-0.05, 0, 0, 0};
  /* A camera at (0, 0, -6) looking along +z, turned 0.1 rad about y. */
  const double c = cos(0.1), s = sin(0.1);
  const double Rt[9] = {c, 0, s, 0, 1, 0, -s, 0, c}, tt[3] = {0.2, -0.1, 6.0};
  double X[3 * 40], x[2 * 40], R[9], t[3], u, v, r2;
  unsigned char in[40];
  size_t n_in = 0;
  int i, a, b;
  for (i = 0; i < 40; ++i) {
    double Y[3];
    for (a = 0; a < 3; ++a) X[3 * i + a] = uniform();
    for (a = 0; a < 3; ++a) {
      Y[a] = tt[a];
      for (b = 0; b < 3; ++b) Y[a] += Rt[3 * a + b] * X[3 * i + b];
    }
    u = Y[0] / Y[2], v = Y[1] / Y[2], r2 = u * u + v * v;
    x[2 * i] = 800 * u * (1 + dist[0] * r2) + 320;
    x[2 * i + 1] = 800 * v * (1 + dist[0] * r2) + 240;
  }
  x[0] += 50.0; /* one outlier */
  CHECK(sv_absolute_pose(ctx, K, dist, 40, X, x, 0.0, R, t, in, &n_in) == SV_OK);
  CHECK(n_in == 39 && in[0] == 0 && in[1] == 1);
  for (a = 0; a < 9; ++a) CHECK(fabs(R[a] - Rt[a]) < 1e-9);
  for (a = 0; a < 3; ++a) CHECK(fabs(t[a] - tt[a]) < 1e-9);
  CHECK(sv_absolute_pose(ctx, K, dist, 3, X, x, 0.0, R, t, NULL, NULL) ==
        SV_ERROR_INVALID_ARGUMENT);
  CHECK(sv_absolute_pose(ctx, K, dist, 40, NULL, x, 0.0, R, t, NULL, NULL) ==
        SV_ERROR_INVALID_ARGUMENT);
  X[4] = NAN;
  CHECK(sv_absolute_pose(ctx, K, NULL, 40, X, x, 0.0, R, t, NULL, NULL) ==
        SV_ERROR_INVALID_ARGUMENT);
  X[4] = 0.0;
  for (i = 0; i < 40; ++i) x[2 * i] = 37.0 * i, x[2 * i + 1] = 11.0 * (i % 7);
  CHECK(sv_absolute_pose(ctx, K, NULL, 40, X, x, 1e-6, R, t, NULL, NULL) == SV_ERROR_DEGENERATE);
  CHECK(strlen(sv_context_last_error(ctx)) > 0);
  sv_context_destroy(ctx);
}

/* sv_upgrade of the test scene's cameras and points with observations obs: its return code, and
 * view 0's focal length in *f when it succeeded (the result is destroyed). */
static int upgrade_focal(sv_context *ctx, const double *cameras, const double *points,
                         const double *obs, const sv_upgrade_options *o, double *f) {
  sv_upgrade_result *res = NULL;
  double P[12], K[9];
  const int rc =
      sv_upgrade(ctx, kViews, cameras, kPoints, points, (size_t)kViews * kPoints, obs, o, &res);
  if (rc == SV_OK) {
    CHECK(sv_upgrade_result_camera(res, 0, P, K) == SV_OK);
    *f = K[0];
  } else {
    CHECK(res == NULL);
  }
  sv_upgrade_result_destroy(res);
  return rc;
}

/* Whether the report of the upgrade under options o contains text. */
static int upgrade_report_has(sv_context *ctx, const double *cameras, const double *points,
                              const double *obs, const sv_upgrade_options *o, const char *text) {
  sv_upgrade_result *res = NULL;
  int found = 0;
  if (sv_upgrade(ctx, kViews, cameras, kPoints, points, (size_t)kViews * kPoints, obs, o, &res) ==
      SV_OK)
    found = strstr(sv_upgrade_result_report(res), text) != NULL;
  sv_upgrade_result_destroy(res);
  return found;
}

static void test_quasi_affine(void) {
  sv_context *ctx = sv_context_create();
  static double cameras[12 * kViews], points[3 * kPoints], obs[4 * kViews * kPoints];
  static double X4[4 * kPoints];
  const double truth[4] = {-0.05, 0.03, -0.02, 1.0}; /* Hᵀ⁻¹ (0, 0, 0, 1) of make_scene's H */
  const double cut[4] = {1.0, 0.0, 0.0, 0.0};        /* the world plane x = 0 */
  int counted = -1, pv = -1, cv = -1, i;
  make_scene(cameras, points, obs);
  for (i = 0; i < kPoints; ++i) {
    memcpy(X4 + 4 * i, points + 3 * i, 3 * sizeof(double));
    X4[4 * i + 3] = 1.0;
  }
  CHECK(sv_check_quasi_affine(ctx, kViews, cameras, kPoints, X4, (size_t)kViews * kPoints, obs,
                              truth, &counted, &pv, &cv) == SV_OK);
  CHECK(counted == kPoints && pv == 0 && cv == 0);
  CHECK(sv_check_quasi_affine(ctx, kViews, cameras, kPoints, X4, (size_t)kViews * kPoints, obs, cut,
                              &counted, &pv, &cv) == SV_OK);
  CHECK(pv > 0 && pv < kPoints);
  CHECK(sv_check_quasi_affine(ctx, kViews, cameras, kPoints, X4, (size_t)kViews * kPoints, obs,
                              NULL, NULL, NULL, NULL) == SV_ERROR_INVALID_ARGUMENT);
  obs[0] = kViews; /* a camera index out of range */
  CHECK(sv_check_quasi_affine(ctx, kViews, cameras, kPoints, X4, (size_t)kViews * kPoints, obs,
                              truth, NULL, NULL, NULL) == SV_ERROR_INVALID_ARGUMENT);
  CHECK(strlen(sv_context_last_error(ctx)) > 0);
  sv_context_destroy(ctx);
}

static void test_upgrade(void) {
  sv_context *ctx = sv_context_create();
  static double cameras[12 * kViews], points[3 * kPoints], obs[4 * kViews * kPoints];
  sv_upgrade_result *res = NULL;
  sv_upgrade_options o;
  double P[12], K[9], X[3];
  size_t i;
  make_scene(cameras, points, obs);
  sv_upgrade_options_init(&o);
  CHECK(o.struct_size == sizeof o && o.intrinsics == SV_INTRINSICS_CONSTANT);
  CHECK(sv_upgrade(ctx, kViews, cameras, kPoints, points, (size_t)kViews * kPoints, obs, &o,
                   &res) == SV_OK);
  CHECK(res != NULL);
  CHECK(sv_upgrade_result_status(res) == SV_STATUS_OK);
  CHECK(sv_upgrade_result_num_cameras(res) == kViews);
  for (i = 0; i < kViews; ++i) {
    CHECK(sv_upgrade_result_camera(res, i, P, K) == SV_OK);
    CHECK(fabs(K[0] - 800.0) < 1e-4 && fabs(K[4] - 800.0) < 1e-4 && fabs(K[2] - 320.0) < 1e-4 &&
          fabs(K[5] - 240.0) < 1e-4 && K[8] == 1.0);
  }
  CHECK(sv_upgrade_result_point(res, 0, X) == SV_OK);
  CHECK(sv_upgrade_result_camera(res, kViews, P, K) == SV_ERROR_INVALID_ARGUMENT);
  CHECK(sv_upgrade_result_metric_rms(res) >= 0.0 && sv_upgrade_result_metric_rms(res) < 1e-4);
  CHECK(strlen(sv_upgrade_result_report(res)) > 0);
  CHECK(sv_upgrade_result_focal_uncertainty(res) < 1e-9); /* exact data: −1 or ≈ 0 */
  sv_upgrade_result_destroy(res);
  CHECK(o.hypotheses_refined == 2 && o.screen_iterations == 10 && o.screen_points_per_view == 20 &&
        o.verified_modulus_starts == 0 && o.predict_rungs == 1 && o.trust_region_radius == 1e8);
  {
    /* Noisy observations (±0.3 px), then the slow search (every hypothesis to convergence,
     * the modulus search's own stopping rule): the same f within its 1σ, now positive. */
    static double noisy[4 * kViews * kPoints];
    double f_fast, f_full, u;
    memcpy(noisy, obs, sizeof noisy);
    for (i = 0; i < (size_t)kViews * kPoints; ++i) {
      noisy[4 * i + 2] += 0.3 * uniform();
      noisy[4 * i + 3] += 0.3 * uniform();
    }
    res = NULL;
    CHECK(sv_upgrade(ctx, kViews, cameras, kPoints, points, (size_t)kViews * kPoints, noisy, &o,
                     &res) == SV_OK);
    CHECK(sv_upgrade_result_status(res) == SV_STATUS_OK);
    CHECK(sv_upgrade_result_camera(res, 0, P, K) == SV_OK);
    f_fast = K[0];
    u = sv_upgrade_result_focal_uncertainty(res);
    CHECK(u > 0.0 && u < 0.01);
    {
      /* The principal point's 1σ: −1 when the chosen rung holds it at its prior, else positive. */
      double pp_sigma[2] = {0.0, 0.0};
      CHECK(sv_upgrade_result_principal_point_uncertainty(res, pp_sigma) == SV_OK);
      if (strstr(sv_upgrade_result_report(res), "chosen: principal point at prior") != NULL)
        CHECK(pp_sigma[0] == -1.0 && pp_sigma[1] == -1.0);
      else
        CHECK(pp_sigma[0] > 0.0 && pp_sigma[0] < 5.0 && pp_sigma[1] > 0.0 && pp_sigma[1] < 5.0);
      CHECK(sv_upgrade_result_principal_point_uncertainty(res, NULL) == SV_ERROR_INVALID_ARGUMENT);
    }
    sv_upgrade_result_destroy(res);
    o.hypotheses_refined = 0;
    o.verified_modulus_starts = 1000;
    o.predict_rungs = 0;
    CHECK(upgrade_focal(ctx, cameras, points, noisy, &o, &f_full) == SV_OK);
    CHECK(fabs(f_fast - f_full) < u * f_full);
    o.hypotheses_refined = 2;
    o.verified_modulus_starts = 0;
    o.predict_rungs = 1;
    o.screen_iterations = 0; /* must be positive */
    CHECK(upgrade_focal(ctx, cameras, points, noisy, &o, &f_full) == SV_ERROR_INVALID_ARGUMENT);
    CHECK(strstr(sv_context_last_error(ctx), "screen_iterations") != NULL);
    o.screen_iterations = 10;
    /* The modulus search's options: defaults from C++, checked like the others. */
    CHECK(o.modulus_num_starts == 1000 && o.modulus_max_moduli_ratio == 2.0);
    o.modulus_max_moduli_ratio = 0.5; /* 0 (off) or ≥ 1 */
    CHECK(upgrade_focal(ctx, cameras, points, noisy, &o, &f_full) == SV_ERROR_INVALID_ARGUMENT);
    CHECK(strstr(sv_context_last_error(ctx), "max_moduli_ratio") != NULL);
    /* A caller built before the modulus fields (a struct_size ending before them) keeps their
     * defaults: the same fit as with the full struct. */
    o.modulus_max_moduli_ratio = 2.0;
    CHECK(upgrade_focal(ctx, cameras, points, noisy, &o, &f_full) == SV_OK);
    o.modulus_max_moduli_ratio = 0.5;
    o.struct_size = offsetof(sv_upgrade_options, modulus_num_starts);
    CHECK(upgrade_focal(ctx, cameras, points, noisy, &o, &f_fast) == SV_OK);
    CHECK(f_fast == f_full);
    sv_upgrade_options_init(&o);
    CHECK(o.modulus_give_up_starts == 64);
    o.modulus_give_up_starts = -1; /* ≥ 0 */
    CHECK(upgrade_focal(ctx, cameras, points, noisy, &o, &f_full) == SV_ERROR_INVALID_ARGUMENT);
    CHECK(strstr(sv_context_last_error(ctx), "modulus_give_up_starts") != NULL);
    o.struct_size = offsetof(sv_upgrade_options, modulus_give_up_starts); /* keeps the default */
    CHECK(upgrade_focal(ctx, cameras, points, noisy, &o, &f_fast) == SV_OK);
    sv_upgrade_options_init(&o);
    CHECK(upgrade_focal(ctx, cameras, points, noisy, &o, &f_full) == SV_OK);
    CHECK(f_fast == f_full);
    /* Ceres' own first trust region: the same optimum, within the focal 1σ. */
    o.trust_region_radius = 1e4;
    CHECK(upgrade_focal(ctx, cameras, points, noisy, &o, &f_fast) == SV_OK);
    CHECK(fabs(f_fast - f_full) < u * f_full);
    o.trust_region_radius = 0.0; /* must be positive */
    CHECK(upgrade_focal(ctx, cameras, points, noisy, &o, &f_fast) == SV_ERROR_INVALID_ARGUMENT);
    CHECK(strstr(sv_context_last_error(ctx), "trust_region_radius") != NULL);
    o.struct_size = offsetof(sv_upgrade_options, trust_region_radius); /* keeps the default */
    CHECK(upgrade_focal(ctx, cameras, points, noisy, &o, &f_fast) == SV_OK);
    CHECK(f_fast == f_full);
    /* The calibration subset (automatic: every track at this size): self-calibration on 10
     * tracks per view, the final adjustment on every track — the same optimum within the 1σ. */
    sv_upgrade_options_init(&o);
    CHECK(o.calibration_points_per_view == -1);
    o.calibration_points_per_view = 10;
    CHECK(upgrade_focal(ctx, cameras, points, noisy, &o, &f_fast) == SV_OK);
    CHECK(fabs(f_fast - f_full) < u * f_full);
    o.calibration_points_per_view = -2; /* ≥ 0, or −1 */
    CHECK(upgrade_focal(ctx, cameras, points, noisy, &o, &f_fast) == SV_ERROR_INVALID_ARGUMENT);
    CHECK(strstr(sv_context_last_error(ctx), "calibration_points_per_view") != NULL);
    o.struct_size = offsetof(sv_upgrade_options, calibration_points_per_view); /* the default */
    CHECK(upgrade_focal(ctx, cameras, points, noisy, &o, &f_fast) == SV_OK);
    CHECK(f_fast == f_full);
    /* The lens-distortion rung: SIMPLE_RADIAL on these pinhole images — BIC drops the k1 the
     * noise alone would pay for (the report's "chosen: <rung>, no lens distortion; …"); off,
     * no such rung. */
    sv_upgrade_options_init(&o);
    CHECK(o.distortion_rung == 1);
    o.camera_model = SV_CAMERA_SIMPLE_RADIAL;
    CHECK(upgrade_report_has(ctx, cameras, points, noisy, &o, ", no lens distortion;"));
    o.struct_size = offsetof(sv_upgrade_options, distortion_rung); /* keeps the default */
    CHECK(upgrade_report_has(ctx, cameras, points, noisy, &o, ", no lens distortion;"));
    o.struct_size = sizeof o;
    o.distortion_rung = 0;
    CHECK(upgrade_report_has(ctx, cameras, points, noisy, &o, "chosen: "));
    CHECK(!upgrade_report_has(ctx, cameras, points, noisy, &o, "no lens distortion"));
  }
  CHECK(sv_upgrade_result_focal_uncertainty(NULL) == -1.0);
  {
    double s[2];
    CHECK(sv_upgrade_result_principal_point_uncertainty(NULL, s) == SV_ERROR_INVALID_ARGUMENT);
  }
  /* Defaults (NULL options), no points: the modulus constraint alone. */
  res = NULL;
  CHECK(sv_upgrade(ctx, kViews, cameras, 0, NULL, 0, NULL, NULL, &res) == SV_OK);
  CHECK(sv_upgrade_result_status(res) == SV_STATUS_OK);
  sv_upgrade_result_destroy(res);
  /* Two views: the plane at infinity is not determined — a status, not an error. */
  res = NULL;
  CHECK(sv_upgrade(ctx, 2, cameras, 0, NULL, 0, NULL, NULL, &res) == SV_OK);
  CHECK(sv_upgrade_result_status(res) != SV_STATUS_OK && sv_upgrade_result_num_cameras(res) == 0);
  CHECK(strlen(sv_upgrade_result_reason(res)) > 0);
  sv_upgrade_result_destroy(res);
  /* Bad input: errors with messages, no result. */
  res = NULL;
  CHECK(sv_upgrade(ctx, kViews, NULL, 0, NULL, 0, NULL, NULL, &res) == SV_ERROR_INVALID_ARGUMENT &&
        res == NULL);
  CHECK(sv_upgrade(ctx, kViews, cameras, kPoints, NULL, 0, NULL, NULL, &res) ==
        SV_ERROR_INVALID_ARGUMENT);
  CHECK(sv_upgrade(ctx, kViews, cameras, 0, NULL, 0, NULL, NULL, NULL) ==
        SV_ERROR_INVALID_ARGUMENT);
  obs[0] = 99; /* camera index out of range */
  CHECK(sv_upgrade(ctx, kViews, cameras, kPoints, points, (size_t)kViews * kPoints, obs, NULL,
                   &res) == SV_ERROR_INVALID_ARGUMENT);
  CHECK(strstr(sv_context_last_error(ctx), "out of range") != NULL);
  obs[0] = 0.5; /* not an index */
  CHECK(sv_upgrade(ctx, kViews, cameras, kPoints, points, (size_t)kViews * kPoints, obs, NULL,
                   &res) == SV_ERROR_INVALID_ARGUMENT);
  obs[0] = 0;
  cameras[5] = NAN;
  CHECK(sv_upgrade(ctx, kViews, cameras, 0, NULL, 0, NULL, NULL, &res) ==
        SV_ERROR_INVALID_ARGUMENT);
  o.intrinsics = 7;
  CHECK(sv_upgrade(ctx, kViews, cameras, 0, NULL, 0, NULL, &o, &res) == SV_ERROR_INVALID_ARGUMENT);
  o.struct_size = 0;
  CHECK(sv_upgrade(ctx, kViews, cameras, 0, NULL, 0, NULL, &o, &res) == SV_ERROR_INVALID_ARGUMENT);
  CHECK(sv_upgrade_result_status(NULL) == SV_ERROR_INVALID_ARGUMENT);
  sv_upgrade_result_destroy(NULL);
  sv_context_destroy(ctx);
}

static void test_colmap_bad_input(const char *tmpdir) {
  sv_context *ctx = sv_context_create();
  sv_reconstruct_options o;
  char path[4096];
  FILE *f;
  sv_reconstruct_options_init(&o);
  CHECK(o.camera_model == SV_CAMERA_SIMPLE_RADIAL && o.min_inliers == 15);
  CHECK(o.max_reprojection_error == 2.0);
  CHECK(sv_colmap_reconstruct(ctx, NULL, tmpdir, NULL) == SV_ERROR_INVALID_ARGUMENT);
  CHECK(sv_colmap_reconstruct(ctx, "/nonexistent/database.db", tmpdir, NULL) == SV_ERROR_IO);
  CHECK(strstr(sv_context_last_error(ctx), "nonexistent") != NULL);
  snprintf(path, sizeof path, "%s/junk.db", tmpdir);
  f = fopen(path, "wb");
  CHECK(f != NULL);
  if (f) {
    fputs("this is not an sqlite database, not at all, not even close to one", f);
    fclose(f);
    CHECK(sv_colmap_reconstruct(ctx, path, tmpdir, NULL) == SV_ERROR_IO);
  }
  o.camera_model = 42;
  CHECK(sv_colmap_reconstruct(ctx, path, tmpdir, &o) == SV_ERROR_INVALID_ARGUMENT);
  sv_reconstruct_options_init(&o);
  CHECK(o.metric_after_views == -1);
  CHECK(o.calibrated_fallback == 1);
  o.metric_after_views = 2; /* -1, 0 (off) or >= 3 */
  CHECK(sv_colmap_reconstruct(ctx, path, tmpdir, &o) == SV_ERROR_INVALID_ARGUMENT);
  CHECK(strstr(sv_context_last_error(ctx), "metric_after_views") != NULL);
  sv_reconstruct_options_init(&o);
  CHECK(o.ladder_min_track_views == 3);
  CHECK(o.distortion_rung == 1);
  o.ladder_min_track_views = 1; /* >= 2 (2: every track in the ladder) */
  CHECK(sv_colmap_reconstruct(ctx, path, tmpdir, &o) == SV_ERROR_INVALID_ARGUMENT);
  CHECK(strstr(sv_context_last_error(ctx), "ladder_min_track_views") != NULL);
  sv_context_destroy(ctx);
}

/* y = P X for a 3×4 row-major P and homogeneous X; returns the pixel of it. */
static void project(const double P[12], const double X[4], double x[2]) {
  double y[3];
  int r;
  for (r = 0; r < 3; ++r)
    y[r] = P[4 * r] * X[0] + P[4 * r + 1] * X[1] + P[4 * r + 2] * X[2] + P[4 * r + 3] * X[3];
  x[0] = y[0] / y[2];
  x[1] = y[1] / y[2];
}

/* C = A B for row-major A (3 × 4) and B (4 × 4). */
static void times4(const double A[12], const double B[16], double C[12]) {
  int r, c, k;
  for (r = 0; r < 3; ++r)
    for (c = 0; c < 4; ++c) {
      C[4 * r + c] = 0.0;
      for (k = 0; k < 4; ++k) C[4 * r + c] += A[4 * r + k] * B[4 * k + c];
    }
}

static double max_rel_diff(const double *a, const double *b, int n) {
  double num = 0.0, den = 0.0;
  int i;
  for (i = 0; i < n; ++i) {
    num = fabs(a[i] - b[i]) > num ? fabs(a[i] - b[i]) : num;
    den = fabs(b[i]) > den ? fabs(b[i]) : den;
  }
  return num / (den > 0 ? den : 1.0);
}

static void test_canonical_forms(void) {
  sv_context *ctx = sv_context_create();
  static double cameras[12 * kViews], points[3 * kPoints], obs[4 * kViews * kPoints];
  double first[12], second[12], T[16], back[12], canonical[12 * kViews];
  int level, i;
  make_scene(cameras, points, obs);
  /* Projective and affine: the products reproduce the cameras exactly. */
  for (level = SV_LEVEL_PROJECTIVE; level <= SV_LEVEL_AFFINE; ++level) {
    CHECK(sv_canonical_two_view(ctx, level, cameras, cameras + 12, first, second, T) == SV_OK);
    times4(first, T, back);
    CHECK(max_rel_diff(back, cameras, 12) < 1e-9);
    times4(second, T, back);
    CHECK(max_rel_diff(back, cameras + 12, 12) < 1e-9);
    CHECK(fabs(first[0] - 1.0) < 1e-12 && fabs(first[3]) < 1e-12); /* [I | 0] */
    CHECK(sv_canonical_n_view(ctx, level, kViews, cameras, canonical, T) == SV_OK);
    for (i = 0; i < kViews; ++i) {
      times4(canonical + 12 * i, T, back);
      CHECK(max_rel_diff(back, cameras + 12 * i, 12) < 1e-9);
    }
  }
  CHECK(sv_canonical_two_view(ctx, SV_LEVEL_PROJECTIVE, cameras, cameras, first, second, T) ==
        SV_ERROR_DEGENERATE);
  CHECK(sv_canonical_two_view(ctx, 7, cameras, cameras + 12, first, second, T) ==
        SV_ERROR_INVALID_ARGUMENT);
  CHECK(sv_canonical_two_view(ctx, SV_LEVEL_AFFINE, NULL, cameras + 12, first, second, T) ==
        SV_ERROR_INVALID_ARGUMENT);
  CHECK(sv_canonical_n_view(ctx, SV_LEVEL_AFFINE, 1, cameras, canonical, T) ==
        SV_ERROR_INVALID_ARGUMENT);
  CHECK(sv_canonical_n_view(ctx, SV_LEVEL_AFFINE, kViews, NULL, canonical, T) ==
        SV_ERROR_INVALID_ARGUMENT);
  sv_context_destroy(ctx);
}

static void test_invariants_with_covariance(void) {
  sv_context *ctx = sv_context_create();
  double x[10], y[10], a[2], b[2], cov[4], cov2[4], Sx[100], X[18], c[3], c3[9];
  const double H[9] = {1.1, 0.2, 5.0, -0.1, 0.9, -3.0, 1e-4, -2e-4, 1.0};
  int i, k;
  for (i = 0; i < 10; ++i) x[i] = 300.0 * uniform();
  CHECK(sv_five_point_invariants(ctx, x, a) == SV_OK);
  for (i = 0; i < 5; ++i) { /* a homography of the plane leaves them unchanged */
    const double w = H[6] * x[2 * i] + H[7] * x[2 * i + 1] + H[8];
    y[2 * i] = (H[0] * x[2 * i] + H[1] * x[2 * i + 1] + H[2]) / w;
    y[2 * i + 1] = (H[3] * x[2 * i] + H[4] * x[2 * i + 1] + H[5]) / w;
  }
  CHECK(sv_five_point_invariants(ctx, y, b) == SV_OK);
  for (k = 0; k < 2; ++k) CHECK(fabs(a[k] - b[k]) <= 1e-8 * (1.0 + fabs(a[k])));
  CHECK(sv_five_point_invariants_with_covariance(ctx, x, NULL, 0.5, b, cov) == SV_OK);
  for (k = 0; k < 2; ++k) CHECK(a[k] == b[k]);
  CHECK(cov[0] > 0 && cov[3] > 0 && fabs(cov[1] - cov[2]) <= 1e-12 * (cov[0] + cov[3]));
  /* An explicit σ² I gives the same covariance; 2σ gives four times it. */
  for (i = 0; i < 100; ++i) Sx[i] = (i % 11 == 0) ? 0.25 : 0.0;
  CHECK(sv_five_point_invariants_with_covariance(ctx, x, Sx, 0.0, b, cov2) == SV_OK);
  for (k = 0; k < 4; ++k) CHECK(fabs(cov2[k] - cov[k]) <= 1e-9 * (fabs(cov[0]) + fabs(cov[3])));
  CHECK(sv_five_point_invariants_with_covariance(ctx, x, NULL, 1.0, b, cov2) == SV_OK);
  CHECK(fabs(cov2[0] - 4.0 * cov[0]) <= 1e-6 * cov2[0]);
  CHECK(sv_five_point_invariants_with_covariance(ctx, x, NULL, -1.0, b, cov) ==
        SV_ERROR_INVALID_ARGUMENT);
  Sx[1] = 1.0; /* not symmetric */
  CHECK(sv_five_point_invariants_with_covariance(ctx, x, Sx, 0.0, b, cov) ==
        SV_ERROR_INVALID_ARGUMENT);
  x[4] = x[0], x[5] = x[1]; /* two coincident points: degenerate */
  CHECK(sv_five_point_invariants(ctx, x, a) == SV_ERROR_DEGENERATE);
  for (i = 0; i < 18; ++i) X[i] = uniform();
  CHECK(sv_six_point_invariants(ctx, X, c) == SV_OK);
  CHECK(sv_six_point_invariants_with_covariance(ctx, X, NULL, 0.01, c, c3) == SV_OK);
  CHECK(c3[0] > 0 && c3[4] > 0 && c3[8] > 0 && fabs(c3[1] - c3[3]) <= 1e-9 * (c3[0] + c3[4]));
  CHECK(sv_six_point_invariants_with_covariance(ctx, NULL, NULL, 0.01, c, c3) ==
        SV_ERROR_INVALID_ARGUMENT);
  sv_context_destroy(ctx);
}

static void test_transfer(void) {
  sv_context *ctx = sv_context_create();
  static double cameras[12 * kViews], points[3 * kPoints], obs[4 * kViews * kPoints];
  double F13[9], F23[9], X[4], x1[2], x2[2], x3[2], t[2];
  int p, ok = 0;
  make_scene(cameras, points, obs);
  CHECK(sv_fundamental_from_projections(ctx, cameras, cameras + 24, F13) == SV_OK);
  CHECK(sv_fundamental_from_projections(ctx, cameras + 12, cameras + 24, F23) == SV_OK);
  for (p = 0; p < kPoints; ++p) {
    int rc;
    X[0] = points[3 * p], X[1] = points[3 * p + 1], X[2] = points[3 * p + 2], X[3] = 1.0;
    project(cameras, X, x1);
    project(cameras + 12, X, x2);
    project(cameras + 24, X, x3);
    CHECK(sv_trifocal_transfer(ctx, cameras, cameras + 12, cameras + 24, x1, x2, t) == SV_OK);
    CHECK(fabs(t[0] - x3[0]) < 1e-6 && fabs(t[1] - x3[1]) < 1e-6);
    rc = sv_epipolar_transfer(ctx, F13, F23, x1, x2, t);
    CHECK(rc == SV_OK || rc == SV_ERROR_DEGENERATE);
    if (rc == SV_OK) {
      ++ok;
      CHECK(fabs(t[0] - x3[0]) < 1e-5 && fabs(t[1] - x3[1]) < 1e-5);
    }
  }
  CHECK(ok > kPoints / 2);
  CHECK(sv_epipolar_transfer(ctx, F13, F13, x1, x1, t) ==
        SV_ERROR_DEGENERATE); /* the same line twice */
  CHECK(sv_epipolar_transfer(ctx, NULL, F23, x1, x2, t) == SV_ERROR_INVALID_ARGUMENT);
  x1[0] = NAN;
  CHECK(sv_trifocal_transfer(ctx, cameras, cameras + 12, cameras + 24, x1, x2, t) ==
        SV_ERROR_INVALID_ARGUMENT);
  sv_context_destroy(ctx);
}

static void test_index(const char *tmpdir) {
  sv_context *ctx = sv_context_create();
  sv_index *index = NULL, *back = NULL;
  sv_index_options o;
  sv_query_options q;
  sv_query_result *res = NULL;
  static double models[8][2 * 30];
  double query[2 * 30], T[12], score;
  const char *name = NULL;
  char path[4096];
  int m, i, accepted, inliers;
  sv_index_options_init(&o);
  CHECK(o.struct_size == sizeof o && o.kind == SV_INDEX_PLANE && o.level == SV_LEVEL_PROJECTIVE &&
        o.sigma == 1.0);
  o.level = SV_LEVEL_AFFINE;
  o.sigma = 0.5;
  CHECK(sv_index_create(ctx, &o, &index) == SV_OK && index != NULL);
  for (m = 0; m < 8; ++m) {
    char label[16];
    for (i = 0; i < 60; ++i) models[m][i] = 320.0 + 300.0 * uniform();
    snprintf(label, sizeof label, "model%d", m);
    CHECK(sv_index_add_model(ctx, index, label, 30, models[m]) == SV_OK);
  }
  CHECK(sv_index_add_model(ctx, index, "few", 3, models[0]) == SV_ERROR_INVALID_ARGUMENT);
  CHECK(sv_index_build(ctx, index) == SV_OK);
  CHECK(sv_index_num_models(index) == 8 && sv_index_num_codes(index) > 8 * 30);
  /* Query: model 5 under an affine map. */
  for (i = 0; i < 30; ++i) {
    query[2 * i] = 0.9 * models[5][2 * i] + 0.2 * models[5][2 * i + 1] + 7.0;
    query[2 * i + 1] = -0.1 * models[5][2 * i] + 1.1 * models[5][2 * i + 1] - 4.0;
  }
  sv_query_options_init(&q);
  CHECK(q.top_k == 5 && q.accept_log_lr == 10.0);
  q.top_k = 3;
  CHECK(sv_index_query(ctx, index, 30, query, &q, &res) == SV_OK && res != NULL);
  CHECK(strcmp(sv_query_result_status(res), "ok") == 0 && sv_query_result_num_matches(res) >= 1);
  CHECK(sv_query_result_match(res, 0, &name, &score, &accepted, &inliers, T) == SV_OK);
  CHECK(name && strcmp(name, "model5") == 0 && accepted == 1 && inliers >= 25 && score > 20);
  CHECK(fabs(T[0] / T[8] - 0.9) < 1e-3 &&
        fabs(T[2] / T[8] - 7.0) < 1e-2); /* the homography model → query */
  CHECK(sv_query_result_match(res, 99, &name, &score, &accepted, &inliers, T) ==
        SV_ERROR_INVALID_ARGUMENT);
  sv_query_result_destroy(res);
  /* Save, load, the same answer. */
  snprintf(path, sizeof path, "%s/c_api_index.svx", tmpdir);
  CHECK(sv_index_save(ctx, index, path) == SV_OK);
  CHECK(sv_index_load(ctx, path, &back) == SV_OK &&
        sv_index_num_codes(back) == sv_index_num_codes(index));
  res = NULL;
  CHECK(sv_index_query(ctx, back, 30, query, NULL, &res) == SV_OK);
  CHECK(sv_query_result_match(res, 0, &name, NULL, NULL, NULL, NULL) == SV_OK &&
        strcmp(name, "model5") == 0);
  sv_query_result_destroy(res);
  sv_index_destroy(back);
  back = NULL;
  /* Too few points: a status, no match. */
  res = NULL;
  CHECK(sv_index_query(ctx, index, 3, query, NULL, &res) == SV_OK &&
        sv_query_result_num_matches(res) == 0);
  CHECK(strstr(sv_query_result_status(res), "too few") != NULL);
  sv_query_result_destroy(res);
  /* Bad input. */
  CHECK(sv_index_query_space(ctx, index, 0, NULL, 0, query, query, NULL, &res) ==
        SV_ERROR_INVALID_ARGUMENT);
  query[0] = NAN;
  CHECK(sv_index_query(ctx, index, 30, query, NULL, &res) == SV_ERROR_INVALID_ARGUMENT);
  CHECK(sv_index_load(ctx, "/nonexistent/index.svx", &back) == SV_ERROR_IO);
  CHECK(sv_index_load(ctx, tmpdir, &back) == SV_ERROR_IO); /* a folder, not an index */
  o.kind = 9;
  CHECK(sv_index_create(ctx, &o, &back) == SV_ERROR_INVALID_ARGUMENT && back == NULL);
  o.kind = SV_INDEX_PLANE;
  o.sigma = -1.0;
  CHECK(sv_index_create(ctx, &o, &back) == SV_ERROR_INVALID_ARGUMENT);
  q.struct_size = 0;
  CHECK(sv_index_query(ctx, index, 30, query, &q, &res) == SV_ERROR_INVALID_ARGUMENT);
  CHECK(sv_index_num_models(NULL) == 0);
  sv_index_destroy(index);
  /* The projective level (local affine codes by default): model 5 in perspective. */
  sv_index_options_init(&o);
  CHECK(o.local_affine == 1);
  o.sigma = 0.5;
  CHECK(sv_index_create(ctx, &o, &index) == SV_OK);
  for (m = 0; m < 8; ++m) {
    char label[16];
    snprintf(label, sizeof label, "model%d", m);
    CHECK(sv_index_add_model(ctx, index, label, 30, models[m]) == SV_OK);
  }
  CHECK(sv_index_build(ctx, index) == SV_OK);
  for (i = 0; i < 30; ++i) {
    const double x = models[5][2 * i], y = models[5][2 * i + 1];
    const double w = 1.0 + 3e-4 * x - 2e-4 * y;
    query[2 * i] = (0.9 * x + 0.2 * y + 7.0) / w;
    query[2 * i + 1] = (-0.1 * x + 1.1 * y - 4.0) / w;
  }
  sv_query_options_init(&q);
  CHECK(q.affine_deviation == 0.02);
  res = NULL;
  CHECK(sv_index_query(ctx, index, 30, query, &q, &res) == SV_OK);
  CHECK(sv_query_result_match(res, 0, &name, NULL, &accepted, &inliers, T) == SV_OK &&
        strcmp(name, "model5") == 0 && accepted == 1 && inliers >= 25);
  CHECK(fabs(T[6] / T[8] - 3e-4) < 1e-5); /* the homography's perspective row */
  sv_query_result_destroy(res);
  q.affine_deviation = -1.0;
  CHECK(sv_index_query(ctx, index, 30, query, &q, &res) == SV_ERROR_INVALID_ARGUMENT);
  sv_index_destroy(index);
  sv_index_destroy(NULL);
  sv_query_result_destroy(NULL);
  sv_context_destroy(ctx);
}

static void test_space_index(void) {
  sv_context *ctx = sv_context_create();
  static double cameras[12 * kViews], points[3 * kPoints], obs[4 * kViews * kPoints],
      xy[2 * kViews * kPoints];
  static double other[3 * kPoints];
  sv_index *index = NULL;
  sv_index_options o;
  sv_query_result *res = NULL;
  const char *name = NULL;
  double P[12];
  int accepted = 0, m, i;
  make_scene(cameras, points, obs);
  for (i = 0; i < kViews * kPoints; ++i) xy[2 * i] = obs[4 * i + 2], xy[2 * i + 1] = obs[4 * i + 3];
  sv_index_options_init(&o);
  o.kind = SV_INDEX_SPACE;
  o.sigma = 0.5;
  CHECK(sv_index_create(ctx, &o, &index) == SV_OK);
  CHECK(sv_index_add_model(ctx, index, "scene", kPoints, points) == SV_OK);
  for (m = 0; m < 3; ++m) {
    char label[16];
    for (i = 0; i < 3 * kPoints; ++i) other[i] = uniform();
    snprintf(label, sizeof label, "other%d", m);
    CHECK(sv_index_add_model(ctx, index, label, kPoints, other) == SV_OK);
  }
  CHECK(sv_index_build(ctx, index) == SV_OK);
  /* The projective reconstruction (points in its frame, its cameras and their images) finds it. */
  CHECK(sv_index_query_space(ctx, index, kPoints, points, kViews, cameras, xy, NULL, &res) ==
        SV_OK);
  CHECK(sv_query_result_num_matches(res) >= 1);
  CHECK(sv_query_result_match(res, 0, &name, NULL, &accepted, NULL, P) == SV_OK);
  CHECK(name && strcmp(name, "scene") == 0 && accepted == 1);
  sv_query_result_destroy(res);
  res = NULL;
  CHECK(sv_index_query(ctx, index, kPoints, xy, NULL, &res) == SV_ERROR_INVALID_ARGUMENT &&
        res == NULL); /* 2D query */
  points[0] = NAN;
  CHECK(sv_index_query_space(ctx, index, kPoints, points, kViews, cameras, xy, NULL, &res) ==
        SV_ERROR_INVALID_ARGUMENT);
  sv_index_destroy(index);
  sv_context_destroy(ctx);
}

static void test_colmap_model_and_database(const char *tmpdir) {
  sv_context *ctx = sv_context_create();
  sv_colmap_model *model = NULL;
  sv_colmap_database *db = NULL;
  sv_colmap_upgrade_options u;
  char path[4096];
  sv_colmap_upgrade_options_init(&u);
  CHECK(u.struct_size == sizeof u && u.camera_model == SV_CAMERA_SIMPLE_RADIAL && u.seed == 0);
  CHECK(u.distortion_rung == 1);
  CHECK(sv_colmap_model_read(ctx, "/nonexistent/sparse", &model) == SV_ERROR_IO && model == NULL);
  CHECK(sv_colmap_model_read(ctx, NULL, &model) == SV_ERROR_INVALID_ARGUMENT);
  CHECK(sv_colmap_upgrade(ctx, "/nonexistent/sparse", tmpdir, NULL) == SV_ERROR_IO);
  u.intrinsics = 12;
  CHECK(sv_colmap_upgrade(ctx, "/nonexistent/sparse", tmpdir, &u) == SV_ERROR_INVALID_ARGUMENT);
  CHECK(sv_colmap_database_read(ctx, "/nonexistent/database.db", &db) == SV_ERROR_IO && db == NULL);
  snprintf(path, sizeof path, "%s/junk.db", tmpdir); /* written by test_colmap_bad_input */
  CHECK(sv_colmap_database_read(ctx, path, &db) == SV_ERROR_IO);
  CHECK(sv_colmap_model_num_images(NULL) == 0 && sv_colmap_database_num_images(NULL) == 0);
  CHECK(sv_colmap_model_image(NULL, 0, NULL, NULL, NULL) == SV_ERROR_INVALID_ARGUMENT);
  sv_colmap_model_destroy(NULL);
  sv_colmap_database_destroy(NULL);
  sv_context_destroy(ctx);
}

static void test_tracks(void) {
  /* Views 0, 1, 2; features 0, 1 | 2, 3, 6 | 4, 5. A triangle 0-2-4 (each match closes it), 1-3,
     and 0-6, which would put features 2 and 6 of view 1 in one track: refused. */
  const int view[7] = {0, 0, 1, 1, 2, 2, 1};
  const int matches[10] = {0, 2, 2, 4, 0, 4, 1, 3, 0, 6};
  const int same_view[2] = {2, 6}, out_of_range[2] = {0, 99};
  sv_context *ctx = sv_context_create();
  sv_tracks *t = NULL;
  int f[3] = {-1, -1, -1}, st[6];
  CHECK(sv_build_tracks(ctx, 7, view, 5, matches, 2, &t) == SV_OK);
  CHECK(sv_tracks_count(t) == 2);
  CHECK(sv_tracks_length(t, 0) == 3 && sv_tracks_length(t, 1) == 2 && sv_tracks_length(t, 2) == 0);
  CHECK(sv_tracks_features(t, 0, f) == SV_OK && f[0] == 0 && f[1] == 2 && f[2] == 4);
  CHECK(sv_tracks_features(t, 1, f) == SV_OK && f[0] == 1 && f[1] == 3);
  CHECK(sv_tracks_features(t, 2, f) == SV_ERROR_INVALID_ARGUMENT);
  CHECK(sv_tracks_statistics(t, st) == SV_OK);
  CHECK(st[0] == 5 && st[1] == 3 && st[2] == 1 && st[3] == 0 && st[4] == 0 && st[5] == 2);
  sv_tracks_destroy(t);
  CHECK(sv_build_tracks(ctx, 7, view, 5, matches, 3, &t) == SV_OK && sv_tracks_count(t) == 1);
  sv_tracks_destroy(t);
  t = NULL;
  CHECK(sv_build_tracks(ctx, 7, view, 1, same_view, 2, &t) == SV_ERROR_INVALID_ARGUMENT);
  CHECK(t == NULL && strlen(sv_context_last_error(ctx)) > 0);
  CHECK(sv_build_tracks(ctx, 7, view, 1, out_of_range, 2, &t) == SV_ERROR_INVALID_ARGUMENT);
  CHECK(sv_build_tracks(ctx, 7, view, 5, matches, 1, &t) == SV_ERROR_INVALID_ARGUMENT);
  CHECK(sv_build_tracks(ctx, 7, NULL, 5, matches, 2, &t) == SV_ERROR_INVALID_ARGUMENT);
  CHECK(sv_tracks_count(NULL) == 0 && sv_tracks_statistics(NULL, st) == SV_ERROR_INVALID_ARGUMENT);
  sv_tracks_destroy(NULL);
  sv_context_destroy(ctx);
}

int main(int argc, char **argv) {
  char scratch[] = "/tmp/stratview_c_api_test.XXXXXX";
  const char *dir = argc > 1 ? argv[1] : mkdtemp(scratch);
  if (!dir) {
    perror("mkdtemp");
    return 1;
  }
  test_version_and_context();
  test_fundamental();
  test_six_points();
  test_absolute_pose();
  test_upgrade();
  test_quasi_affine();
  test_colmap_bad_input(dir);
  test_canonical_forms();
  test_invariants_with_covariance();
  test_transfer();
  test_tracks();
  test_index(dir);
  test_space_index();
  test_colmap_model_and_database(dir);
  if (argc <= 1) printf("C API: files written to %s\n", dir);
  if (failures)
    fprintf(stderr, "%d check(s) failed\n", failures);
  else
    printf("C API: all checks passed\n");
  return failures ? 1 : 0;
}
