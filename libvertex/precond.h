/* The lagged-factor preconditioner of the Newton solver, kept across
 * topology changes (docs/solver.md, "A factor that survives T1s").
 *
 * A Cholesky factor L L' = P (M0 + tau0 I) P' of some earlier Hessian M0
 * (the "base") preconditions conjugate gradients on the current Hessian H.
 * A topology change (T1, merge, split) renumbers vertices and changes the
 * sparsity pattern, but only locally. Instead of a new analysis and
 * factorization, every vertex is given a "slot" of the base (its stable id
 * keeps its slot; a new vertex inherits the nearest vanished one) and the
 * rows of the few slots whose couplings changed are replaced by their
 * current values ("captured"):
 *
 *     M = M0 + sum_d (e_d a_d' + a_d e_d' - a_dd e_d e_d')
 *       = M0 + U C U',   U = [e_d, a_d ...],  C = blocks [[-a_dd, 1], [1, 0]]
 *
 * with a_d the change of row d. M^-1 follows from the Woodbury identity
 * with one triangular solve pair of the base factor:
 *
 *     M^-1 b = P' L'^-1 (y - V K^-1 V' y),  y = L^-1 P b,
 *     V = L^-1 P U,  K = C^-1 + V' V,  C^-1 blocks [[0, 1], [1, a_dd]].
 *
 * Outside the captured rows M keeps the lagged values of M0, as the lagged
 * factor always did. Private to the library. */
#ifndef VX_PRECOND_H
#define VX_PRECOND_H

#include <suitesparse/cholmod.h>

#include "energy.h"
#include "io_internal.h"

/* cholmod_factorize_p (no fset) and cholmod_solve2 (no Bset; 1 on success
 * with *X set), serialized against those of other threads when L is
 * supernodal: the BLAS beneath may not be thread-safe (chol_lock.c). */
int vx__chol_factorize(cholmod_sparse *A, double beta[2], cholmod_factor *L, cholmod_common *cm);
int vx__chol_solve(int sys, cholmod_factor *L, cholmod_dense *B, cholmod_dense **X,
                   cholmod_dense **Y, cholmod_dense **E, cholmod_common *cm);

/* VX_ERR_NOMEM with "out of memory for the preconditioner (what)". */
vx_status vx__pc_nomem(const char *what);

/* Rank of the Woodbury correction above which the caller refactors. */
#define VX_PRECOND_MAX_RANK 96
/* More slots to capture at once than this, and the caller refactors (a
 * fresh factor also preconditions better). A capture's forward solves run
 * over the nonzero rows only; at 30x30, K = 20, raising this from 6 to 12
 * cut the factorizations per step from 0.070 to 0.053 (1.13x faster
 * steps), and 24 cut no further (docs/performance.md section 7). */
#define VX_PRECOND_MAX_CAPTURE 12

/* Index of the current Hessian's rows in slot space (precond.c). */
typedef struct vx__pc_rows {
  size_t *start; /* ns + 1 */
  int *col;      /* slot dof of each entry */
  int *k;        /* its position in the solver's value array */
} vx__pc_rows;

/* The supernodal elimination tree of a factor, for forward solves with a
 * sparse right-hand side (precond_tree.c); built at the first such solve
 * after each new base. */
typedef struct vx__pc_tree {
  int ready;
  size_t n, nsuper;
  int *col_super;      /* n: supernode of each column */
  int *parent;         /* nsuper: parent supernode, -1 at a root */
  unsigned char *mark; /* nsuper, zero between solves */
} vx__pc_tree;

void vx__pc_tree_free(vx__pc_tree *t);

/* x <- L^-1 x for a supernodal LL' factor L, visiting only the supernodes
 * on the elimination-tree paths from x's nonzeros to the root. */
vx_status vx__pc_forward_sparse(vx__pc_tree *t, const cholmod_factor *L, double *x);

