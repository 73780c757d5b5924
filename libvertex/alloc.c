/* Allocation wrappers; with -Dfault_injection=true, allocation number k can
 * be made to fail (vx_fault_inject_alloc in vertex/fault.h). */
#include "internal.h"

#include <stdint.h>
#include <stdlib.h>
#include <time.h>

#ifdef VX_FAULT_INJECTION
#include "vertex/fault.h"
/* Per-thread countdown, so tests on two threads do not interfere. */
static _Thread_local long vx_fault_countdown = -1;
static _Thread_local long vx_fault_count = 0;

void vx_fault_inject_alloc(long k)
{
  vx_fault_countdown = k;
  vx_fault_count = 0;
}

long vx_fault_alloc_count(void) { return vx_fault_count; }

static int vx__should_fail(void)
{
  vx_fault_count++;
  if (vx_fault_countdown < 0) return 0;
  if (vx_fault_countdown == 0) {
    vx_fault_countdown = -1;
    return 1;
  }
  vx_fault_countdown--;
  return 0;
}
#else
static int vx__should_fail(void) { return 0; }
#endif

void *vx__malloc(size_t size)
{
  if (vx__should_fail()) return NULL;
  return malloc(size ? size : 1);
}

void *vx__calloc(size_t n, size_t size)
{
  if (vx__should_fail()) return NULL;
  if (n == 0 || size == 0) return calloc(1, 1);
  return calloc(n, size);
}

void *vx__realloc(void *p, size_t size)
{
  if (vx__should_fail()) return NULL;
  return realloc(p, size ? size : 1);
}

void vx__free(void *p) { free(p); }

void *vx__malloc_array(size_t n, size_t size)
{
  if (size && n > SIZE_MAX / size) return NULL;
  return vx__malloc(n * size);
}

void *vx__realloc_array(void *p, size_t n, size_t size)
{
  if (size && n > SIZE_MAX / size) return NULL;
  return vx__realloc(p, n * size);
}

int vx__reserve(void **p, size_t *cap, size_t n, size_t sz)
{
  void *q;
  size_t m;
  if (n <= *cap && *p) return 1;
  m = n < 16 ? 16 : n + n / 4;
  q = vx__realloc_array(*p, m, sz);
  if (!q) return 0;
  *p = q;
  *cap = m;
  return 1;
}

double vx__now(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}
