/* Local relaxation of a small patch of vertices with the rest of the
 * network held fixed (docs/solver.md, "Local relaxation"): a dense Newton
 * iteration on the few dofs where the residual force is concentrated
 * (a bond just created by a T1 split, a bond close to collapse). The
 * global Newton iteration then sees a small, smooth residual and converges
 * quadratically from its first step. Private to the solver. */
#ifndef VX_LOCAL_H
#define VX_LOCAL_H

#include "energy.h"

typedef struct vx_local {
  unsigned long long hash;  /* topology the incidence lists are for */
  size_t nv, nc, nb;
  size_t *vc_start, *vb_start; /* vertex -> cells, vertex -> bonds (CSR) */
  int *vc, *vb;
  int *lidx;                /* local index of each vertex, -1 outside */
  unsigned *cmark, *bmark;  /* stamps of the cells / bonds already listed */
  unsigned stamp;
  int *pv, *pcell, *pbond;  /* the patch: vertices, touched cells and bonds */
  size_t npv, npc, npb;
  double *H, *g, *p, *x0, *blk;
  size_t hcap, blkcap;
  long iterations;          /* local Newton iterations, for statistics */
} vx_local;

void vx__local_free(vx_local *lc);

/* Relax the vertices within `rings` cell rings of the seeds (indices) at
 * fixed other vertices, to a local max force below ftol or for at most
 * maxit iterations (each step decreases W, so it never makes the state
 * worse; it stops where the dense model fails). A touched bond that
 * becomes shorter than lstop (> 0; not one already that short) stops it
 * too: *short_bond is its index, else -1 (it has no minimum at finite
 * length; a T1 merges it). *moved = 1 if the positions changed. hash:
 * topology fingerprint of net (for the cached incidence lists). */
vx_status vx__local_relax(vx_local *lc, vx_network *net, unsigned long long hash,
                          const int *seeds, size_t nseeds, int rings, double ftol, int maxit,
                          double lstop, long *short_bond, int *moved);

#endif
