/* The C API from C (compiled as C11, so the header stays C): open a catalogue problem,
 * take its consistent start, make 200 implicit Euler steps of h = 1e-3 with a dense
 * Newton iteration on the CSC matrix it gives (the accepted-step call after each), and
 * check the block rocks as a free rocking block must: its tilt shrinks from the start
 * (gravity restores it) and the residual at the start is consistent. Exit 0 on success. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "railquake/c/railquake.h"

static int check(rq_status s, const char* what) {
  if (s != RQ_OK) {
    fprintf(stderr, "%s: status %d: %s\n", what, (int)s, rq_last_error());
    exit(1);
  }
  return 0;
}

/* Solves A x = b in place (A dense n x n column-major) by Gaussian elimination with partial pivoting. */
static int solve_dense(int n, double* A, double* b) {
  for (int k = 0; k < n; ++k) {
    int p = k;
    for (int i = k + 1; i < n; ++i)
      if (fabs(A[k * n + i]) > fabs(A[k * n + p])) p = i;
    if (A[k * n + p] == 0.0) return 1;
    for (int j = 0; j < n; ++j) {
      double t = A[j * n + k]; A[j * n + k] = A[j * n + p]; A[j * n + p] = t;
    }
    double t = b[k]; b[k] = b[p]; b[p] = t;
    for (int i = k + 1; i < n; ++i) {
      const double f = A[k * n + i] / A[k * n + k];
      for (int j = k; j < n; ++j) A[j * n + i] -= f * A[j * n + k];
      b[i] -= f * b[k];
    }
  }
  for (int i = n - 1; i >= 0; --i) {
    for (int j = i + 1; j < n; ++j) b[i] -= A[j * n + i] * b[j];
    b[i] /= A[i * n + i];
  }
  return 0;
}

int main(void) {
  rq_problem* p = NULL;
  check(rq_problem_open("rocking_block", &p), "rq_problem_open");
  const int n = (int)rq_size(p);
  double* y = calloc((size_t)n, sizeof *y);
  double* yp = calloc((size_t)n, sizeof *yp);
  double* F = calloc((size_t)n, sizeof *F);
  double* yold = calloc((size_t)n, sizeof *yold);
  double* A = calloc((size_t)n * (size_t)n, sizeof *A);
  check(rq_initial_values(p, y, yp, NULL), "rq_initial_values");
  check(rq_residual(p, rq_t0(p), y, yp, F), "rq_residual");
  double fmax = 0.0;
  for (int i = 0; i < n; ++i) fmax = fmax > fabs(F[i]) ? fmax : fabs(F[i]);
  if (fmax > 1e-3) { fprintf(stderr, "inconsistent start: |F| = %g\n", fmax); return 1; }
  int roll = -1;
  for (int i = 0; i < rq_num_observables(p); ++i)
    if (strcmp(rq_observable_name(p, i), "block.roll") == 0) roll = i;
  if (roll < 0) { fprintf(stderr, "no observable block.roll\n"); return 1; }
  double* obs = calloc((size_t)rq_num_observables(p), sizeof *obs);
  check(rq_observe(p, rq_t0(p), y, yp, obs), "rq_observe");
  const double tilt0 = obs[roll];
  const double h = 1e-3;
  double t = rq_t0(p);
  for (int step = 0; step < 200; ++step) {
    memcpy(yold, y, (size_t)n * sizeof *y);
    t += h;
    for (int it = 0; it < 20; ++it) {
      for (int i = 0; i < n; ++i) yp[i] = (y[i] - yold[i]) / h;
      check(rq_residual(p, t, y, yp, F), "rq_residual");
      double r = 0.0;
      for (int i = 0; i < n; ++i) r = r > fabs(F[i]) ? r : fabs(F[i]);
      if (r < 1e-6) break;
      const int64_t nnz = rq_nnz(p);
      int64_t* cp = malloc((size_t)(n + 1) * sizeof *cp);
      int64_t* ri = malloc((size_t)nnz * sizeof *ri);
      double* v = malloc((size_t)nnz * sizeof *v);
      check(rq_jacobian_pattern(p, cp, ri), "rq_jacobian_pattern");
      check(rq_jacobian(p, t, y, yp, 1.0 / h, v), "rq_jacobian");
      memset(A, 0, (size_t)n * (size_t)n * sizeof *A);
      for (int j = 0; j < n; ++j)
        for (int64_t k = cp[j]; k < cp[j + 1]; ++k) A[j * n + ri[k]] += v[k];
      for (int i = 0; i < n; ++i) F[i] = -F[i];
      if (solve_dense(n, A, F)) { fprintf(stderr, "singular iteration matrix\n"); return 1; }
      for (int i = 0; i < n; ++i) y[i] += F[i];
      free(cp); free(ri); free(v);
    }
    int restart = 0, changed = 0;
    check(rq_accept_step(p, t, y, yp, &restart, &changed), "rq_accept_step");
  }
  check(rq_observe(p, t, y, yp, obs), "rq_observe");
  printf("rocking_block: tilt %.6f -> %.6f rad after %.3f s of implicit Euler from C\n", tilt0, obs[roll], t - rq_t0(p));
  const int ok = fabs(obs[roll]) < fabs(tilt0) && isfinite(obs[roll]);
  /* A bad name: a status and a message, no crash. */
  rq_problem* q = NULL;
  if (rq_problem_open("no_such_problem", &q) != RQ_BAD_INPUT || q != NULL || strlen(rq_last_error()) == 0) return 1;
  rq_problem_free(p);
  free(y); free(yp); free(F); free(yold); free(A); free(obs);
  return ok ? 0 : 1;
}
