/* Example: a C program using the installed library through pkg-config —
 *   cc -std=c99 upgrade.c $(pkg-config --cflags --libs stratview) -lm
 * Five views of 30 points by cameras with f = 700, seen in a projective frame (P H⁻¹, H X with
 * H = [I 0; aᵀ 1]); sv_upgrade recovers the metric cameras and K. */
#include <math.h>
#include <stdio.h>
#include <stratview/stratview.h>

int main(void) {
  enum { V = 5, N = 30 };
  static double cams[12 * V], pts[3 * N], obs[4 * V * N];
  const double a[3] = {0.02, 0.01, -0.03};
  sv_context *ctx = sv_context_create();
  sv_upgrade_result *res = NULL;
  double K[9];
  int v, p, r, rc;
  for (p = 0; p < N; ++p) {
    const double X[3] = {sin(1.3 * p), cos(2.1 * p), sin(0.7 * p + 1.0)};
    const double w = a[0] * X[0] + a[1] * X[1] + a[2] * X[2] + 1.0;
    for (r = 0; r < 3; ++r) pts[3 * p + r] = X[r] / w;
    for (v = 0; v < V; ++v) {
      /* Camera v: rotation by 0.25·v about the unit axis k (Rodrigues), centre 6 units back. */
      const double th = 0.25 * v, c = cos(th), s = sin(th), u = 1.0 - c;
      const double n = sqrt(0.2 * 0.2 + 1.0 + (0.1 * v) * (0.1 * v));
      const double k[3] = {0.2 / n, 1.0 / n, 0.1 * v / n};
      const double R[9] = {
          c + k[0] * k[0] * u,        k[0] * k[1] * u - k[2] * s, k[0] * k[2] * u + k[1] * s,
          k[1] * k[0] * u + k[2] * s, c + k[1] * k[1] * u,        k[1] * k[2] * u - k[0] * s,
          k[2] * k[0] * u - k[1] * s, k[2] * k[1] * u + k[0] * s, c + k[2] * k[2] * u};
      const double t[3] = {0.1 * v, -0.05 * v, 6.0};
      double y[3];
      for (r = 0; r < 3; ++r)
        y[r] = R[3 * r] * X[0] + R[3 * r + 1] * X[1] + R[3 * r + 2] * X[2] + t[r];
      obs[4 * (v * N + p)] = v, obs[4 * (v * N + p) + 1] = p;
      obs[4 * (v * N + p) + 2] = 700 * y[0] / y[2] + 320,
                            obs[4 * (v * N + p) + 3] = 700 * y[1] / y[2] + 240;
      if (p == 0) {
        const double Kc[9] = {700, 0, 320, 0, 700, 240, 0, 0, 1};
        double M[12];
        int i, k;
        for (i = 0; i < 3; ++i)
          for (k = 0; k < 4; ++k)
            M[4 * i + k] = Kc[3 * i] * (k < 3 ? R[k] : t[0]) +
                           Kc[3 * i + 1] * (k < 3 ? R[3 + k] : t[1]) +
                           Kc[3 * i + 2] * (k < 3 ? R[6 + k] : t[2]);
        for (i = 0; i < 3; ++i) {
          for (k = 0; k < 3; ++k) cams[12 * v + 4 * i + k] = M[4 * i + k] - M[4 * i + 3] * a[k];
          cams[12 * v + 4 * i + 3] = M[4 * i + 3];
        }
      }
    }
  }
  rc = sv_upgrade(ctx, V, cams, N, pts, V * N, obs, NULL, &res);
  if (rc != SV_OK) {
    fprintf(stderr, "sv_upgrade: %s\n", sv_context_last_error(ctx));
    return 1;
  }
  if (sv_upgrade_result_status(res) != SV_STATUS_OK ||
      sv_upgrade_result_camera(res, 0, NULL, K) != SV_OK) {
    fprintf(stderr, "not upgraded: %s\n", sv_upgrade_result_reason(res));
    return 1;
  }
  printf("stratview %s: f = %.6f, %.6f, principal point = %.6f, %.6f\n", sv_version(), K[0], K[4],
         K[2], K[5]);
  rc = fabs(K[0] - 700) < 1e-3 && fabs(K[4] - 700) < 1e-3 ? 0 : 1;
  sv_upgrade_result_destroy(res);
  sv_context_destroy(ctx);
  return rc;
}
