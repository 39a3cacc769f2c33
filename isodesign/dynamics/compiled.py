"""Compiled, cached, batched evaluation of the joint-space terms, and the one-call fast path.

The ``joint_space`` CasADi function (A, J, g, Gamma, H; METHOD.md "Evaluating it fast") is
generated as C, compiled with ``gcc -O3 -shared`` into a cache directory
(``$ISODESIGN_CACHE_DIR``, else ``~/.cache/isodesign``) and loaded with ``casadi.external``.
The file name is a hash of what the code depends on — the robot's geometry and inertia
constants, the casadi version, the compiler flags — and *not* of the torque bounds or of any
value that is an entry of ``p`` (rotor inertias, gear ratios, masses), so design variants
share one binary. Files are written to a temporary name and renamed, and a lock file keeps
concurrent workers from compiling the same library twice, so no worker ever loads a
half-written library.

Appended to the generated code, a small C driver (:data:`KERNEL_SOURCE`) loops over the
configurations on POSIX threads (called through ``ctypes``, which releases the GIL) and, for
6-joint arms, turns each configuration's joint-space terms into the operational terms at once
(Gauss-Jordan inverse with partial pivoting, one-sided Jacobi singular values of ``J``, the
velocity forms), so no (N, K) intermediate array is formed. Without a compiler, the
interpreted function is ``map``-ped over chunks on threads with NumPy buffers handed to CasADi
without copies, and the operational terms come from NumPy. :func:`eigenvalue_range` and
:func:`singular_value_range` are the same idea for the eigenvalue extremes of stacks of small
symmetric matrices and the singular value extremes of stacks of small tall ones.
"""

from __future__ import annotations

import contextlib
import ctypes
import fcntl
import hashlib
import os
import platform
import shutil
import subprocess
import tempfile
import threading
import warnings
import weakref
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path

import casadi as ca
import numpy as np

from isodesign.description.robot import FloatArray, RobotDescription
from isodesign.dynamics.operational import operational_terms
from isodesign.dynamics.parameters import DesignParameters, nominal_parameters
from isodesign.dynamics.symbolic import (
    OPERATIONAL_DOF,
    build_symbolic_model,
    split_joint_space,
    structure_key,
)
from isodesign.dynamics.terms import SINGULARITY_TOLERANCE, JointSpaceTerms, OperationalTerms
from isodesign.errors import ConfigError, ModelError

CACHE_ENV = "ISODESIGN_CACHE_DIR"
COMPILER_FLAGS = ("-O3", "-fno-math-errno", "-shared", "-fPIC", "-pthread")
CHUNK = 4096
"""Configurations per mapped call: bounds the working memory (about 17 MB for 6 joints)."""
THREADS_ENV = "ISODESIGN_THREADS"


def default_threads() -> int:
    """Threads per batched call: ``$ISODESIGN_THREADS``, else ``$OMP_NUM_THREADS`` (so worker
    processes started with one BLAS thread also run the dynamics on one), else up to 2 CPUs."""
    for name in (THREADS_ENV, "OMP_NUM_THREADS"):
        value = os.environ.get(name, "")
        if value.strip().isdigit() and int(value) > 0:
            return int(value)
    return max(1, min(2, os.cpu_count() or 1))


