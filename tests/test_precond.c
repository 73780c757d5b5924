/* The lagged-factor preconditioner across topology changes (precond.h,
 * docs/solver.md): the Woodbury-corrected inverse equals the inverse of the
 * matrix it defines, new vertices take the slots of vanished ones, and a
 * checkpoint restores it bitwise. White-box: links the internal library. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "precond.h"
#include "protocol_internal.h"
#include "solver_internal.h"
#include "testutil.h"

/* The explicit matrix M of a preconditioner (slot space, dense ns x ns):
 * the base plus tau0 I, then every captured row in log order, each entry
 * taken unless its column was captured before (precond.h). */
static double *explicit_m(const vx_precond *pc)
{
  size_t ns = pc->ns, d, i, k;
  double *M = calloc(ns * ns, sizeof(double));
  unsigned char *cap = calloc(ns, 1);
  for (d = 0; d < ns; d++)
    for (k = pc->brow_start[d]; k < pc->brow_start[d + 1]; k++)
      M[d * ns + (size_t)pc->brow_col[k]] = pc->brow_val[k];
  for (i = 0; i < pc->log_n; i++) {
    size_t a = pc->log_start[i], n = pc->log_start[i + 1] - a, j;
    double *row = calloc(ns, sizeof(double));
    d = (size_t)pc->log_dof[i];
    for (k = 0; k < n; k++) row[pc->log_col[a + k]] = pc->log_val[a + k];
    for (j = 0; j < ns; j++) {
      if (j != d && cap[j]) continue;
      M[d * ns + j] = row[j];
      M[j * ns + d] = row[j];
    }
    cap[d] = 1;
    free(row);
  }
  free(cap);
  return M;
}

/* Relative residual |M z - b| / |b| of z = M^-1 b from the preconditioner,
 * for a deterministic b over the current vertices. */
static double woodbury_residual(vx_precond *pc, cholmod_common *cm, size_t nv)
{
  size_t ns = pc->ns, v, i, j;
  double *b = malloc(2 * nv * sizeof(double)), *z = malloc(2 * nv * sizeof(double));
  double *bs = calloc(ns, sizeof(double)), *zs = calloc(ns, sizeof(double));
  double *M = explicit_m(pc), rn = 0, bn = 0;
  vxt_rng r = {77};
  for (i = 0; i < 2 * nv; i++) b[i] = vxt_normal(&r);
  if (vx__pc_apply(pc, cm, b, z) != VX_OK) return INFINITY;
  for (v = 0; v < nv; v++)
    for (i = 0; i < 2; i++) {
      bs[2 * (size_t)pc->vslot[v] + i] = b[2 * v + i];
      zs[2 * (size_t)pc->vslot[v] + i] = z[2 * v + i];
    }
  for (i = 0; i < ns; i++) {
    double s = 0;
    for (j = 0; j < ns; j++) s += M[i * ns + j] * zs[j];
    rn += (s - bs[i]) * (s - bs[i]);
    bn += bs[i] * bs[i];
  }
  free(b);
  free(z);
  free(bs);
  free(zs);
  free(M);
  return sqrt(rn / bn);
}

/* Factor H + tau I of net and make it the base of pc. */
static int base_of(vx_precond *pc, cholmod_common *cm, cholmod_factor **L, vx_network *net,
                   vx_hessian_pattern *pat, double tau)
{
  size_t n = pat->ndof;
  double *g = malloc(n * sizeof(double)), beta[2] = {tau, 0};
  cholmod_sparse *A = cholmod_allocate_sparse(n, n, pat->nnz, 1, 1, 1, CHOLMOD_REAL, cm);
  int ok;
  memcpy(A->p, pat->colptr, (n + 1) * sizeof(int));
  memcpy(A->i, pat->rowind, pat->nnz * sizeof(int));
  vx__hessian_assemble(net, pat, A->x, g, 0);
  *L = cholmod_analyze(A, cm);
  ok = *L && cholmod_factorize_p(A, beta, NULL, 0, *L, cm) && cm->status == CHOLMOD_OK;
  ok = ok && vx__pc_reset(pc, cm, *L, net, pat, A->x, tau, vx__topology_hash(net)) == VX_OK;
  cholmod_free_sparse(&A, cm);
  free(g);
  return ok;
}

