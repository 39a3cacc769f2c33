/* isodesign batch driver of one robot's dynamics.

   Included after the CasADi-generated joint_space and a definition of ISO_N (the joint
   count), so both are compiled as one translation unit. For each configuration it evaluates
   joint_space and, for 6-joint arms, turns the flat output into the operational terms at
   once (R = A J^-1, g, the velocity forms, the conditioning of J), so no (N, K)
   intermediate is formed, and on request bounds on the extreme eigenvalues of the weighted
   forms, while they are still in cache (the same bounds as the stand-alone kernel). */
#include <math.h>
#include <stdlib.h>

#include "eigenvalue_range.c"
#include "singular_value_range.c"
#include "iso_parallel.h"

#define ISO_M 6
#define ISO_P (4 * ISO_N + 1)
#define ISO_J (ISO_N * ISO_N)
#define ISO_G (ISO_J + ISO_M * ISO_N)
#define ISO_GAMMA (ISO_G + ISO_N)
#define ISO_H (ISO_GAMMA + ISO_N * ISO_N * ISO_N)
#define ISO_K (ISO_H + ISO_M * ISO_N * ISO_N)
#define ISO_MAX_ARGS 16

/* sigma_min / sigma_max of the row-major 6 x n Jacobian (n <= 6 here: the operational path is
   for square J), by the package's one one-sided Jacobi kernel (singular_value_range.c); 0 for a
   zero matrix, NaN for a non-finite entry. */
static double iso_conditioning(const double* m) {
  double lo, hi;
  iso_singular_group(m, ISO_M, ISO_N, 1, &lo, &hi);
  return hi > 0.0 ? lo / hi : (hi == 0.0 ? 0.0 : NAN);
}

/* Gauss-Jordan inverse with partial pivoting of the row-major 6 x 6 m; 1 if singular. The
   compiled twin of isodesign.dynamics.operational.task_inverse (J^-1), the one NumPy inverse. */
static int iso_invert(const double* m, double* inv) {
  double a[ISO_M][2 * ISO_M];
  int i, j, c, r;
  for (i = 0; i < ISO_M; ++i)
    for (j = 0; j < ISO_M; ++j) {
      a[i][j] = m[i * ISO_M + j];
      a[i][ISO_M + j] = i == j;
    }
  for (c = 0; c < ISO_M; ++c) {
    int pivot = c;
    double d;
    for (r = c + 1; r < ISO_M; ++r)
      if (fabs(a[r][c]) > fabs(a[pivot][c])) pivot = r;
    if (a[pivot][c] == 0.0) return 1;
    if (pivot != c)
      for (j = 0; j < 2 * ISO_M; ++j) {
        double x = a[c][j];
        a[c][j] = a[pivot][j];
        a[pivot][j] = x;
      }
    d = 1.0 / a[c][c];
    for (j = 0; j < 2 * ISO_M; ++j) a[c][j] *= d;
    for (r = 0; r < ISO_M; ++r) {
      double f = a[r][c];
      if (r == c || f == 0.0) continue;
      for (j = 0; j < 2 * ISO_M; ++j) a[r][j] -= f * a[c][j];
    }
  }
  for (i = 0; i < ISO_M; ++i)
    for (j = 0; j < ISO_M; ++j) inv[i * ISO_M + j] = a[i][ISO_M + j];
  return 0;
}

/* A lower bound on sigma_min / sigma_max of the 6 x 6 J from its inverse:
   1 / (|J|_F |J^-1|_F) <= 1 / (|J|_2 |J^-1|_2). */
static double iso_conditioning_floor(const double* m, const double* inv) {
  double norm = 0.0, inverse = 0.0;
  int i;
  for (i = 0; i < ISO_M * ISO_M; ++i) {
    norm += m[i] * m[i];
    inverse += inv[i] * inv[i];
  }
  return 1.0 / sqrt(norm * inverse);
}