KERNEL_SOURCE = r"""
/* isodesign batch driver, appended to the CasADi-generated joint_space. */
#include <math.h>
#include <pthread.h>
#include <stdlib.h>

#define ISO_M 6
#define ISO_P (4 * ISO_N + 1)
#define ISO_J (ISO_N * ISO_N)
#define ISO_G (ISO_J + ISO_M * ISO_N)
#define ISO_GAMMA (ISO_G + ISO_N)
#define ISO_H (ISO_GAMMA + ISO_N * ISO_N * ISO_N)
#define ISO_K (ISO_H + ISO_M * ISO_N * ISO_N)
#define ISO_MAX_ARGS 16

/* One-sided (Hestenes) Jacobi: sigma_min / sigma_max of the 6 x n row-major matrix m.
   Column norms are updated through each rotation and recomputed at the end. */
static double iso_conditioning(const double* m) {
  double a[ISO_N][ISO_M], norm[ISO_N];
  int i, j, k, sweep;
  for (j = 0; j < ISO_N; ++j) {
    norm[j] = 0;
    for (i = 0; i < ISO_M; ++i) {
      a[j][i] = m[i * ISO_N + j];
      norm[j] += a[j][i] * a[j][i];
    }
  }
  for (sweep = 0; sweep < 30; ++sweep) {
    int rotated = 0;
    for (i = 0; i < ISO_N - 1; ++i)
      for (j = i + 1; j < ISO_N; ++j) {
        double gamma = 0, zeta, t, c, s;
        for (k = 0; k < ISO_M; ++k) gamma += a[i][k] * a[j][k];
        if (gamma == 0.0 || fabs(gamma) <= 1e-15 * sqrt(norm[i] * norm[j])) continue;
        rotated = 1;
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

/* Gauss-Jordan inverse with partial pivoting of the row-major 6 x 6 m; 1 if singular. */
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
  long start, stop;
  double tolerance;
  double *flat, *refl, *grav, *forms, *cond;
  unsigned char* singular;
  int status;
} iso_task;

static void* iso_worker(void* data) {
  iso_task* t = (iso_task*)data;
  casadi_int n_arg, n_res, n_iw, n_w;
  const casadi_real* arg[ISO_MAX_ARGS];
  casadi_real* res[ISO_MAX_ARGS];
  casadi_int* iw;
  casadi_real* w;
  double local[ISO_K];
  long k;
  joint_space_work(&n_arg, &n_res, &n_iw, &n_w);
  if (n_arg > ISO_MAX_ARGS || n_res > ISO_MAX_ARGS) { t->status = 2; return 0; }
  iw = (casadi_int*)malloc(sizeof(casadi_int) * (n_iw + 1));
  w = (casadi_real*)malloc(sizeof(casadi_real) * (n_w + 1));
  arg[1] = t->p;
  for (k = t->start; k < t->stop; ++k) {
    double* out = t->flat ? t->flat + k * ISO_K : local;
    arg[0] = t->q + k * ISO_N;
    res[0] = out;
    if (joint_space(arg, res, iw, w, 0)) { t->status = 1; break; }
    if (t->refl)
      iso_operational(out, t->tolerance, t->refl + k * ISO_N * ISO_M, t->grav + k * ISO_N,
                      t->forms + k * ISO_N * ISO_M * ISO_M, t->cond + k, t->singular + k);
  }
  free(iw);
  free(w);
  return 0;
}

/* Evaluate count configurations on threads. With flat: the joint_space rows (count x K);
   with refl/grav/forms/cond/singular (n == 6 only): the operational terms. 0 on success. */
CASADI_SYMBOL_EXPORT int isodesign_batch(const double* q, const double* p, long count,
                                         double tolerance, double* flat, double* refl,
                                         double* grav, double* forms, double* cond,
                                         unsigned char* singular, int threads) {
  iso_task tasks[64];
  pthread_t handles[64];
  int created[64];
  int i, status = 0;
  if (threads < 1) threads = 1;
  if (threads > 64) threads = 64;
  if (count < 64 * threads) threads = 1;
  for (i = 0; i < threads; ++i) {
    iso_task* t = &tasks[i];
    t->q = q; t->p = p; t->tolerance = tolerance;
    t->flat = flat; t->refl = refl; t->grav = grav; t->forms = forms; t->cond = cond;
    t->singular = singular; t->status = 0;
    t->start = count * i / threads;
    t->stop = count * (i + 1) / threads;
  }
  for (i = 1; i < threads; ++i)
    created[i] = pthread_create(&handles[i], 0, iso_worker, &tasks[i]) == 0;
  iso_worker(&tasks[0]);
  for (i = 1; i < threads; ++i) {
    if (created[i])
      pthread_join(handles[i], 0);
    else
      iso_worker(&tasks[i]);
  }
  for (i = 0; i < threads; ++i)
    if (tasks[i].status) status = tasks[i].status;
  return status;
}
"""

_warned_fallback = False


