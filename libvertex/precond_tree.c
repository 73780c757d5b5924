/* The Woodbury columns V = L^-1 P u of the preconditioner's captures
 * (precond.h): forward solves with a sparse right-hand side on a
 * supernodal factor, and the nonzero rows of the result. A capture's u is
 * nonzero on one or a few rows; y = L^-1 P u is nonzero only on the
 * elimination-tree ancestors of those rows, so the solve visits only the
 * supernodes on their paths to the root (the reach of Gilbert and Peierls,
 * by supernodes) instead of all of L. At 30x30 a full forward solve cost
 * 0.16 ms and the captures made 11% of a step (docs/performance.md
 * section 7); through the tree 0.087 ms. */
#include "precond.h"

#include <string.h>

void vx__pc_tree_free(vx__pc_tree *t)
{
  vx__free(t->col_super);
  vx__free(t->parent);
  vx__free(t->mark);
  memset(t, 0, sizeof *t);
}

/* The supernode of every column and the parent of every supernode (the
 * supernode of its first row below the diagonal block; -1 at a root). */
static vx_status vx__pc_tree_build(vx__pc_tree *t, const cholmod_factor *L)
{
  const int *super = L->super, *pi = L->pi, *ls = L->s;
  size_t ns = L->nsuper, n = L->n, s;
  vx__pc_tree_free(t);
  t->col_super = vx__malloc_array(n + 1, sizeof(int));
  t->parent = vx__malloc_array(ns + 1, sizeof(int));
  t->mark = vx__calloc(ns + 1, 1);
  if (!t->col_super || !t->parent || !t->mark) {
    vx__pc_tree_free(t);
    return vx__pc_nomem("elimination tree");
  }
  for (s = 0; s < ns; s++) {
    int k;
    for (k = super[s]; k < super[s + 1]; k++) t->col_super[k] = (int)s;
  }
  for (s = 0; s < ns; s++) {
    int nscol = super[s + 1] - super[s], nsrow = pi[s + 1] - pi[s];
    t->parent[s] = nsrow > nscol ? t->col_super[ls[pi[s] + nscol]] : -1;
  }
  t->n = n;
  t->nsuper = ns;
  t->ready = 1;
  return VX_OK;
}

vx_status vx__pc_forward_sparse(vx__pc_tree *t, const cholmod_factor *L, double *x)
{
  const int *super = L->super, *pi = L->pi, *px = L->px, *ls = L->s;
  const double *lx = L->x;
  size_t n = L->n, k, s;
  vx_status st;
  if (!t->ready && (st = vx__pc_tree_build(t, L)) != VX_OK) return st;
  /* mark the paths from the nonzeros to the root (a path already marked
   * from above stops the walk) */
  for (k = 0; k < n; k++) {
    int q;
    if (x[k] == 0) continue;
    for (q = t->col_super[k]; q >= 0 && !t->mark[q]; q = t->parent[q]) t->mark[q] = 1;
  }
  /* the supernodes in index order: a parent comes after its children */
  for (s = 0; s < t->nsuper; s++) {
    const double *a;
    const int *rows;
    int nscol, nsrow, j, i;
    double *x1;
    if (!t->mark[s]) continue;
    t->mark[s] = 0;
    nscol = super[s + 1] - super[s];
    nsrow = pi[s + 1] - pi[s];
    a = lx + px[s];
    rows = ls + pi[s];
    x1 = x + super[s];
    for (j = 0; j < nscol; j++) {
      const double *col = a + (size_t)j * (size_t)nsrow;
      double xj = x1[j] / col[j];
      x1[j] = xj;
      if (xj == 0) continue;
      for (i = j + 1; i < nscol; i++) x1[i] -= col[i] * xj;
      for (i = nscol; i < nsrow; i++) x[rows[i]] -= col[i] * xj;
    }
  }
  return VX_OK;
}

/* x = L^-1 P u (u in slot space, overwritten by nothing). */
vx_status vx__pc_lsolve(vx_precond *pc, cholmod_common *cm, const double *u, double *x)
{
  size_t k, n = pc->ns;
  const int *perm = pc->L->Perm;
  double *b = pc->Bd->x;
  if (pc->L->is_super) {
    /* u has a few nonzeros: only their paths in the elimination tree */
    for (k = 0; k < n; k++) x[k] = u[perm ? perm[k] : (int)k];
    return vx__pc_forward_sparse(&pc->tree, pc->L, x);
  }
  for (k = 0; k < n; k++) b[k] = u[perm ? perm[k] : (int)k];
  if (!vx__pc_solve2(pc, cm, CHOLMOD_L)) return vx__pc_cholmod_fail(cm, "forward solve");
  memcpy(x, pc->Xd->x, n * sizeof(double));
  return VX_OK;
}

/* The nonzero rows of Woodbury column c. A column L^-1 P u is nonzero only
 * on the elimination-tree ancestors of u's rows (a small part of ns), and
 * its exact zeros add exactly nothing to a sum: the products with V run
 * over these rows, in ascending order, bitwise as over all of them. */
void vx__pc_index_column(vx_precond *pc, size_t c)
{
  const double *v = pc->V + c * pc->ns;
  int *nz = pc->Vnz + c * pc->ns;
  size_t k, m = 0;
  for (k = 0; k < pc->ns; k++)
    if (v[k] != 0) nz[m++] = (int)k;
  pc->Vnz_len[c] = m;
}
