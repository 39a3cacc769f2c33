/* isodesign batch driver of one robot's dynamics.

   Included after the CasADi-generated joint_space and a definition of ISO_N (the joint
   count), so both are compiled as one translation unit. For each configuration it evaluates
   joint_space and, for 6-joint arms, turns the flat output into the operational terms at
   once (R = A J^-1, g, the velocity forms, the conditioning of J), so no (N, K)
   intermediate is formed, and on request the extreme eigenvalues of the weighted forms,
   while they are still in cache (the same kernel as the stand-alone eigenvalue range). */
#include <math.h>
#include <stdlib.h>

#include "eigenvalue_range.c"
#include "iso_parallel.h"

#define ISO_M 6
#define ISO_P (4 * ISO_N + 1)
#define ISO_J (ISO_N * ISO_N)
#define ISO_G (ISO_J + ISO_M * ISO_N)
#define ISO_GAMMA (ISO_G + ISO_N)
#define ISO_H (ISO_GAMMA + ISO_N * ISO_N * ISO_N)
#define ISO_K (ISO_H + ISO_M * ISO_N * ISO_N)
#define ISO_MAX_ARGS 16

/* One Jacobi rotation of columns i and j (rows of a are the columns of the matrix), unless
   they are already orthogonal to 1e-15 relative to their norms (tested on squares, so
   without a square root); 1 if it rotated. */
static inline int iso_orthogonalise(double (*a)[ISO_M], double* norm, int i, int j) {
  double gamma = 0, zeta, t, c, s;
  int k;
  for (k = 0; k < ISO_M; ++k) gamma += a[i][k] * a[j][k];
  if (gamma * gamma <= 1e-30 * norm[i] * norm[j]) return 0;
  zeta = (norm[j] - norm[i]) / (2.0 * gamma);
  t = (zeta >= 0 ? 1.0 : -1.0) / (fabs(zeta) + sqrt(1.0 + zeta * zeta));
  c = 1.0 / sqrt(1.0 + t * t);
  s = c * t;
  for (k = 0; k < ISO_M; ++k) {
    double x = a[i][k], y = a[j][k];
    a[i][k] = c * x - s * y;
    a[j][k] = s * x + c * y;
  }
  norm[i] -= t * gamma;
  norm[j] += t * gamma;
  return 1;
}

/* One-sided (Hestenes) Jacobi: sigma_min / sigma_max of the 6 x n row-major matrix m.
   Each sweep visits the column pairs in round-robin order (the circle method: every round
   rotates disjoint pairs, which the processor overlaps); column norms are updated through
   each rotation and recomputed at the end. */