LINALG_SOURCE = r"""
/* isodesign batched symmetric eigenvalue range: Householder tridiagonalisation + implicit QL. */
#include <float.h>
#include <math.h>
#include <pthread.h>

static void iso_range(const double* m, int n, double* lo, double* hi) {
  double a[n][n], d[n], e[n];
  int i, j, k, l, iter;
  for (i = 0; i < n; ++i)
    for (j = 0; j < n; ++j) a[i][j] = m[i * n + j];
  for (i = n - 1; i > 0; --i) {
    double h = 0.0, scale = 0.0;
    l = i - 1;
    if (l > 0) {
      for (k = 0; k <= l; ++k) scale += fabs(a[i][k]);
      if (scale == 0.0) {
        e[i] = a[i][l];
      } else {
        double f, g, hh;
        for (k = 0; k <= l; ++k) {
          a[i][k] /= scale;
          h += a[i][k] * a[i][k];
        }
        f = a[i][l];
        g = f >= 0.0 ? -sqrt(h) : sqrt(h);
        e[i] = scale * g;
        h -= f * g;
        a[i][l] = f - g;
        f = 0.0;
        for (j = 0; j <= l; ++j) {
          g = 0.0;
          for (k = 0; k <= j; ++k) g += a[j][k] * a[i][k];
          for (k = j + 1; k <= l; ++k) g += a[k][j] * a[i][k];
          e[j] = g / h;
          f += e[j] * a[i][j];
        }
        hh = f / (h + h);
        for (j = 0; j <= l; ++j) {
          f = a[i][j];
          e[j] = g = e[j] - hh * f;
          for (k = 0; k <= j; ++k) a[j][k] -= f * e[k] + g * a[i][k];
        }
      }
    } else {
      e[i] = a[i][l];
    }
  }
  for (i = 0; i < n; ++i) d[i] = a[i][i];
  for (i = 1; i < n; ++i) e[i - 1] = e[i];
  e[n - 1] = 0.0;
  for (l = 0; l < n; ++l) {
    int mm;
    iter = 0;
    do {
      for (mm = l; mm < n - 1; ++mm) {
        double dd = fabs(d[mm]) + fabs(d[mm + 1]);
        if (fabs(e[mm]) <= DBL_EPSILON * dd) break;
      }
      if (mm != l) {
        double g, r, s, c, p, f, b;
        int underflow = 0;
        if (iter++ == 60) break;
        g = (d[l + 1] - d[l]) / (2.0 * e[l]);
        r = sqrt(g * g + 1.0);
        g = d[mm] - d[l] + e[l] / (g + (g >= 0.0 ? r : -r));
        s = c = 1.0;
        p = 0.0;
        for (i = mm - 1; i >= l; --i) {
          f = s * e[i];
          b = c * e[i];
          e[i + 1] = r = sqrt(f * f + g * g);
          if (r == 0.0) {
            d[i + 1] -= p;
            e[mm] = 0.0;
            underflow = 1;
            break;
          }
          s = f / r;
          c = g / r;
          g = d[i + 1] - p;
          r = (d[i] - g) * s + 2.0 * c * b;
          d[i + 1] = g + (p = s * r);
          g = c * r - b;
        }
        if (underflow) continue;
        d[l] -= p;
        e[l] = g;
        e[mm] = 0.0;
      }
    } while (mm != l);
  }
  *lo = *hi = d[0];
  for (i = 1; i < n; ++i) {
    if (d[i] < *lo) *lo = d[i];
    if (d[i] > *hi) *hi = d[i];
  }
}

typedef struct { const double* m; long start, stop; int n; double *lo, *hi; } iso_range_task;

static void* iso_range_worker(void* data) {
  iso_range_task* t = (iso_range_task*)data;
  long k;
  for (k = t->start; k < t->stop; ++k)
    iso_range(t->m + k * t->n * t->n, t->n, t->lo + k, t->hi + k);
  return 0;
}

int isodesign_eigenvalue_range(const double* m, long count, int n, double* lo, double* hi,
                               int threads) {
  iso_range_task tasks[64];
  pthread_t handles[64];
  int created[64];
  int i;
  if (threads < 1) threads = 1;
  if (threads > 64) threads = 64;
  if (count < 256 * threads) threads = 1;
  for (i = 0; i < threads; ++i) {
    tasks[i].m = m; tasks[i].n = n; tasks[i].lo = lo; tasks[i].hi = hi;
    tasks[i].start = count * i / threads;
    tasks[i].stop = count * (i + 1) / threads;
  }
  for (i = 1; i < threads; ++i)
    created[i] = pthread_create(&handles[i], 0, iso_range_worker, &tasks[i]) == 0;
  iso_range_worker(&tasks[0]);
  for (i = 1; i < threads; ++i) {
    if (created[i])
      pthread_join(handles[i], 0);
    else
      iso_range_worker(&tasks[i]);
  }
  return 0;
}

/* isodesign batched singular value range: one-sided (Hestenes) Jacobi, m x k, m >= k. */
#define ISO_SV_ROWS 64
#define ISO_SV_COLUMNS 6
#define ISO_SV_SWEEPS 60

/* Smallest and largest singular values of the row-major m x k matrix x. Column pairs are
   rotated until each pair is orthogonal to m * eps relative to its norms; the column norms are
   then the singular values (no Gram matrix is formed, so small ones keep their accuracy, and
   are to full relative precision when the ill-conditioning is in the column scaling). The
   matrix is first scaled by a power of two (exactly) so that no square over- or underflows
   needlessly. Returns 1, with NaN extremes, if x has a non-finite entry. */
static int iso_singular(const double* x, int m, int k, double* lo, double* hi) {
  double a[ISO_SV_COLUMNS][ISO_SV_ROWS], largest = 0.0, unit, tolerance = m * DBL_EPSILON;
  int i, j, r, sweep, exponent;
  for (r = 0; r < m; ++r)
    for (j = 0; j < k; ++j) {
      double v = fabs(x[r * k + j]);
      if (!(v <= DBL_MAX)) {
        *lo = *hi = NAN;
        return 1;
      }
      if (v > largest) largest = v;
    }
  if (largest == 0.0) {
    *lo = *hi = 0.0;
    return 0;
  }
  frexp(largest, &exponent);
  unit = ldexp(1.0, -exponent);
  for (r = 0; r < m; ++r)
    for (j = 0; j < k; ++j) a[j][r] = x[r * k + j] * unit;
  for (sweep = 0; sweep < ISO_SV_SWEEPS; ++sweep) {
    int rotated = 0;
    for (i = 0; i < k - 1; ++i)
      for (j = i + 1; j < k; ++j) {
        double alpha = 0.0, beta = 0.0, gamma = 0.0, zeta, t, c, s;
        for (r = 0; r < m; ++r) {
          alpha += a[i][r] * a[i][r];
          beta += a[j][r] * a[j][r];
          gamma += a[i][r] * a[j][r];
        }
        if (fabs(gamma) <= tolerance * sqrt(alpha) * sqrt(beta)) continue;
        rotated = 1;
        zeta = (beta - alpha) / (2.0 * gamma);
        if (fabs(zeta) < 1e150)
          t = (zeta >= 0.0 ? 1.0 : -1.0) / (fabs(zeta) + sqrt(1.0 + zeta * zeta));
        else
          t = 0.5 / zeta;
        c = 1.0 / sqrt(1.0 + t * t);
        s = c * t;
        for (r = 0; r < m; ++r) {
          double u = a[i][r], w = a[j][r];
          a[i][r] = c * u - s * w;
          a[j][r] = s * u + c * w;
        }
      }
    if (!rotated) break;
  }
  *lo = INFINITY;
  *hi = 0.0;
  for (j = 0; j < k; ++j) {
    double norm = 0.0;
    for (r = 0; r < m; ++r) norm += a[j][r] * a[j][r];
    norm = sqrt(norm);
    if (norm < *lo) *lo = norm;
    if (norm > *hi) *hi = norm;
  }
  *lo = ldexp(*lo, exponent);
  *hi = ldexp(*hi, exponent);
  return 0;
}

typedef struct {
  const double* x;
  long start, stop, bad;
  int m, k;
  double *lo, *hi;
} iso_singular_task;

static void* iso_singular_worker(void* data) {
  iso_singular_task* t = (iso_singular_task*)data;
  long i;
  for (i = t->start; i < t->stop; ++i)
    t->bad += iso_singular(t->x + i * t->m * t->k, t->m, t->k, t->lo + i, t->hi + i);
  return 0;
}

/* Singular value extremes of count row-major m x k matrices (k <= m <= ISO_SV_ROWS,
   1 <= k <= ISO_SV_COLUMNS) on threads. Returns the number of matrices with a non-finite
   entry (their extremes are NaN), or -1 for a shape out of range. */
long isodesign_singular_value_range(const double* x, long count, int m, int k, double* lo,
                                    double* hi, int threads) {
  iso_singular_task tasks[64];
  pthread_t handles[64];
  int created[64];
  int i;
  long bad = 0;
  if (k < 1 || k > ISO_SV_COLUMNS || m < k || m > ISO_SV_ROWS) return -1;
  if (threads < 1) threads = 1;
  if (threads > 64) threads = 64;
  if (count < 256 * threads) threads = 1;
  for (i = 0; i < threads; ++i) {
    tasks[i].x = x; tasks[i].m = m; tasks[i].k = k; tasks[i].lo = lo; tasks[i].hi = hi;
    tasks[i].bad = 0;
    tasks[i].start = count * i / threads;
    tasks[i].stop = count * (i + 1) / threads;
  }
  for (i = 1; i < threads; ++i)
    created[i] = pthread_create(&handles[i], 0, iso_singular_worker, &tasks[i]) == 0;
  iso_singular_worker(&tasks[0]);
  for (i = 1; i < threads; ++i) {
    if (created[i])
      pthread_join(handles[i], 0);
    else
      iso_singular_worker(&tasks[i]);
  }
  for (i = 0; i < threads; ++i) bad += tasks[i].bad;
  return bad;
}
"""