typedef struct vx_precond {
  int valid;             /* a positive definite base factor exists */
  cholmod_factor *L;     /* base factor (borrowed from the solver) */
  double tau0;           /* shift of the base factorization */
  unsigned long long hash; /* topology the mapping was made for */
  unsigned long long base_hash; /* topology of the base */
  unsigned long long map_hash;  /* unused since 0.3.0's predictor syncs; kept in checkpoints (their format) */

  /* base matrix M0 in slot space: full symmetric rows (CSR, both halves) */
  size_t nslot, ns;      /* slots, dofs = 2 nslot */
  size_t *brow_start;    /* ns + 1 */
  int *brow_col;
  double *brow_val;
  /* the base as the solver stored it (upper CSC), for checkpoints */
  size_t bnnz;
  int *bcolptr, *browind;
  double *bval;

  /* slots: stable vertex id (-1 dormant) and last position of each */
  long *slot_vid;
  double *slot_pos;
  int *vslot;            /* slot of each current vertex (nv) */
  size_t nv, cap_nv;
  int *slot_v;           /* vertex in each slot, -1 dormant */

  /* the current Hessian's rows (index, rebuilt per topology) */
  vx__pc_rows cur;

  /* captured rows: per dof, the full row of M at its last capture */
  unsigned char *captured; /* ns */
  size_t *cap_start;       /* ns: offset of its row in cap_col/cap_val, or SIZE_MAX */
  size_t *cap_len;
  int *cap_col;
  double *cap_val;
  size_t cap_n, cap_cap;

  /* Woodbury factors */
  size_t r;              /* columns of U (2 per captured dof) */
  double *V;             /* ns x VX_PRECOND_MAX_RANK, column-major */
  int *Vnz;              /* per column its nonzero rows, ascending (same layout as V) */
  size_t *Vnz_len;       /* VX_PRECOND_MAX_RANK: their number */
  double *K, *Klu;       /* r x r (leading dimension VX_PRECOND_MAX_RANK) */
  size_t *Kperm;
  double *Cinv_d;        /* a_dd of each captured pair (r / 2) */

  /* log of captures (for checkpoints): dof and its a-vector */
  int *log_dof;
  size_t *log_start;     /* r / 2 + 1 offsets into log_col/log_val */
  int *log_col;
  double *log_val;
  size_t log_n, log_cap;

  /* work */
  double *ws, *wy, *wr; /* ns each */
  size_t work_ns;
  cholmod_dense *Bd, *Xd, *Yd, *Ed;

  /* the base factor's tree, for the captures' sparse forward solves */
  vx__pc_tree tree;

  /* statistics */
  long captures, syncs;
} vx_precond;

/* The preconditioner's solve with its base factor (sys of cholmod_solve2,
 * Bd -> Xd, serialized as vx__chol_solve) and the status of its failure. */
int vx__pc_solve2(vx_precond *pc, cholmod_common *cm, int sys);
vx_status vx__pc_cholmod_fail(const cholmod_common *cm, const char *what);

/* x = L^-1 P u for the base factor (u in slot space): through the
 * elimination tree on a supernodal factor, CHOLMOD's solve otherwise. */
vx_status vx__pc_lsolve(vx_precond *pc, cholmod_common *cm, const double *u, double *x);

/* The nonzero rows of Woodbury column c (pc->Vnz, pc->Vnz_len). */
void vx__pc_index_column(vx_precond *pc, size_t c);

void vx__pc_free(vx_precond *pc, cholmod_common *cm);

/* A new base: L (already factorized, owned by the caller) is the factor of
 * H + tau I for the current network; slots are the vertex indices. */
vx_status vx__pc_reset(vx_precond *pc, cholmod_common *cm, cholmod_factor *L,
                       const vx_network *net, const vx_hessian_pattern *pat,
                       const double *values, double tau, unsigned long long hash);

/* Bring the slot map and the captured rows up to date with the current
 * network (pattern pat with the current values, topology fingerprint
 * hash). *rebuild = 1 when the base cannot represent it any more (more new
 * vertices than free slots, rank above VX_PRECOND_MAX_RANK, a singular
 * capacitance matrix): the caller refactors. */
vx_status vx__pc_sync(vx_precond *pc, cholmod_common *cm, const vx_network *net,
                      const vx_hessian_pattern *pat, const double *values,
                      unsigned long long hash, int *rebuild);

/* out = M^-1 in, both 2 nv vectors of the current network. */
vx_status vx__pc_apply(vx_precond *pc, cholmod_common *cm, const double *in, double *out);

/* A preconditioner as a checkpoint stores it (section "precond",
 * docs/file-format.md): the base matrix, the slots and the captures. */
typedef struct vx__pc_saved {
  int valid;
  size_t nslot, bnnz, nv, log_n;
  double tau0;
  unsigned long long hash, base_hash, map_hash;
  int *colptr, *rowind, *vslot, *log_dof, *log_col;
  double *val, *slot_pos, *log_val;
  long *slot_vid;
  size_t *log_start;
} vx__pc_saved;

vx_status vx__pc_print(FILE *f, const vx_precond *pc);
vx_status vx__pc_parse(vx_reader *r, vx__pc_saved *sv);
void vx__pc_saved_free(vx__pc_saved *sv);
/* Install the saved state on L, the factor of its base matrix. */
vx_status vx__pc_restore(vx_precond *pc, cholmod_common *cm, cholmod_factor *L,
                         const vx__pc_saved *sv);

#endif
