/* Minimal assertion helpers for the libvertex tests. Every check prints
 * what it compared; a failed check makes the test exit 1. */
#ifndef VX_TESTUTIL_H
#define VX_TESTUTIL_H

#include <math.h>
#include <stdio.h>
#include "vertex/common.h"
#include "vertex/network.h"
#include "vertex/solver.h"

extern int vxt_failures;
extern int vxt_checks;

#define VXT_CHECK(cond, ...) vxt_check((cond) ? 1 : 0, __FILE__, __LINE__, __VA_ARGS__)
/* |a - b| <= tol */
#define VXT_NEAR(a, b, tol, what) vxt_near((a), (b), (tol), __FILE__, __LINE__, (what))
/* status == expected */
#define VXT_STATUS(st, expected, what) vxt_status((st), (expected), __FILE__, __LINE__, (what))

void vxt_check(int ok, const char *file, int line, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;
void vxt_near(double a, double b, double tol, const char *file, int line, const char *what);
void vxt_status(vx_status st, vx_status expected, const char *file, int line, const char *what);
/* Prints "N passed, M failed" and returns the exit code. */
int vxt_finish(const char *suite);

/* The cases of a test program, each runnable alone (tests/README.md):
 *   test_topology            every case, in order
 *   test_topology -l         list the case names
 *   test_topology -s NAME    only the case named NAME; if no case has that
 *                            exact name, the cases whose names start with
 *                            NAME (-s may be repeated)
 * A case is a function without arguments that reports through the checks
 * above and leaves no state that another case needs. VXT_CASE(test_merge)
 * registers test_merge under the name "merge" (a leading "test_" is
 * dropped). */
typedef void (*vxt_case_fn)(void);
typedef struct {
  const char *name;
  vxt_case_fn fn;
} vxt_case;
#define VXT_CASE(fn) {#fn, fn}
#define VXT_NCASES(cases) (sizeof(cases) / sizeof((cases)[0]))

/* Run the cases argv selects (above), then vxt_finish(suite). Exit code:
 * 0 all passed, 1 a check failed, 2 bad arguments (unknown option, or a
 * NAME that selects no case). */
int vxt_main(int argc, char **argv, const char *suite, const vxt_case *cases, size_t n);

/* The whole file at path, NUL-terminated (its size in *n), or NULL (and
 * *n = 0) if it cannot be read; the caller frees. */
char *vxt_slurp(const char *path, size_t *n);
/* 1 if the two files exist and are bitwise equal. */
int vxt_same_file(const char *a, const char *b);
/* Largest distance between the positions of vertices with the same index
 * of two networks with the same vertices, after removing the mean
 * translation (a relaxed state is defined up to one), each difference
 * folded by the minimum image of a's box. NAN if the vertex counts differ
 * or memory runs out. */
double vxt_distance(const vx_network *a, const vx_network *b);

/* Deterministic uniform [0,1) and normal random numbers for tests. */
typedef struct { unsigned long long s; } vxt_rng;
double vxt_uniform(vxt_rng *r);
double vxt_normal(vxt_rng *r);

#endif