def cache_directory() -> Path:
    """Where compiled libraries live: ``$ISODESIGN_CACHE_DIR`` or ``~/.cache/isodesign``."""
    configured = os.environ.get(CACHE_ENV)
    return Path(configured) if configured else Path.home() / ".cache" / "isodesign"


def _compiler() -> str | None:
    return shutil.which(os.environ.get("CC", "gcc"))


def library_key(robot: RobotDescription, compiler: str) -> str:
    """Cache key of the compiled ``joint_space`` of ``robot`` (see the module docstring)."""
    kernel = hashlib.sha256(KERNEL_SOURCE.encode()).hexdigest()
    text = "|".join(
        (
            structure_key(robot),
            kernel,
            Path(compiler).name,
            " ".join(COMPILER_FLAGS),
            platform.machine(),
        )
    )
    return hashlib.sha256(text.encode()).hexdigest()[:20]


@contextlib.contextmanager
def _compile_lock(target: Path) -> Iterator[None]:
    """An exclusive lock on ``target``'s lock file (other processes wait, then reuse it)."""
    target.parent.mkdir(parents=True, exist_ok=True)
    with open(target.with_suffix(".lock"), "w") as stream:
        fcntl.flock(stream, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(stream, fcntl.LOCK_UN)


def _compile_source(source: str, compiler: str, target: Path) -> None:
    """Compile C ``source`` into the shared library ``target`` (atomically: temp + rename)."""
    target.parent.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(dir=target.parent, prefix=".build-") as build:
        path = Path(build) / "source.c"
        path.write_text(source)
        partial = Path(build) / target.name
        completed = subprocess.run(
            [compiler, *COMPILER_FLAGS, "-o", str(partial), str(path), "-lm"],
            capture_output=True,
            text=True,
            check=False,
        )
        if completed.returncode != 0:
            raise ModelError(f"compiling the dynamics failed: {completed.stderr.strip()[-500:]}")
        os.replace(partial, target)


def _compile(robot: RobotDescription, compiler: str, target: Path) -> None:
    function = build_symbolic_model(robot).joint_space
    with tempfile.TemporaryDirectory(prefix="isodesign-codegen-") as build:
        generator = ca.CodeGenerator("joint_space.c", {"with_header": False})
        generator.add(function)
        generator.generate(build + os.sep)
        generated = (Path(build) / "joint_space.c").read_text()
    source = f"{generated}\n#define ISO_N {robot.dof}\n{KERNEL_SOURCE}"
    _compile_source(source, compiler, target)


def _warn_fallback(reason: str) -> None:
    global _warned_fallback
    if not _warned_fallback:
        warnings.warn(
            f"isodesign: using the interpreted dynamics (slower): {reason}",
            RuntimeWarning,
            stacklevel=3,
        )
        _warned_fallback = True


def load_joint_space(robot: RobotDescription) -> tuple[ca.Function, Path | None]:
    """The compiled ``joint_space`` function (compiling it on a cache miss) and its library.

    Falls back, with one warning per process, to the interpreted function when no C compiler
    is found or compilation fails; the library path is then None.
    """
    compiler = _compiler()
    if compiler is None:
        _warn_fallback("no C compiler found (set CC or install gcc)")
        return build_symbolic_model(robot).joint_space, None
    library = cache_directory() / f"joint_space_{library_key(robot, compiler)}.so"
    if not library.exists():
        try:
            with _compile_lock(library):
                if not library.exists():
                    _compile(robot, compiler, library)
        except (ModelError, OSError) as error:
            _warn_fallback(str(error))
            return build_symbolic_model(robot).joint_space, None
    if library not in _LIBRARIES:
        _LIBRARIES[library] = ca.external("joint_space", str(library))
    return _LIBRARIES[library], library


_LIBRARIES: dict[Path, ca.Function] = {}


def _batch_function(library: Path) -> ctypes._CFuncPtr:
    batch = ctypes.CDLL(str(library)).isodesign_batch
    pointer = ctypes.c_void_p
    batch.restype = ctypes.c_int
    batch.argtypes = [
        pointer,
        pointer,
        ctypes.c_long,
        ctypes.c_double,
        *[pointer] * 6,
        ctypes.c_int,
    ]
    return batch


def _address(array: np.ndarray | None) -> int | None:
    return None if array is None else array.ctypes.data


@dataclass(eq=False)
class CompiledModel:
    """Batched evaluation of one robot's dynamics.

    With a compiled library, a C driver compiled with the generated code loops over the
    configurations on ``threads`` POSIX threads (the GIL is released) and can also compute the
    operational terms per configuration (Gauss-Jordan inverse, one-sided Jacobi singular values,
    the velocity forms), so no (N, K) intermediate is formed. Without one (the interpreted
    fallback), the CasADi function is ``map``-ped over chunks on threads and the operational
    terms come from NumPy (:func:`operational_terms`).

    Attributes:
        robot: The robot whose nominal ``p`` is used when none is given.
        function: ``joint_space`` (compiled, or interpreted as the fallback).
        library: The shared library loaded, or None for the interpreted fallback.
        chunk: Configurations per mapped call of the fallback.
        threads: Threads per call.
    """

    robot: RobotDescription
    function: ca.Function
    library: Path | None
    chunk: int = CHUNK
    threads: int = field(default_factory=default_threads)
    _maps: dict[int, tuple[object, object, FloatArray]] = field(default_factory=dict, repr=False)
    _lock: threading.Lock = field(default_factory=threading.Lock, repr=False)
    _batch: object | None = field(default=None, repr=False)

    _nominal: FloatArray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        if self.library is not None and self._batch is None:
            self._batch = _batch_function(self.library)
        self._nominal = nominal_parameters(self.robot)

    @property
    def compiled(self) -> bool:
        return self.library is not None

    @property
    def size(self) -> int:
        """Length K of one flat ``joint_space`` output."""
        return int(self.function.sparsity_out(0).nnz())

    def _parameters(self, p: FloatArray | None) -> FloatArray:
        return self._nominal if p is None else DesignParameters(self.robot.dof).check(p)

    def _mapped(self, size: int) -> tuple[object, object, FloatArray]:
        if size not in self._maps:
            if len(self._maps) > 8:
                self._maps.pop(next(iter(self._maps)))
            buffer, run = self.function.map(size, "thread", self.threads).buffer()
            p = np.zeros((size, DesignParameters(self.robot.dof).size))
            buffer.set_arg(1, memoryview(p))
            self._maps[size] = (buffer, run, p)
        return self._maps[size]

    def _run_batch(
        self, q: FloatArray, p: FloatArray, *outputs: np.ndarray | None, tolerance: float = 0.0
    ) -> None:
        status = self._batch(  # type: ignore[misc]
            _address(q), _address(p), q.shape[0], tolerance, *map(_address, outputs), self.threads
        )
        if status != 0:
            raise ModelError(
                f"the compiled dynamics of {self.robot.name!r} failed (status {status})"
            )

    def evaluate_flat(
        self, q: FloatArray, p: FloatArray | None = None, *, use_driver: bool = True
    ) -> FloatArray:
        """The (N, K) flat ``joint_space`` outputs at the rows of ``q`` (see ``split_joint_space``).

        Args:
            q: (N, n) configurations [rad].
            p: Design parameters; the robot's nominal ones if None.
            use_driver: Use the compiled C driver when there is one (else the CasADi map).
        """
        q = _check_configurations(q, self.robot.dof)
        p = self._parameters(p)
        out = np.empty((q.shape[0], self.size))
        if use_driver and self._batch is not None:
            self._run_batch(q, p, out, None, None, None, None, None)
            return out
        # CasADi's column-major (n, N) input and (K, N) output are NumPy's C-order (N, n)
        # and (N, K): the buffers are handed over without copies.
        with self._lock:
            for start in range(0, q.shape[0], self.chunk):
                stop = min(start + self.chunk, q.shape[0])
                buffer, run, p_buffer = self._mapped(stop - start)
                if not np.array_equal(p_buffer[0], p):
                    p_buffer[:] = p
                buffer.set_arg(0, memoryview(q[start:stop]))
                buffer.set_res(0, memoryview(out[start:stop]))
                run()
        return out

    def evaluate(self, q: FloatArray, p: FloatArray | None = None) -> JointSpaceTerms:
        """Joint-space terms at the N configurations ``q`` (N, n) [rad] for parameters ``p``."""
        q = _check_configurations(q, self.robot.dof)
        return split_joint_space(q, self.evaluate_flat(q, p))

    def operational(
        self,
        q: FloatArray,
        p: FloatArray | None = None,
        *,
        tolerance: float = SINGULARITY_TOLERANCE,
    ) -> OperationalTerms:
        """Operational terms at ``q`` (N, n) [rad]; the same numbers as
        ``operational_terms(self.evaluate(q, p), tolerance)``, computed in C when compiled."""
        q = _check_configurations(q, self.robot.dof)
        n = self.robot.dof
        if self._batch is None or n != OPERATIONAL_DOF:
            parts = [
                operational_terms(self.evaluate(q[start : start + self.chunk], p), tolerance)
                for start in range(0, q.shape[0], self.chunk)
            ] or [operational_terms(self.evaluate(q, p), tolerance)]
            return _concatenate(q, parts)
        count = q.shape[0]
        reflected = np.empty((count, n, OPERATIONAL_DOF))
        gravity = np.empty((count, n))
        forms = np.empty((count, n, OPERATIONAL_DOF, OPERATIONAL_DOF))
        conditioning = np.empty(count)
        singular = np.empty(count, dtype=np.bool_)
        self._run_batch(
            q,
            self._parameters(p),
            None,
            reflected,
            gravity,
            forms,
            conditioning,
            singular,
            tolerance=tolerance,
        )
        return OperationalTerms(q, reflected, gravity, forms, conditioning, singular)


def _concatenate(q: FloatArray, parts: list[OperationalTerms]) -> OperationalTerms:
    if len(parts) == 1:
        return parts[0]
    return OperationalTerms(
        q=q,
        reflected=np.concatenate([t.reflected for t in parts]),
        gravity=np.concatenate([t.gravity for t in parts]),
        velocity_forms=np.concatenate([t.velocity_forms for t in parts]),
        jacobian_conditioning=np.concatenate([t.jacobian_conditioning for t in parts]),
        singular=np.concatenate([t.singular for t in parts]),
    )


def _check_configurations(q: FloatArray, dof: int) -> FloatArray:
    array = np.ascontiguousarray(q, dtype=float)
    if array.ndim == 1 and array.shape[0] == dof:
        array = array[None, :]
    if array.ndim != 2 or array.shape[1] != dof:
        raise ConfigError(f"configurations have {np.shape(q)=} but (N, {dof}) is needed", key="q")
    if not np.all(np.isfinite(array)):
        raise ConfigError("configurations contain NaN or infinite values", key="q")
    return array


_COMPILED: dict[str, CompiledModel] = {}


_BY_IDENTITY: weakref.WeakKeyDictionary[RobotDescription, CompiledModel] = (
    weakref.WeakKeyDictionary()
)


def compiled_model(robot: RobotDescription) -> CompiledModel:
    """The process-wide :class:`CompiledModel` of ``robot`` (compiled or loaded once).

    Cached by ``robot.fingerprint()``, and by identity first so that repeated calls with the
    same description object skip hashing it.
    """
    model = _BY_IDENTITY.get(robot)
    if model is None:
        key = robot.fingerprint()
        if key not in _COMPILED:
            function, library = load_joint_space(robot)
            _COMPILED[key] = CompiledModel(robot, function, library)
        model = _BY_IDENTITY[robot] = _COMPILED[key]
    return model


def evaluate_operational(
    robot: RobotDescription,
    q: FloatArray,
    p: FloatArray | None = None,
    *,
    tolerance: float = SINGULARITY_TOLERANCE,
) -> OperationalTerms:
    """The operational terms of ``robot`` at configurations ``q`` (N, n) [rad], fast path.

    Args:
        robot: The robot (its nominal design parameters are used unless ``p`` is given).
        q: (N, n) configurations [rad]; a single (n,) configuration is accepted.
        p: Design parameters (:class:`~isodesign.dynamics.parameters.DesignParameters`).
        tolerance: Singularity tolerance on ``sigma_min(J)/sigma_max(J)``.
    """
    return compiled_model(robot).operational(q, p, tolerance=tolerance)


_LINALG: list[ctypes.CDLL | None] = []
_RANGE: list[object] = []
_SINGULAR: list[object] = []


def _linalg_library() -> ctypes.CDLL | None:
    """The compiled small-matrix routines (robot-independent), None without a compiler."""
    if _LINALG:
        return _LINALG[0]
    compiler = _compiler()
    handle = None
    if compiler is not None:
        text = "|".join((LINALG_SOURCE, Path(compiler).name, " ".join(COMPILER_FLAGS)))
        key = hashlib.sha256(text.encode()).hexdigest()[:20]
        library = cache_directory() / f"linalg_{key}.so"
        try:
            if not library.exists():
                with _compile_lock(library):
                    if not library.exists():
                        _compile_source(LINALG_SOURCE, compiler, library)
            handle = ctypes.CDLL(str(library))
        except (ModelError, OSError):
            handle = None
    _LINALG.append(handle)
    return handle


def _range_function() -> object | None:
    """The compiled eigenvalue-range routine, None without a compiler."""
    if _RANGE:
        return _RANGE[0]
    library = _linalg_library()
    function = None
    if library is not None:
        function = library.isodesign_eigenvalue_range
        pointer = ctypes.c_void_p
        function.restype = ctypes.c_int
        function.argtypes = [
            pointer,
            ctypes.c_long,
            ctypes.c_int,
            pointer,
            pointer,
            ctypes.c_int,
        ]
    _RANGE.append(function)
    return function


def _singular_function() -> object | None:
    """The compiled singular-value-range routine, None without a compiler."""
    if _SINGULAR:
        return _SINGULAR[0]
    library = _linalg_library()
    function = None
    if library is not None:
        function = library.isodesign_singular_value_range
        pointer = ctypes.c_void_p
        function.restype = ctypes.c_long
        function.argtypes = [
            pointer,
            ctypes.c_long,
            ctypes.c_int,
            ctypes.c_int,
            pointer,
            pointer,
            ctypes.c_int,
        ]
    _SINGULAR.append(function)
    return function


def eigenvalue_range(
    matrices: FloatArray, *, threads: int | None = None
) -> tuple[FloatArray, FloatArray]:
    """Smallest and largest eigenvalues of a stack of symmetric matrices.

    The same numbers as ``np.linalg.eigvalsh(matrices)[..., 0]`` and ``[..., -1]`` (to rounding),
    several times faster for small matrices: compiled C (tridiagonalisation and implicit QL) on
    threads, NumPy when no C compiler is available. Only the lower triangle is read.

    Args:
        matrices: (..., m, m) symmetric matrices, finite.
        threads: Threads to use (default :func:`default_threads`).

    Returns:
        ``(lowest, highest)``, each of shape ``matrices.shape[:-2]``.
    """
    stack = np.ascontiguousarray(matrices, dtype=float)
    if stack.ndim < 2 or stack.shape[-1] != stack.shape[-2]:
        raise ModelError(f"eigenvalue_range needs (..., m, m) matrices, got {stack.shape=}")
    shape, size = stack.shape[:-2], stack.shape[-1]
    function = _range_function()
    if function is None or size == 0:
        values = np.linalg.eigvalsh(stack)
        return values[..., 0], values[..., -1]
    lowest = np.empty(shape)
    highest = np.empty(shape)
    function(
        stack.ctypes.data,
        int(np.prod(shape)),
        size,
        lowest.ctypes.data,
        highest.ctypes.data,
        default_threads() if threads is None else threads,
    )
    return lowest, highest


SINGULAR_MAX_COLUMNS = 6
"""Largest column count k that :func:`singular_value_range` accepts."""
SINGULAR_MAX_ROWS = 64
"""Largest row count m that :func:`singular_value_range` accepts."""


def singular_value_range(
    matrices: FloatArray, *, threads: int | None = None
) -> tuple[FloatArray, FloatArray]:
    """Smallest and largest singular values of a stack of small tall matrices.

    The same numbers as ``np.linalg.svd(matrices, compute_uv=False)[..., -1]`` and ``[..., 0]``
    (to rounding: both are backward stable, so the smallest agrees to about
    ``eps * sigma_max``), several times faster: compiled one-sided (Hestenes) Jacobi on threads,
    NumPy when no C compiler is available. Jacobi rotates the columns themselves and never
    forms ``M^T M``, so a small singular value does not lose accuracy like ``eps * kappa^2``
    (and is to full relative precision for matrices that are ill-conditioned only through
    the scaling of their columns). It is exactly 0 for a zero column; like LAPACK's, it is
    about ``eps * sigma_max`` for other rank-deficient matrices.

    Args:
        matrices: (..., m, k) matrices with ``1 <= k <= 6`` and ``k <= m <= 64``, finite.
        threads: Threads to use (default :func:`default_threads`).

    Returns:
        ``(smallest, largest)``, each of shape ``matrices.shape[:-2]``.

    Raises:
        ModelError: A shape out of range, or a matrix with a NaN or infinite entry.
    """
    stack = np.ascontiguousarray(matrices, dtype=float)
    if stack.ndim < 2 or not (
        1 <= stack.shape[-1] <= SINGULAR_MAX_COLUMNS
        and stack.shape[-1] <= stack.shape[-2] <= SINGULAR_MAX_ROWS
    ):
        raise ModelError(
            f"singular_value_range needs (..., m, k) matrices with 1 <= k <= "
            f"{SINGULAR_MAX_COLUMNS} and k <= m <= {SINGULAR_MAX_ROWS}, got {stack.shape=} "
            "(pass wide matrices transposed; use np.linalg.svd for larger ones)"
        )
    shape, (rows, columns) = stack.shape[:-2], stack.shape[-2:]
    count = int(np.prod(shape))
    function = _singular_function()
    if function is None:
        bad = count - int(np.isfinite(stack).reshape(count, -1).all(axis=1).sum())
    else:
        smallest = np.empty(shape)
        largest = np.empty(shape)
        bad = function(
            stack.ctypes.data,
            count,
            rows,
            columns,
            smallest.ctypes.data,
            largest.ctypes.data,
            default_threads() if threads is None else threads,
        )
    if bad:
        raise ModelError(
            f"singular_value_range: {bad} of {count} matrices contain NaN or infinite values "
            "(zero the rows of singular configurations first)"
        )
    if function is None:
        values = np.linalg.svd(stack, compute_uv=False)
        return values[..., -1], values[..., 0]
    return smallest, largest