/* R = A J^-1, g, Mhat_i = J^-T [Gamma_i - sum_l R_il sym(H_l)] J^-1 from one flat output.
   With test_only, the conditioning of J is computed only where the floor of
   iso_conditioning_floor, halved for the rounding of the inverse, cannot show it above the
   tolerance (NaN elsewhere): the singular flags are the same. */
static void iso_operational(const double* flat, double tolerance, int test_only, double* refl,
                            double* grav, double* forms, double* cond, unsigned char* singular) {
  double inv[ISO_M * ISO_M], sym[ISO_M][ISO_N][ISO_N], inner[ISO_N][ISO_N], half[ISO_N][ISO_M];
  int i, j, k, l, a, b, failed = iso_invert(flat + ISO_J, inv);
  if (test_only && !failed && 0.5 * iso_conditioning_floor(flat + ISO_J, inv) >= tolerance) {
    *cond = NAN;
    *singular = 0;
  } else {
    *cond = iso_conditioning(flat + ISO_J);
    *singular = !(*cond >= tolerance) || failed;
  }
  if (*singular) {
    for (i = 0; i < ISO_N * ISO_M; ++i) refl[i] = NAN;
    for (i = 0; i < ISO_N; ++i) grav[i] = NAN;
    for (i = 0; i < ISO_N * ISO_M * ISO_M; ++i) forms[i] = NAN;
    return;
  }
  for (i = 0; i < ISO_N; ++i) {
    grav[i] = flat[ISO_G + i];
    for (j = 0; j < ISO_M; ++j) {
      double sum = 0;
      for (k = 0; k < ISO_N; ++k) sum += flat[i * ISO_N + k] * inv[k * ISO_M + j];
      refl[i * ISO_M + j] = sum;
    }
  }
  for (l = 0; l < ISO_M; ++l)
    for (j = 0; j < ISO_N; ++j)
      for (k = 0; k < ISO_N; ++k)
        sym[l][j][k] = 0.5 * (flat[ISO_H + (l * ISO_N + j) * ISO_N + k]
                              + flat[ISO_H + (l * ISO_N + k) * ISO_N + j]);
  for (i = 0; i < ISO_N; ++i) {
    double* form = forms + i * ISO_M * ISO_M;
    for (j = 0; j < ISO_N; ++j)
      for (k = 0; k < ISO_N; ++k) {
        double sum = flat[ISO_GAMMA + (i * ISO_N + j) * ISO_N + k];
        for (l = 0; l < ISO_M; ++l) sum -= refl[i * ISO_M + l] * sym[l][j][k];
        inner[j][k] = sum;
      }
    for (j = 0; j < ISO_N; ++j)
      for (b = 0; b < ISO_M; ++b) {
        double sum = 0;
        for (k = 0; k < ISO_N; ++k) sum += inner[j][k] * inv[k * ISO_M + b];
        half[j][b] = sum;
      }
    for (a = 0; a < ISO_M; ++a)
      for (b = a; b < ISO_M; ++b) {
        double x = 0, y = 0;
        for (j = 0; j < ISO_N; ++j) {
          x += inv[j * ISO_M + a] * half[j][b];
          y += inv[j * ISO_M + b] * half[j][a];
        }
        form[a * ISO_M + b] = form[b * ISO_M + a] = 0.5 * (x + y);
      }
  }
}

/* Per joint i, the statics of one flat output, finite at singular configurations too (no
   inverse): g_i and the norms of the linear and angular parts of the Jacobian's column i, summed
   in row order as NumPy's row norms. */
static void iso_statics(const double* flat, double* statics) {
  int i, r;
  for (i = 0; i < ISO_N; ++i) {
    double linear = 0.0, angular = 0.0;
    for (r = 0; r < 3; ++r) {
      double v = flat[ISO_J + r * ISO_N + i], w = flat[ISO_J + (r + 3) * ISO_N + i];
      linear += v * v;
      angular += w * w;
    }
    statics[3 * i] = flat[ISO_G + i];
    statics[3 * i + 1] = sqrt(linear);
    statics[3 * i + 2] = sqrt(angular);
  }
}