/* Sync pc to the current network; returns the rebuild flag (-1 on error). */
static int sync_to(vx_precond *pc, cholmod_common *cm, vx_network *net, vx_hessian_pattern *pat)
{
  double *vals, *g;
  int rebuild = 0;
  vx_status st;
  if (vx__hessian_pattern_build(net, pat) != VX_OK) return -1;
  vals = malloc(pat->nnz * sizeof(double));
  g = malloc(pat->ndof * sizeof(double));
  vx__hessian_assemble(net, pat, vals, g, 0);
  st = vx__pc_sync(pc, cm, net, pat, vals, vx__topology_hash(net), &rebuild);
  free(vals);
  free(g);
  return st == VX_OK ? rebuild : -1;
}

/* A forced T1 keeps vertex ids: the two ends' rows are captured (rank 8)
 * and M^-1 from the Woodbury identity inverts the matrix M it defines to
 * round-off (tau = 1e-2 keeps M well conditioned: the identity's accuracy
 * is then ~1e-13, the tolerance 1e-9 leaves room for the conditioning of
 * the capacitance matrix). A merge and split (fresh ids) reuse the slots
 * of the vanished vertices. */
static void test_woodbury(void)
{
  vx_network *net;
  vx_solver *s;
  vx_precond pc;
  cholmod_common cm;
  cholmod_factor *L = NULL;
  vx_hessian_pattern pat;
  vx_topology_options to;
  vx_event_counts counts;
  vxt_rng r = {5};
  size_t i, nv;
  int changed = 0, rb;
  double res;
  memset(&pc, 0, sizeof pc);
  memset(&pat, 0, sizeof pat);
  cholmod_start(&cm);
  cm.print = 0;
  cm.error_handler = NULL;
  if (vx_network_create_hexagonal(&net, 6, 6, NULL) != VX_OK) return;
  for (i = 0; i < vx_network_bond_count(net); i++)
    vx_network_set_tension(net, i, 0.12 + 0.03 * vxt_normal(&r));
  vx_solver_create(&s, NULL);
  VXT_STATUS(vx_solver_relax(s, net, NULL), VX_OK, "relax the perturbed network");
  VXT_CHECK(vx__hessian_pattern_build(net, &pat) == VX_OK, "pattern");
  VXT_CHECK(base_of(&pc, &cm, &L, net, &pat, 1e-2), "base factor");
  res = woodbury_residual(&pc, &cm, vx_network_vertex_count(net));
  VXT_CHECK(res < 1e-12, "plain base: |M z - b|/|b| = %.2e", res);
  /* forced T1 of bond 7: same ids, pattern changed at its two ends */
  VXT_STATUS(vx_network_t1(net, 7, 1, 0.05, 0), VX_OK, "forced T1");
  rb = sync_to(&pc, &cm, net, &pat);
  VXT_CHECK(rb == 0, "the slot map absorbs a forced T1 (rebuild %d)", rb);
  VXT_CHECK(pc.r == 8, "rank 8 for the two captured vertices (r = %zu)", pc.r);
  res = woodbury_residual(&pc, &cm, vx_network_vertex_count(net));
  VXT_CHECK(res < 1e-9, "after the T1: |M z - b|/|b| = %.2e", res);
  /* merge + split by the topology module: new ids take the freed slots */
  nv = vx_network_vertex_count(net);
  vx_topology_options_init(&to);
  to.l_t1 = 0.06; /* merges the bond just made (length 0.05) */
  to.l_new = 0.12;
  to.delta_lambda = 0;
  to.a_min = 0;
  to.constant_cell_number = 0;
  memset(&counts, 0, sizeof counts);
  VXT_STATUS(vx_topology_apply(net, &to, NULL, NULL, 0, &counts, &changed), VX_OK,
             "merge and split");
  VXT_CHECK(changed && counts.merges >= 1, "a merge happened (%zu merges, %zu splits/T1)",
            counts.merges, counts.t1 + counts.t1_reverted + counts.splits);
  rb = sync_to(&pc, &cm, net, &pat);
  VXT_CHECK(rb == 0, "no rebuild after merge and split (vertices %zu -> %zu)", nv,
            vx_network_vertex_count(net));
  res = woodbury_residual(&pc, &cm, vx_network_vertex_count(net));
  VXT_CHECK(res < 1e-9, "after merge and split: |M z - b|/|b| = %.2e (rank %zu)", res, pc.r);
  vx__pc_free(&pc, &cm);
  vx__hessian_pattern_free(&pat);
  if (L) cholmod_free_factor(&L, &cm);
  cholmod_finish(&cm);
  vx_solver_destroy(s);
  vx_network_destroy(net);
}

