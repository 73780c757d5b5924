/* CHOLMOD's factorizations and solves, serialized across threads where
 * they call the BLAS (precond.h). */
#include "precond.h"

#include <pthread.h>

/* The library's one process-wide object: a lock around CHOLMOD's numeric
 * factorizations, whose supernodal path calls level-3 BLAS (dsyrk, dgemm,
 * dtrsm, dpotrf). Debian 12's serial OpenBLAS (libopenblas0-serial, built
 * without USE_LOCKING) is not safe for concurrent calls: two threads
 * calling dsyrk at once got results off by up to 1%, and two protocols on
 * two threads lost bitwise reproducibility (tests/test_threads.c,
 * docs/performance.md). The lock orders the factorizations and solves
 * of different threads and changes no result. (Serializing the
 * factorizations alone left the test failing: the supernodal solves race
 * too.) */
static pthread_mutex_t vx_blas_mutex = PTHREAD_MUTEX_INITIALIZER;
/* (Simplicial factors, CHOLMOD's choice for small networks, use no BLAS
 * and are not serialized. Cost: fig7 at smoke scale with 2 threads took
 * 6.8 s wall instead of 4.3 s; one thread pays an uncontended lock per
 * factorization or solve.) */

static void vx__blas_lock(void) { (void)pthread_mutex_lock(&vx_blas_mutex); }

static void vx__blas_unlock(void) { (void)pthread_mutex_unlock(&vx_blas_mutex); }

int vx__chol_factorize(cholmod_sparse *A, double beta[2], cholmod_factor *L, cholmod_common *cm)
{
  int ok, lock = L->is_super; /* (simplicial factors call no BLAS) */
  if (lock) vx__blas_lock();
  ok = cholmod_factorize_p(A, beta, NULL, 0, L, cm);
  if (lock) vx__blas_unlock();
  return ok;
}

int vx__chol_solve(int sys, cholmod_factor *L, cholmod_dense *B, cholmod_dense **X,
                   cholmod_dense **Y, cholmod_dense **E, cholmod_common *cm)
{
  int ok, lock = L->is_super;
  if (lock) vx__blas_lock();
  ok = cholmod_solve2(sys, L, B, NULL, X, NULL, Y, E, cm);
  if (lock) vx__blas_unlock();
  return ok && *X;
}