static double iso_conditioning(const double* m) {
  enum { SLOTS = ISO_N + (ISO_N & 1) }; /* an odd n plays a bye: slot n is no column */
  double a[ISO_N][ISO_M], norm[ISO_N];
  int slot[SLOTS];
  int i, j, k, sweep, round;
  for (j = 0; j < ISO_N; ++j) {
    norm[j] = 0;
    for (i = 0; i < ISO_M; ++i) {
      a[j][i] = m[i * ISO_N + j];
      norm[j] += a[j][i] * a[j][i];
    }
  }
  for (sweep = 0; sweep < 30; ++sweep) {
    int rotated = 0;
    for (k = 0; k < SLOTS; ++k) slot[k] = k;
    for (round = 0; round < SLOTS - 1; ++round) {
      int first;
      for (k = 0; k < SLOTS / 2; ++k) {
        i = slot[k];
        j = slot[SLOTS - 1 - k];
        if (i < ISO_N && j < ISO_N) rotated |= iso_orthogonalise(a, norm, i, j);
      }
      first = slot[SLOTS - 1]; /* slot 0 stays, the others turn by one */
      for (k = SLOTS - 1; k > 1; --k) slot[k] = slot[k - 1];
      slot[1] = first;
    }
    if (!rotated) break;
  }
  {
    double smin = INFINITY, smax = 0.0;
    for (j = 0; j < ISO_N; ++j) {
      double value = 0;
      for (k = 0; k < ISO_M; ++k) value += a[j][k] * a[j][k];
      value = sqrt(value);
      if (value < smin) smin = value;
      if (value > smax) smax = value;
    }
    return smax > 0.0 ? smin / smax : 0.0;
  }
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

/* R = A J^-1, g, Mhat_i = J^-T [Gamma_i - sum_l R_il sym(H_l)] J^-1 from one flat output. */
static void iso_operational(const double* flat, double tolerance, double* refl, double* grav,
                            double* forms, double* cond, unsigned char* singular) {
  double inv[ISO_M * ISO_M], sym[ISO_M][ISO_N][ISO_N], inner[ISO_N][ISO_N], half[ISO_N][ISO_M];
  int i, j, k, l, a, b;
  *cond = iso_conditioning(flat + ISO_J);
  *singular = !(*cond >= tolerance) || iso_invert(flat + ISO_J, inv);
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

typedef struct {
  const double* q;
  const double* p;
  const double* scale;
  double tolerance;
  double *flat, *refl, *grav, *forms, *cond, *lowest, *highest;
  unsigned char* singular;
} iso_batch;

/* Extreme eigenvalues of the n forms of one configuration, each scaled to
   form[a][b] * (scale[a] * scale[b]) first unless scale is NULL; NaN if singular. */
static void iso_form_range(const double* forms, const double* scale, int singular,
                           double* lowest, double* highest) {
  double weighted[ISO_N * ISO_M * ISO_M];
  int i, a, b;
  if (singular) {
    for (i = 0; i < ISO_N; ++i) lowest[i] = highest[i] = NAN;
    return;
  }
  if (scale) {
    for (i = 0; i < ISO_N; ++i)
      for (a = 0; a < ISO_M; ++a)
        for (b = 0; b < ISO_M; ++b)
          weighted[(i * ISO_M + a) * ISO_M + b] =
              forms[(i * ISO_M + a) * ISO_M + b] * (scale[a] * scale[b]);
    forms = weighted;
  }
  for (i = 0; i < ISO_N; i += ISO_EIGEN_GROUP) {
    int size = ISO_N - i < ISO_EIGEN_GROUP ? ISO_N - i : ISO_EIGEN_GROUP;
    iso_range_group(forms + i * ISO_M * ISO_M, ISO_M, size, lowest + i, highest + i);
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
    if (t->refl) {
      double* forms = t->forms + k * ISO_N * ISO_M * ISO_M;
      iso_operational(out, t->tolerance, t->refl + k * ISO_N * ISO_M, t->grav + k * ISO_N,
                      forms, t->cond + k, t->singular + k);
      if (t->lowest)
        iso_form_range(forms, t->scale, t->singular[k], t->lowest + k * ISO_N,
                       t->highest + k * ISO_N);
    }
  }
  free(iw);
  free(w);
  return status;
}

/* Evaluate count configurations on threads. With flat: the joint_space rows (count x K);
   with refl/grav/forms/cond/singular (n == 6 only): the operational terms; with
   lowest/highest as well (count x n), the forms' extreme eigenvalues, scaled by scale (6
   values, or NULL for none). 0 on success. */
CASADI_SYMBOL_EXPORT int isodesign_batch(const double* q, const double* p, long count,
                                         double tolerance, double* flat, double* refl,
                                         double* grav, double* forms, double* cond,
                                         unsigned char* singular, const double* scale,
                                         double* lowest, double* highest, int threads) {
  iso_batch batch;
  batch.q = q;
  batch.p = p;
  batch.scale = scale;
  batch.lowest = lowest;
  batch.highest = highest;
  batch.tolerance = tolerance;
  batch.flat = flat;
  batch.refl = refl;
  batch.grav = grav;
  batch.forms = forms;
  batch.cond = cond;
  batch.singular = singular;
  return iso_parallel_for(iso_batch_slice, &batch, count, threads, 64) != 0;
}