/* A checkpoint taken while the preconditioner holds captured rows resumes
 * bitwise: 30 steps after the load equal 30 steps of the uninterrupted
 * run, positions and tensions compared with ==. */
static void test_checkpoint_with_captures(void)
{
  vx_network *net, *net2 = NULL;
  vx_protocol *p, *p2 = NULL;
  vx_protocol_options o;
  const char *path = "test_precond.ckpt";
  size_t i, n, steps = 0, diff = 0;
  double *a, *b;
  vx_network_create_hexagonal(&net, 10, 10, NULL);
  vx_protocol_options_init(&o);
  o.seed = 11;
  VXT_STATUS(vx_protocol_create(&p, net, &o), VX_OK, "protocol");
  /* run until the solver's preconditioner holds captured rows */
  while (steps < 3000 && !(p->solver->pc.valid && p->solver->pc.log_n > 0)) {
    if (vx_protocol_step(p) != VX_OK) break;
    steps++;
  }
  VXT_CHECK(p->solver->pc.valid && p->solver->pc.log_n > 0,
            "captured rows after %zu steps (rank %zu)", steps, p->solver->pc.r);
  VXT_STATUS(vx_protocol_save(p, path), VX_OK, "save");
  VXT_STATUS(vx_protocol_load(&p2, &net2, path), VX_OK, "load");
  VXT_CHECK(p2 && p2->solver->pc.valid && p2->solver->pc.r == p->solver->pc.r,
            "loaded preconditioner has the same rank");
  for (i = 0; i < 30; i++) {
    VXT_STATUS(vx_protocol_step(p), VX_OK, "step (uninterrupted)");
    VXT_STATUS(vx_protocol_step(p2), VX_OK, "step (resumed)");
  }
  n = vx_network_vertex_count(net);
  VXT_CHECK(n == vx_network_vertex_count(net2), "same vertex count");
  a = malloc(2 * n * sizeof(double));
  b = malloc(2 * n * sizeof(double));
  vx_network_get_positions(net, a);
  vx_network_get_positions(net2, b);
  for (i = 0; i < 2 * n; i++) diff += a[i] != b[i];
  for (i = 0; i < vx_network_bond_count(net); i++)
    diff += vx_network_tension(net, i) != vx_network_tension(net2, i);
  VXT_CHECK(diff == 0, "resumed run bitwise equal (%zu differing numbers)", diff);
  free(a);
  free(b);
  remove(path);
  vx_protocol_destroy(p2);
  vx_network_destroy(net2);
  vx_protocol_destroy(p);
  vx_network_destroy(net);
}

/* The captures' forward solve with a sparse right-hand side
 * (precond_tree.c) against CHOLMOD's full one on the supernodal factor of
 * a 24x24 Hessian: the same sums in another order, so equal to round-off
 * (relative 1e-12 of the solution's largest entry; the triangular solve
 * of a well-conditioned factor loses no more than a few digits), for unit
 * vectors (a capture's first column) and few-row vectors (its second). */
