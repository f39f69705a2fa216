/* The C API of a railquake problem (problem/problem.h): open a model file, a catalogue entry
 * or a catalogue name, and evaluate its residual F(t, y, y'), its iteration matrix
 * dF/dy + cj dF/dy' in compressed sparse column form, its root functions, its accepted-step
 * call and its observables, from any language that calls C. No C++ exception crosses this
 * boundary: every function that can fail returns an rq_status, and rq_last_error() gives
 * the message of the last failure on the calling thread (the file:line:column and rule of a
 * bad model file, which argument was wrong, ...).
 *
 * Arrays are the caller's, of the sizes the problem states: n = rq_size(p) for y, y', F and
 * ids; rq_nnz(p) for Jacobian values and row indices; n + 1 for column pointers;
 * rq_num_roots(p) for root values; rq_num_observables(p) for observables. A problem is not
 * thread-safe; distinct problems may be used from distinct threads.
 *
 * benchmarks/problems/README.md shows a complete C driver. */
#ifndef RAILQUAKE_C_RAILQUAKE_H
#define RAILQUAKE_C_RAILQUAKE_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef enum rq_status {
  RQ_OK = 0,
  RQ_BAD_INPUT = 1,         /* a file that does not open or parse, an unknown name */
  RQ_BAD_ARGUMENT = 2,      /* a null pointer, a non-finite value, an unknown option */
  RQ_NOT_AVAILABLE = 3,     /* e.g. the explicit form of a problem with algebraic parts */
  RQ_EVALUATION_FAILED = 4, /* the static start or a component failed */
  RQ_RECOVERABLE = 5,       /* the residual is not defined here: retry with a shorter step */
  RQ_INTERNAL = 6           /* a bug: please report the message */
} rq_status;

typedef struct rq_problem rq_problem;

/* The message of the last call on this thread that did not return RQ_OK ("" if none). */
const char* rq_last_error(void);

rq_status rq_problem_open(const char* path_or_name, rq_problem** out);
void rq_problem_free(rq_problem* p);
/* Back to t0 with the history of every component cleared. */
rq_status rq_problem_reset(rq_problem* p);

const char* rq_name(const rq_problem* p);
int64_t rq_size(const rq_problem* p);
double rq_t0(const rq_problem* p);
double rq_t_end(const rq_problem* p);
/* y0, yp0 and the differential (1) / algebraic (0) ids; any pointer may be null. */
rq_status rq_initial_values(const rq_problem* p, double* y0, double* yp0, double* ids);

rq_status rq_residual(rq_problem* p, double t, const double* y, const double* yp, double* F);

int64_t rq_nnz(const rq_problem* p);
/* Grows whenever the pattern changes (after rq_accept_step reported pattern_changed). */
uint64_t rq_pattern_epoch(const rq_problem* p);
rq_status rq_jacobian_pattern(const rq_problem* p, int64_t* col_ptr, int64_t* row_index);
rq_status rq_jacobian(rq_problem* p, double t, const double* y, const double* yp, double cj, double* values);

int rq_num_roots(const rq_problem* p);
rq_status rq_roots(rq_problem* p, double t, const double* y, const double* yp, double* g);
/* After every accepted step. restart / pattern_changed (may be null) are set to 0 or 1. */
rq_status rq_accept_step(rq_problem* p, double t, const double* y, const double* yp, int* restart,
                         int* pattern_changed);

int rq_num_observables(const rq_problem* p);
/* The name of observable i (valid while p lives), null when out of range. */
const char* rq_observable_name(const rq_problem* p, int i);
rq_status rq_observe(rq_problem* p, double t, const double* y, const double* yp, double* values);

/* The explicit form y' = f(t, y) (RQ_NOT_AVAILABLE with algebraic components); its
 * Jacobian df/dy dense column-major n x n. */
rq_status rq_rhs(rq_problem* p, double t, const double* y, double* yp);
rq_status rq_rhs_jacobian(rq_problem* p, double t, const double* y, double* J);

#ifdef __cplusplus
}
#endif

#endif /* RAILQUAKE_C_RAILQUAKE_H */