typedef struct {
  const double* q;
  const double* p;
  const double* scale;
  double tolerance;
  int test_only;
  double *flat, *refl, *grav, *forms, *cond, *bounds, *statics;
  unsigned char* singular;
} iso_batch;

/* iso_eigen_bounds of the n forms of one configuration, each weighted to
   form[a][b] * (scale[a] * scale[b]) unless scale is NULL: 4 values per form, NaN if singular. */
static void iso_form_bounds(const double* forms, const double* scale, int singular,
                            double* bounds) {
  int i;
  for (i = 0; i < ISO_N; ++i) {
    if (singular)
      bounds[4 * i] = bounds[4 * i + 1] = bounds[4 * i + 2] = bounds[4 * i + 3] = NAN;
    else
      iso_eigen_bounds(forms + i * ISO_M * ISO_M, ISO_M, scale, bounds + 4 * i);
  }
}

/* Configurations [start, stop) of one batch; 0 on success. */
static long iso_batch_slice(void* context, long start, long stop) {
  iso_batch* t = (iso_batch*)context;
  casadi_int n_arg, n_res, n_iw, n_w;
  const casadi_real* arg[ISO_MAX_ARGS];
  casadi_real* res[ISO_MAX_ARGS];
  casadi_int* iw;
  casadi_real* w;
  double local[ISO_K];
  long k, status = 0;
  joint_space_work(&n_arg, &n_res, &n_iw, &n_w);
  if (n_arg > ISO_MAX_ARGS || n_res > ISO_MAX_ARGS) return 2;
  iw = (casadi_int*)malloc(sizeof(casadi_int) * (n_iw + 1));
  w = (casadi_real*)malloc(sizeof(casadi_real) * (n_w + 1));
  arg[1] = t->p;
  for (k = start; k < stop; ++k) {
    double* out = t->flat ? t->flat + k * ISO_K : local;
    arg[0] = t->q + k * ISO_N;
    res[0] = out;
    if (joint_space(arg, res, iw, w, 0)) {
      status = 1;
      break;
    }
    if (t->statics) iso_statics(out, t->statics + k * ISO_N * 3);
    if (t->refl) {
      double* forms = t->forms + k * ISO_N * ISO_M * ISO_M;
      iso_operational(out, t->tolerance, t->test_only, t->refl + k * ISO_N * ISO_M,
                      t->grav + k * ISO_N, forms, t->cond + k, t->singular + k);
      if (t->bounds)
        iso_form_bounds(forms, t->scale, t->singular[k], t->bounds + k * ISO_N * 4);
    }
  }
  free(iw);
  free(w);
  return status;
}

/* Evaluate count configurations on threads. With flat: the joint_space rows (count x K);
   with refl/grav/forms/cond/singular (n == 6 only): the operational terms (with test_only,
   cond only where the singularity test needs it); with bounds as well (count x n x 4),
   bounds on the forms' extreme eigenvalues, weighted by scale (6 values, or NULL for none);
   with statics (count x n x 3), iso_statics of every configuration. 0 on success. */
CASADI_SYMBOL_EXPORT int isodesign_batch(const double* q, const double* p, long count,
                                         double tolerance, int test_only, double* flat,
                                         double* refl,
                                         double* grav, double* forms, double* cond,
                                         unsigned char* singular, const double* scale,
                                         double* bounds, double* statics, int threads) {
  iso_batch batch;
  batch.q = q;
  batch.p = p;
  batch.scale = scale;
  batch.bounds = bounds;
  batch.tolerance = tolerance;
  batch.test_only = test_only;
  batch.flat = flat;
  batch.refl = refl;
  batch.grav = grav;
  batch.forms = forms;
  batch.cond = cond;
  batch.singular = singular;
  batch.statics = statics;
  return iso_parallel_for(iso_batch_slice, &batch, count, threads, 64) != 0;
}