static void test_sparse_forward(void)
{
  vx_network *net;
  cholmod_common cm;
  cholmod_factor *L;
  cholmod_sparse *A;
  cholmod_dense *B, *X = NULL, *Y = NULL, *E = NULL;
  vx_hessian_pattern pat;
  vx__pc_tree tree;
  vxt_rng r = {9};
  double beta[2] = {1e-2, 0}, worst = 0, *g;
  size_t n, b, trial, k;
  memset(&pat, 0, sizeof pat);
  memset(&tree, 0, sizeof tree);
  cholmod_start(&cm);
  cm.print = 0;
  cm.error_handler = NULL;
  cm.supernodal = CHOLMOD_SUPERNODAL;
  vx_network_create_hexagonal(&net, 24, 24, NULL);
  for (b = 0; b < net->nb; b++) vx_network_set_tension(net, b, 0.12 + 0.03 * vxt_normal(&r));
  VXT_STATUS(vx__hessian_pattern_build(net, &pat), VX_OK, "pattern");
  n = pat.ndof;
  A = cholmod_allocate_sparse(n, n, pat.nnz, 1, 1, 1, CHOLMOD_REAL, &cm);
  g = malloc(n * sizeof(double));
  memcpy(A->p, pat.colptr, (n + 1) * sizeof(int));
  memcpy(A->i, pat.rowind, pat.nnz * sizeof(int));
  vx__hessian_assemble(net, &pat, A->x, g, 0);
  L = cholmod_analyze(A, &cm);
  VXT_CHECK(L && cholmod_factorize_p(A, beta, NULL, 0, L, &cm) && L->is_super && L->is_ll,
            "supernodal LL' factor of H + 1e-2 I (%zu unknowns, %zu supernodes)", n,
            L ? L->nsuper : 0);
  B = cholmod_zeros(n, 1, CHOLMOD_REAL, &cm);
  for (trial = 0; trial < 40; trial++) {
    double *x = calloc(n, sizeof(double)), *bx = B->x, xmax = 0, d = 0;
    size_t nz = trial < 20 ? 1 : 2 + trial % 7;
    memset(bx, 0, n * sizeof(double));
    for (k = 0; k < nz; k++) {
      size_t i = (size_t)(vxt_uniform(&r) * (double)n) % n;
      bx[i] = x[i] = trial < 20 ? 1 : vxt_normal(&r);
    }
    VXT_STATUS(vx__pc_forward_sparse(&tree, L, x), VX_OK, "sparse forward solve");
    cholmod_solve2(CHOLMOD_L, L, B, NULL, &X, NULL, &Y, &E, &cm);
    for (k = 0; k < n; k++) {
      double xr = ((double *)X->x)[k];
      if (fabs(xr) > xmax) xmax = fabs(xr);
      if (fabs(x[k] - xr) > d) d = fabs(x[k] - xr);
    }
    if (d / xmax > worst) worst = d / xmax;
    free(x);
  }
  VXT_CHECK(worst < 1e-12, "40 sparse right-hand sides: largest difference %.2g (relative) < 1e-12",
            worst);
  vx__pc_tree_free(&tree);
  cholmod_free_dense(&B, &cm);
  cholmod_free_dense(&X, &cm);
  cholmod_free_dense(&Y, &cm);
  cholmod_free_dense(&E, &cm);
  cholmod_free_factor(&L, &cm);
  cholmod_free_sparse(&A, &cm);
  cholmod_finish(&cm);
  vx__hessian_pattern_free(&pat);
  vx_network_destroy(net);
  free(g);
}

static const vxt_case cases[] = {
    VXT_CASE(test_woodbury),
    VXT_CASE(test_sparse_forward),
    VXT_CASE(test_checkpoint_with_captures),
};

int main(int argc, char **argv)
{
  return vxt_main(argc, argv, "precond", cases, VXT_NCASES(cases));
}
