/* isodesign batch driver of one robot's inverse dynamics along a sampled trajectory.

   Included after the CasADi-generated inverse_dynamics(q, qd, qdd, p) -> tau and a definition
   of ISO_N (the joint count), so both are compiled as one translation unit. Sample k is
   evaluated with the shared design parameters p, its payload-mass entry (the last one)
   replaced by payload[k] when a payload column is given. */
#include <stdlib.h>
#include <string.h>

#include "iso_parallel.h"

#define ISO_DUTY_P (4 * ISO_N + 1)
#define ISO_DUTY_MAX_ARGS 16

typedef struct {
  const double *q, *qd, *qdd, *payload, *p;
  double* tau;
} iso_duty_batch;

static long iso_duty_slice(void* context, long start, long stop) {
  const iso_duty_batch* batch = (const iso_duty_batch*)context;
  casadi_int n_arg, n_res, n_iw, n_w;
  const casadi_real* arg[ISO_DUTY_MAX_ARGS];
  casadi_real* res[ISO_DUTY_MAX_ARGS];
  casadi_real p[ISO_DUTY_P];
  casadi_int* iw;
  casadi_real* w;
  long k, failures = 0;
  inverse_dynamics_work(&n_arg, &n_res, &n_iw, &n_w);
  if (n_arg > ISO_DUTY_MAX_ARGS || n_res > ISO_DUTY_MAX_ARGS) return stop - start;
  iw = (casadi_int*)malloc(sizeof(casadi_int) * (n_iw + 1));
  w = (casadi_real*)malloc(sizeof(casadi_real) * (n_w + 1));
  if (!iw || !w) {
    free(iw);
    free(w);
    return stop - start;
  }
  memcpy(p, batch->p, sizeof(p));
  arg[3] = p;
  for (k = start; k < stop; ++k) {
    arg[0] = batch->q + k * ISO_N;
    arg[1] = batch->qd + k * ISO_N;
    arg[2] = batch->qdd + k * ISO_N;
    if (batch->payload) p[ISO_DUTY_P - 1] = batch->payload[k];
    res[0] = batch->tau + k * ISO_N;
    if (inverse_dynamics(arg, res, iw, w, 0)) ++failures;
  }
  free(iw);
  free(w);
  return failures;
}

/* tau (count x n) at the rows of q, qd, qdd (count x n each); payload (count) or NULL.
   Returns the number of samples CasADi reported as failed (0 on success). */
CASADI_SYMBOL_EXPORT long isodesign_inverse_dynamics(const double* q, const double* qd,
                                                     const double* qdd, const double* payload,
                                                     const double* p, long count, double* tau,
                                                     int threads) {
  iso_duty_batch batch = {q, qd, qdd, payload, p, tau};
  return iso_parallel_for(iso_duty_slice, &batch, count, threads, 256);
}
