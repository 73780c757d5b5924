/* Private helpers shared by all modules of libvertex (not installed). */
#ifndef VX_INTERNAL_H
#define VX_INTERNAL_H

#include <stddef.h>
#include <string.h>
#include "vertex/common.h"
#include "vertex/version.h"

#define VX_STR2(x) #x
#define VX_STR(x) VX_STR2(x)
#define VX_VERSION_STRING \
  VX_STR(VX_VERSION_MAJOR) "." VX_STR(VX_VERSION_MINOR) "." VX_STR(VX_VERSION_PATCH)

#if defined(__GNUC__)
#define VX_PRINTF(a, b) __attribute__((format(printf, a, b)))
#else
#define VX_PRINTF(a, b)
#endif

/* Set the thread-local message and return status (never VX_OK). */
vx_status vx__fail(vx_status status, const char *fmt, ...) VX_PRINTF(2, 3);

/* The struct_size test of an options, data or model struct of type `type`
 * (its name, e.g. "vx_topology_options"): VX_OK if size covers expected
 * (equals it, with exact), else VX_ERR_INVALID_ARG with "[fn: ]TYPE.
 * struct_size is N, expected M: call TYPE_init()". fn may be NULL. */
vx_status vx__struct_size_check(const char *fn, const char *type, size_t size, size_t expected,
                                int exact);

/* The ABI rule of growing structs (docs/api-stability.md, "Options and
 * results"): `layouts` lists the sizes of the struct's layouts of this
 * SOVERSION, oldest first, the last being its sizeof. The layout a
 * caller's struct_size selects: an exact earlier one, the current one for
 * any size >= sizeof (a caller compiled with newer headers: the fields
 * this library knows), else 0 (unknown: refuse). */
size_t vx__layout_size(size_t struct_size, const size_t *layouts, size_t n_layouts);

/* Write the result `src` (a struct whose first member is size_t
 * struct_size, of the layouts above) into the caller's `dst`: only the
 * bytes of the layout dst->struct_size selects, after struct_size (which
 * stays as the caller set it). VX_ERR_INVALID_ARG with "[fn: ]TYPE.
 * struct_size is N, expected M ..." and nothing written for an unknown
 * size. */
vx_status vx__result_out(const char *fn, const char *type, void *dst, const void *src,
                         const size_t *layouts, size_t n_layouts);

/* Allocation wrappers: every allocation of the library goes through these,
 * so that the fault-injection build can fail allocation number k. */
void *vx__malloc(size_t size);
void *vx__calloc(size_t n, size_t size);
void *vx__realloc(void *p, size_t size);
void vx__free(void *p);
/* Array helpers with overflow check; return NULL on failure. */
void *vx__malloc_array(size_t n, size_t size);
void *vx__realloc_array(void *p, size_t n, size_t size);
/* Grow *p (keeping its contents) to hold at least n elements of size sz;
 * *cap is its capacity in elements. Returns 0 (nothing changed) when out of
 * memory. VX_RESERVE(ptr, cap, n) for a typed pointer. */
int vx__reserve(void **p, size_t *cap, size_t n, size_t sz);
#define VX_RESERVE(ptr, cap, n) vx__reserve((void **)&(ptr), &(cap), (n), sizeof *(ptr))

/* The one test of a box mode (boxmode.c): VX_ERR_INVALID_ARG with "fn: what
 * N is not ..." unless mode is a vx_box_mode (other than VX_BOX_FIXED when
 * allow_fixed is 0). */
vx_status vx__box_mode_check(vx_box_mode mode, int allow_fixed, const char *fn, const char *what);
/* The imposed shear rate (va, vb) = (V~xx, V~xy) and w = -omega (the
 * vorticity's opposite) of box mode `mode` at rate v0, from the mode's
 * velocity gradient in boxmode.c's table (all 0 for VX_BOX_FIXED or an
 * unknown mode). */
void vx__box_mode_rates(vx_box_mode mode, double v0, double *va, double *vb, double *w);

/* The start of every _init of an options, data or result struct whose
 * first field is `size_t struct_size`: zero the struct and set that field
 * to size. Returns 0 (and does nothing) for NULL. */
static inline int vx__struct_init(void *p, size_t size)
{
  if (!p) return 0;
  memset(p, 0, size);
  memcpy(p, &size, sizeof size);
  return 1;
}

/* Wall clock in seconds (monotonic). */
double vx__now(void);

#endif
