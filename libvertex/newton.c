/* Newton's method with the sparse analytic Hessian factored by CHOLMOD
 * (solver.md, "Newton design"). */
#include "newton_internal.h"

#include <float.h>
#include <math.h>
#include <string.h>

#define VX_NEWTON_DEFAULT_ITER 200
/* Shift after a failed factorization: max(4 tau, this * mean(H_ii)). */
#define VX_NEWTON_SHIFT_RESTART 1e-3
/* Above this shift (relative to mean(H_ii)) Newton falls back to FIRE. */
#define VX_NEWTON_SHIFT_MAX 1e6
#define VX_NEWTON_LM_FLOOR 1e-6     /* smallest grown LM shift / mean(H_ii) */
#define VX_NEWTON_COLLAPSE 1e-6     /* bond / mean bond: collapsed (standalone relaxations) */
#define VX_NEWTON_ARMIJO 1e-4       /* Armijo constant c1 */
#define VX_NEWTON_ROUNDOFF 1e3      /* |predicted dW| < this eps |W|: round-off regime */
#define VX_NEWTON_MAX_BACKTRACK 40  /* halvings in one line search */
#define VX_NEWTON_FIRE_BURST 500    /* FIRE steps in one fallback burst */
#define VX_NEWTON_MAX_FALLBACKS 5   /* FIRE bursts or saddle escapes per relaxation */
#define VX_NEWTON_INVERSE_ITER 30   /* inverse iterations for negative curvature */
#define VX_NEWTON_FORCING_SAFETY 0.1 /* eta f_max reaches this fraction of the tolerance */
#define VX_NEWTON_SADDLE_STEP 0.05  /* saddle escape: displacement / mean bond length */
/* A lagged factor made at shift tau0 preconditions H + tau I up to
 * tau = 4 tau0 + this * mean(H_ii): a shift far below the stiff modes
 * changes the preconditioned spectrum by (1 + tau / lambda) only. */
#define VX_NEWTON_PCG_SHIFT 1e-3
/* Local relaxation (local.h): trigger ratio max force / rms force, seed
 * threshold (fraction of the max force), seeds (rings and iterations in
 * newton_internal.h), passes before one global iteration and in one
 * relaxation. */
#define VX_NEWTON_LOCAL_RATIO 10.0
#define VX_NEWTON_LOCAL_SEED 0.2
#define VX_NEWTON_LOCAL_SEEDS 8
#define VX_NEWTON_LOCAL_PASSES 3
#define VX_NEWTON_LOCAL_TOTAL 12

static vx_status vx__cholmod_status(vx_solver *s, const char *what)
{
  int st = s->cm.status;
  if (st == CHOLMOD_OUT_OF_MEMORY)
    return vx__fail(VX_ERR_NOMEM, "CHOLMOD ran out of memory in %s", what);
  return vx__fail(VX_ERR_NUMERIC, "CHOLMOD failed in %s (status %d)", what, st);
}

void vx__newton_free(vx_solver *s)
{
  vx__local_free(&s->local);
  vx__pc_free(&s->pc, s->cm_started ? &s->cm : NULL);
  if (s->cm_started) {
    if (s->L) cholmod_free_factor(&s->L, &s->cm);
    if (s->A) cholmod_free_sparse(&s->A, &s->cm);
    if (s->B) cholmod_free_dense(&s->B, &s->cm);
    if (s->X) cholmod_free_dense(&s->X, &s->cm);
    if (s->Y) cholmod_free_dense(&s->Y, &s->cm);
    if (s->E) cholmod_free_dense(&s->E, &s->cm);
    cholmod_finish(&s->cm);
    s->cm_started = 0;
  }
  vx__hessian_pattern_free(&s->pat);
  s->factor_ok = 0;
  vx__free(s->perm);
  s->perm = NULL;
  s->perm_n = 0;
  s->pat_hash = 0;
  s->L_hash = 0;
}

vx_status vx__newton_start(vx_solver *s)
{
  if (s->cm_started) return VX_OK;
  if (!cholmod_start(&s->cm)) return vx__fail(VX_ERR_NUMERIC, "cholmod_start failed");
  s->cm_started = 1;
  s->cm.print = 0;             /* the library never prints */
  s->cm.error_handler = NULL;  /* errors are read from cm.status */
  s->cm.final_ll = 1;          /* LL': simplicial LDL' hides indefiniteness */
  s->cm.supernodal = CHOLMOD_AUTO;
  s->cm.quick_return_if_not_posdef = 1;
  return VX_OK;
}

/* Symbolic analysis of the current pattern, with the chosen ordering. The
 * preconditioner borrows L, so it becomes invalid. */
static vx_status vx__newton_analyze(vx_solver *s, cholmod_sparse *A, vx_relax_stats *st)
{
  double t0 = vx__now();
  size_t n = s->pat.ndof;
  s->factor_ok = 0;
  s->pc.valid = 0;
  s->pc.L = NULL;
  s->L_hash = 0;
  if (s->L) cholmod_free_factor(&s->L, &s->cm);
  s->cm.nmethods = 1;
  s->cm.postorder = 1;
  if (s->opt.reuse_ordering && s->perm && s->perm_n == n) {
    s->cm.method[0].ordering = CHOLMOD_GIVEN;
    s->L = cholmod_analyze_p(A, s->perm, NULL, 0, &s->cm);
  } else {
    switch (s->opt.ordering) {
    case VX_ORDERING_METIS: s->cm.method[0].ordering = CHOLMOD_METIS; break;
    case VX_ORDERING_NATURAL: s->cm.method[0].ordering = CHOLMOD_NATURAL; break;
    case VX_ORDERING_AUTO: s->cm.nmethods = 0; break;
    case VX_ORDERING_AMD:
    default: s->cm.method[0].ordering = CHOLMOD_AMD; break;
    }
    s->L = cholmod_analyze(A, &s->cm);
    if (!s->L && s->opt.ordering == VX_ORDERING_METIS) {
      /* METIS not compiled into this CHOLMOD: AMD */
      s->cm.method[0].ordering = CHOLMOD_AMD;
      s->L = cholmod_analyze(A, &s->cm);
    }
  }
  st->seconds_analysis += vx__now() - t0;
  if (!s->L) return vx__cholmod_status(s, "cholmod_analyze");
  st->analyses++;
  s->L_hash = s->pat_hash;
  if (s->L->Perm) {
    int *q = vx__realloc_array(s->perm, n, sizeof(int));
    if (!q) return vx__fail(VX_ERR_NOMEM, "out of memory saving the ordering");
    memcpy(q, s->L->Perm, n * sizeof(int));
    s->perm = q;
    s->perm_n = n;
  }
  return VX_OK;
}

/* Make the pattern and matrix match the network's topology. The analysis
 * and factor of an earlier topology are kept: they precondition the new
 * one through the slot map (precond.h) until a refactorization. */
vx_status vx__newton_prepare(vx_solver *s, const vx_network *net, vx_relax_stats *st)
{
  unsigned long long h = vx__topology_hash(net);
  vx_status r;
  size_t n = 2 * net->nv;
  if (s->A && s->pat_hash == h && s->pat.ndof == n) return VX_OK;
  s->factor_ok = 0;
  s->pat_hash = 0;
  {
    /* the pattern is part of the symbolic work done once per topology */
    double t0 = vx__now();
    r = vx__hessian_pattern_build(net, &s->pat);
    st->seconds_analysis += vx__now() - t0;
  }
  if (r != VX_OK) {
    if (s->A) cholmod_free_sparse(&s->A, &s->cm);
    return r;
  }
  /* the matrix of the last pattern is reused when it is as large and has
   * room (a fresh one of ~10^5 entries is mapped and faulted in anew) */
  if (s->A && (s->A->nrow != n || s->A->nzmax < s->pat.nnz))
    cholmod_free_sparse(&s->A, &s->cm);
  if (!s->A) {
    s->A = cholmod_allocate_sparse(n, n, s->pat.nnz + s->pat.nnz / 8, 1, 1, 1, CHOLMOD_REAL, &s->cm);
    if (!s->A) return vx__cholmod_status(s, "cholmod_allocate_sparse");
  }
  memcpy(s->A->p, s->pat.colptr, (n + 1) * sizeof(int));
  memcpy(s->A->i, s->pat.rowind, s->pat.nnz * sizeof(int));
  if (!s->B || s->B->nrow != n) {
    if (s->B) cholmod_free_dense(&s->B, &s->cm);
    if (s->X) cholmod_free_dense(&s->X, &s->cm);
    if (s->Y) cholmod_free_dense(&s->Y, &s->cm);
    if (s->E) cholmod_free_dense(&s->E, &s->cm);
    s->B = cholmod_zeros(n, 1, CHOLMOD_REAL, &s->cm);
    if (!s->B) return vx__cholmod_status(s, "cholmod_zeros");
  }
  s->pat_hash = h;
  return VX_OK;
}

/* Factorize H + tau I (analysing the current pattern first if L is of an
 * earlier topology). Returns 1 if positive definite (L then also becomes
 * the preconditioner's new base), 0 if not, -1 on an error (*err set). */
int vx__newton_factor(vx_solver *s, const vx_network *net, double tau, vx_relax_stats *st,
                      vx_status *err)
{
  double beta[2] = {tau, 0}, t0;
  int ok;
  if (!s->L || s->L_hash != s->pat_hash || s->L->n != s->pat.ndof) {
    if ((*err = vx__newton_analyze(s, s->A, st)) != VX_OK) return -1;
  }
  s->pc.valid = 0;
  t0 = vx__now();
  ok = vx__chol_factorize(s->A, beta, s->L, &s->cm);
  st->seconds_factorize += vx__now() - t0;
  st->factorizations++;
  s->factor_ok = 0;
  if (s->cm.status == CHOLMOD_NOT_POSDEF || (ok && s->L->minor < s->L->n)) return 0;
  if (!ok || s->cm.status < 0) {
    *err = vx__cholmod_status(s, "cholmod_factorize_p");
    return -1;
  }
  s->factor_ok = 1;
  if ((*err = vx__pc_reset(&s->pc, &s->cm, s->L, net, &s->pat, s->A->x, tau, s->pat_hash)) !=
      VX_OK)
    return -1;
  return 1;
}

/* x = (H + tau I)^-1 b with the current factor. */
static vx_status vx__newton_solve(vx_solver *s, const double *b, double *x, size_t n,
                                  vx_relax_stats *st)
{
  double t0 = vx__now();
  int ok;
  memcpy(s->B->x, b, n * sizeof(double));
  ok = vx__chol_solve(CHOLMOD_A, s->L, s->B, &s->X, &s->Y, &s->E, &s->cm);
  st->seconds_solve += vx__now() - t0;
  if (!ok || !s->X) return vx__cholmod_status(s, "cholmod_solve2");
  memcpy(x, s->X->x, n * sizeof(double));
  return VX_OK;
}

/* y = H x with H stored as its upper triangle (CSC), each column's
 * diagonal its last entry (vx__hessian_pattern_build): the transpose part
 * of a column sums in a register, without a branch per entry. */
static void vx__sym_matvec(const vx_hessian_pattern *p, const double *val, const double *x,
                           double *y)
{
  size_t j;
  memset(y, 0, p->ndof * sizeof(double));
  for (j = 0; j < p->ndof; j++) {
    int k, last = p->colptr[j + 1] - 1;
    double xj = x[j], t = 0;
    for (k = p->colptr[j]; k < last; k++) {
      int i = p->rowind[k];
      y[i] += val[k] * xj;
      t += val[k] * x[i];
    }
    y[j] += t + val[last] * xj;
  }
}

static double vx__dot(size_t n, const double *a, const double *b)
{
  double s = 0;
  size_t i;
  for (i = 0; i < n; i++) s += a[i] * b[i];
  return s;
}

/* Mean bond length, the length scale of step caps. */
double vx__newton_mean_diag(const vx_solver *s)
{
  const double *val = s->A->x;
  double sd = 0;
  size_t i, n = s->pat.ndof;
  for (i = 0; i < n; i++) sd += val[s->pat.diag_slot[i]];
  sd = fabs(sd) / (double)n;
  return sd == 0 ? 1 : sd;
}

double vx__mean_bond(const vx_network *net)
{
  double sum = 0, l[2];
  size_t b;
  for (b = 0; b < net->nb; b++) {
    vx__bond_vector(net, (int)b, l);
    sum += sqrt(l[0] * l[0] + l[1] * l[1]);
  }
  return net->nb ? sum / (double)net->nb : 1.0;
}

/* Largest alpha <= 1 such that alpha p moves no vertex by more than
 * frac times the mean bond length lmean and, unless the relaxation stops at
 * bonds shorter than lstop (> 0: the protocol's T1 threshold), shrinks no
 * bond to less than half its length. The displacement cap is global, not
 * per bond: a per-bond displacement cap would let the shortest bond of the
 * network throttle every step, while the line search already rejects
 * steps that invert a cell. The bond guard only binds when a step would
 * collapse a bond: a full Newton step from far away can otherwise carry a
 * short bond through zero length into another basin (or onto the kink of
 * W at l = 0, where no step decreases the force), which a minimisation
 * from a displaced state must not do. Inside the protocol (lstop > 0) a
 * collapsing bond is the T1 mechanism: the relaxation stops when it
 * crosses lstop and the topology round merges every bond below it at
 * once. The guard there lets only the fastest-collapsing bond cross per
 * relaxation (the step is global): with it, a 10^4-cell step of the fast
 * stationary preparation of examples/speed ran out of the 20 topology
 * rounds at every sub-step depth; without it (as before the guard
 * existed) the same step takes 16-18 rounds. So it is off there. */
double vx__step_cap(const vx_network *net, const double *p, double frac, double lmean,
                    double lstop)
{
  double a = 1.0, lim = frac * lmean;
  size_t v, b;
  for (v = 0; v < net->nv; v++) {
    double d = sqrt(p[2 * v] * p[2 * v] + p[2 * v + 1] * p[2 * v + 1]);
    if (d * a > lim) a = lim / d;
  }
  for (b = 0; lstop <= 0 && b < net->nb; b++) {
    int m = net->bond_v[2 * b], n = net->bond_v[2 * b + 1];
    double l[2], dl[2], ll, ld, dd, disc, t;
    vx__bond_vector(net, (int)b, l);
    dl[0] = p[2 * n] - p[2 * m];
    dl[1] = p[2 * n + 1] - p[2 * m + 1];
    ll = l[0] * l[0] + l[1] * l[1];
    ld = l[0] * dl[0] + l[1] * dl[1];
    dd = dl[0] * dl[0] + dl[1] * dl[1];
    if (!(ll > 0) || ld >= 0) continue; /* zero-length bond, or the step lengthens it */
    /* |l + t dl|^2 = |l|^2 / 4: dd t^2 + 2 ld t + 3/4 ll = 0 */
    disc = ld * ld - 0.75 * ll * dd;
    if (disc < 0) continue; /* never reaches half its length */
    t = 0.75 * ll / (-ld + sqrt(disc)); /* the smaller positive root */
    if (t < a) a = t;
  }
  return a;
}

/* Negative-curvature direction of H by inverse iteration with the factor
 * of H + tau I (tau just large enough to be positive definite): the
 * eigenvector of the most negative eigenvalue dominates. Returns the
 * Rayleigh quotient v^T H v / v^T v, v in s->v. */
static double vx__negative_curvature(vx_solver *s, vx_network *net, double tau,
                                     vx_relax_stats *st, vx_status *err)
{
  size_t n = 2 * net->nv, i;
  int it;
  double *v = s->v, *w = s->p, nrm;
  *err = VX_OK;
  /* deterministic start vector */
  for (i = 0; i < n; i++) v[i] = sin(1.0 + 12.9898 * (double)i) + 0.5 * cos(3.3 * (double)i);
  vx__remove_mean(net->nv, v);
  for (it = 0; it < VX_NEWTON_INVERSE_ITER; it++) {
    nrm = sqrt(vx__dot(n, v, v));
    for (i = 0; i < n; i++) v[i] /= nrm;
    if ((*err = vx__newton_solve(s, v, w, n, st)) != VX_OK) return 0;
    vx__remove_mean(net->nv, w);
    memcpy(v, w, n * sizeof(double));
  }
  nrm = sqrt(vx__dot(n, v, v));
  for (i = 0; i < n; i++) v[i] /= nrm;
  vx__sym_matvec(&s->pat, s->A->x, v, w);
  (void)tau;
  return vx__dot(n, v, w);
}

/* Inexact Newton step with a lagged factor: solve (H + sigma I) x = b
 * (b mean-free) by conjugate gradients preconditioned with the last
 * Cholesky factor, to relative residual eta. Returns 1 on success, 0 when
 * CG needs more than maxit iterations, 2 when it meets non-positive
 * curvature (the caller refactors), -1 on a CHOLMOD error. */
static vx_status vx__newton_precondition(vx_solver *s, const double *r, double *z,
                                         vx_relax_stats *st)
{
  double t0 = vx__now();
  vx_status e = vx__pc_apply(&s->pc, &s->cm, r, z);
  st->seconds_solve += vx__now() - t0;
  return e;
}

int vx__newton_pcg(vx_solver *s, size_t nv, const double *b, double *x, double sigma,
                   double eta, int maxit, vx_relax_stats *st, vx_status *err)
{
  size_t n = 2 * nv, i;
  double *r = s->r, *z = s->z, *p = s->v, *q = s->q, rz, bn, t0;
  int it;
  *err = VX_OK;
  memset(x, 0, n * sizeof(double));
  memcpy(r, b, n * sizeof(double));
  bn = sqrt(vx__dot(n, b, b));
  if (bn == 0) return 1;
  if ((*err = vx__newton_precondition(s, r, z, st)) != VX_OK) return -1;
  vx__remove_mean(nv, z);
  memcpy(p, z, n * sizeof(double));
  rz = vx__dot(n, r, z);
  for (it = 0; it < maxit; it++) {
    double pq, alpha, rn, rz1, beta;
    t0 = vx__now();
    vx__sym_matvec(&s->pat, s->A->x, p, q);
    for (i = 0; i < n; i++) q[i] += sigma * p[i];
    st->seconds_solve += vx__now() - t0;
    st->pcg_iterations++;
    pq = vx__dot(n, p, q);
    if (!(pq > 0)) return 2; /* non-positive curvature: needs a shifted factor */
    alpha = rz / pq;
    for (i = 0; i < n; i++) {
      x[i] += alpha * p[i];
      r[i] -= alpha * q[i];
    }
    rn = sqrt(vx__dot(n, r, r));
    if (rn <= eta * bn) return 1;
    if ((*err = vx__newton_precondition(s, r, z, st)) != VX_OK) return -1;
    vx__remove_mean(nv, z);
    rz1 = vx__dot(n, r, z);
    beta = rz1 / rz;
    rz = rz1;
    for (i = 0; i < n; i++) p[i] = z[i] + beta * p[i];
  }
  return 0;
}

vx_status vx__solver_state_print(FILE *f, const vx_solver *s)
{
  if (!s->opt.lagged_factor || !s->pc.valid) {
    fprintf(f, "precond 0\n");
    return VX_OK;
  }
  return vx__pc_print(f, &s->pc);
}

vx_status vx__solver_state_import(vx_solver *s, const vx_network *net, const vx__pc_saved *sv)
{
  vx_relax_stats st;
  vx_status r;
  cholmod_sparse *A0;
  double beta[2];
  size_t ns;
  int ok;
  memset(&st, 0, sizeof st);
  if ((r = vx__solver_work(s, net->nv)) != VX_OK) return r;
  if ((r = vx__newton_start(s)) != VX_OK) return r;
  if ((r = vx__newton_prepare(s, net, &st)) != VX_OK) return r;
  if (!sv->valid) return VX_OK;
  /* refactor exactly the stored base matrix, then replay the captures */
  ns = 2 * sv->nslot;
  A0 = cholmod_allocate_sparse(ns, ns, sv->bnnz, 1, 1, 1, CHOLMOD_REAL, &s->cm);
  if (!A0) return vx__cholmod_status(s, "cholmod_allocate_sparse");
  memcpy(A0->p, sv->colptr, (ns + 1) * sizeof(int));
  memcpy(A0->i, sv->rowind, sv->bnnz * sizeof(int));
  memcpy(A0->x, sv->val, sv->bnnz * sizeof(double));
  r = vx__newton_analyze(s, A0, &st);
  if (r == VX_OK) {
    beta[0] = sv->tau0;
    beta[1] = 0;
    ok = vx__chol_factorize(A0, beta, s->L, &s->cm);
    if (!ok || s->cm.status < 0)
      r = s->cm.status == CHOLMOD_NOT_POSDEF
              ? vx__fail(VX_ERR_FORMAT, "stored preconditioner matrix is not positive definite")
              : vx__cholmod_status(s, "cholmod_factorize_p");
    else if (s->cm.status == CHOLMOD_NOT_POSDEF || s->L->minor < s->L->n)
      r = vx__fail(VX_ERR_FORMAT, "stored preconditioner matrix is not positive definite");
  }
  cholmod_free_sparse(&A0, &s->cm);
  if (r != VX_OK) return r;
  s->L_hash = sv->base_hash;
  s->factor_ok = 0;
  return vx__pc_restore(&s->pc, &s->cm, s->L, sv);
}

vx_status vx__solver_factor_values_import(vx_solver *s, const vx_network *net, size_t nnz,
                                          const double *values, double tau)
{
  vx_relax_stats st;
  vx__pc_saved sv;
  vx_status r;
  size_t v;
  memset(&st, 0, sizeof st);
  memset(&sv, 0, sizeof sv);
  if ((r = vx__newton_start(s)) != VX_OK) return r;
  if ((r = vx__newton_prepare(s, net, &st)) != VX_OK) return r;
  if (nnz != s->pat.nnz)
    return vx__fail(VX_ERR_FORMAT, "stored factor has %zu entries, the network's Hessian %zu",
                    nnz, s->pat.nnz);
  /* the base is the network's own pattern, every vertex in its own slot */
  sv.valid = 1;
  sv.nslot = net->nv;
  sv.bnnz = nnz;
  sv.nv = net->nv;
  sv.tau0 = tau;
  sv.hash = sv.base_hash = s->pat_hash;
  sv.colptr = s->pat.colptr;
  sv.rowind = s->pat.rowind;
  sv.val = (double *)values;
  sv.slot_pos = net->pos;
  sv.slot_vid = vx__malloc_array(net->nv ? net->nv : 1, sizeof(long));
  sv.vslot = vx__malloc_array(net->nv ? net->nv : 1, sizeof(int));
  sv.log_start = vx__calloc(1, sizeof(size_t));
  if (!sv.slot_vid || !sv.vslot || !sv.log_start) {
    r = vx__fail(VX_ERR_NOMEM, "out of memory importing a stored factor");
  } else {
    for (v = 0; v < net->nv; v++) {
      sv.slot_vid[v] = net->vid[v];
      sv.vslot[v] = (int)v;
    }
    r = vx__solver_state_import(s, net, &sv);
  }
  vx__free(sv.slot_vid);
  vx__free(sv.vslot);
  vx__free(sv.log_start);
  return r;
}

/* Local relaxation of the vertices that carry the residual when it is
 * concentrated: max force above VX_NEWTON_LOCAL_RATIO times the rms force
 * (the tension noise of one step gives a ratio of ~4 on 10^3 vertices).
 * Seeds: the vertices with at least VX_NEWTON_LOCAL_SEED of the max force
 * (at most VX_NEWTON_LOCAL_SEEDS), grown by one ring of cells; relaxed to
 * the level of the background (2 rms, not below ftol). */
static vx_status vx__newton_local(vx_solver *s, vx_network *net, const double *g, double fmx,
                                  double ftol, int *moved)
{
  size_t nv = net->nv, v, ns = 0;
  double sum = 0, rms, lim = VX_NEWTON_LOCAL_SEED * fmx;
  int seeds[VX_NEWTON_LOCAL_SEEDS];
  double sf[VX_NEWTON_LOCAL_SEEDS];
  *moved = 0;
  if (nv == 0) return VX_OK;
  for (v = 0; v < nv; v++) sum += g[2 * v] * g[2 * v] + g[2 * v + 1] * g[2 * v + 1];
  rms = sqrt(sum / (double)nv);
  if (!(fmx > VX_NEWTON_LOCAL_RATIO * rms)) return VX_OK;
  for (v = 0; v < nv; v++) {
    double f = sqrt(g[2 * v] * g[2 * v] + g[2 * v + 1] * g[2 * v + 1]);
    size_t j;
    if (!(f >= lim)) continue;
    /* keep the largest ones, in decreasing order */
    for (j = ns; j > 0 && sf[j - 1] < f; j--)
      if (j < VX_NEWTON_LOCAL_SEEDS) {
        seeds[j] = seeds[j - 1];
        sf[j] = sf[j - 1];
      }
    if (j < VX_NEWTON_LOCAL_SEEDS) {
      seeds[j] = (int)v;
      sf[j] = f;
      if (ns < VX_NEWTON_LOCAL_SEEDS) ns++;
    }
  }
  {
    long sb;
    /* (the caller checks for a stop at a short bond) */
    return vx__local_relax(&s->local, net, s->pat_hash, seeds, ns, VX_NEWTON_LOCAL_RINGS,
                           fmax(ftol, 2 * rms), VX_NEWTON_LOCAL_ITER, 0, &sb, moved);
  }
}

/* The state that the iterations of vx__relax_newton share. */
typedef struct {
  double ftol;      /* force tolerance */
  double tau;       /* Levenberg-Marquardt shift */
  double sigma_min; /* floor shift, VX_NEWTON_SIGMA_MIN mean(H_ii) */
  double meandiag;  /* mean(H_ii) (1 if zero) */
  double fbest;     /* smallest max force so far (its state in s->xbest) */
  double W, fmx;    /* energy and max force at x */
  int ls_fail;      /* line searches failed in a row */
  int fallbacks;    /* FIRE bursts and saddle escapes so far */
  int indefinite;   /* a failed factorization or non-positive curvature in CG */
  int local_total;  /* local pre-relaxation passes so far */
  const char *why;  /* why the iterations stopped unconverged */
} vx__newton_iter;

/* One iteration's Newton step, from its direction to its line search. */
typedef struct {
  double slope, pp;  /* g.p, p.p */
  double cap, lmean; /* step cap (vx__step_cap), mean bond length */
  double alpha, Wt;  /* accepted step length and its energy */
  int k;             /* halvings of the line search */
} vx__newton_step;

/* What a part of one iteration tells the loop of vx__relax_newton. */
enum {
  VX_NEWTON_FAILED = -1, /* an error: return its status */
  VX_NEWTON_GO,          /* go on with this iteration */
  VX_NEWTON_NEXT,        /* the next iteration (continue) */
  VX_NEWTON_STOP,        /* leave the iterations (break) */
  VX_NEWTON_FIRE         /* a FIRE burst (the reason in why) */
};

/* Hessian and gradient (s->A, s->g) at x, timed; returns the energy. */
static double vx__newton_assemble(vx_solver *s, vx_network *net, vx_relax_stats *st)
{
  double t0 = vx__now(), W;
  W = vx__hessian_assemble(net, &s->pat, s->A->x, s->g, 0);
  st->seconds_assembly += vx__now() - t0;
  return W;
}

/* A residual concentrated on a few vertices (a bond just split, a bond close
 * to collapse) is nonlinear there: relax it locally first, so that the
 * global step starts from a smooth residual. Updates ni->W and ni->fmx (and
 * the Hessian after a pass); an error at a stop at a short bond. */
static vx_status vx__newton_prerelax(vx_solver *s, vx_network *net, vx_relax_stats *st,
                                     vx__newton_iter *ni, int it)
{
  size_t nv = net->nv;
  double *g = s->g;
  int passes = 0, moved = 1;
  vx_status r;
  while (moved && passes < VX_NEWTON_LOCAL_PASSES && ni->local_total < VX_NEWTON_LOCAL_TOTAL) {
    if ((r = vx__newton_local(s, net, g, ni->fmx, ni->ftol, &moved)) != VX_OK) return r;
    if (!moved) break;
    passes++;
    ni->local_total++;
    if (s->opt.stop_bond_length > 0 && (st->short_bond = vx__solver_short_bond(s, net)) >= 0) {
      st->iterations += it;
      return vx__fail(VX_ERR_NOT_CONVERGED,
                      "Newton: bond %ld became shorter than stop_bond_length %g in a local "
                      "relaxation at iteration %d",
                      st->short_bond, s->opt.stop_bond_length, it);
    }
    ni->W = vx__energy_gradient(net, g);
    ni->fmx = vx__max_force(nv, g);
    if (!(ni->fmx >= ni->ftol)) break;
  }
  if (passes > 0) {
    ni->W = vx__newton_assemble(s, net, st);
    ni->fmx = vx__max_force(nv, g);
  }
  return VX_OK;
}

/* Saddle check at convergence: H + sigma_min I must be positive definite.
 * VX_NEWTON_STOP at a minimum (or no check), VX_NEWTON_NEXT after a move
 * along negative curvature, VX_NEWTON_FAILED with *r. */
static int vx__newton_saddle(vx_solver *s, vx_network *net, vx_relax_stats *st, vx__newton_iter *ni,
                             vx_status *r)
{
  size_t n = 2 * net->nv, i;
  double lam, *x = net->pos, *g = s->g;
  int pd;
  if (!s->opt.saddle_check || ni->fallbacks >= VX_NEWTON_MAX_FALLBACKS) return VX_NEWTON_STOP;
  /* round-off acceptance says nothing about curvature: not a trigger */
  if (s->opt.saddle_check == 1 && !ni->indefinite && !(st->fallbacks & ~VX_FALLBACK_ROUNDOFF))
    return VX_NEWTON_STOP;
  pd = vx__newton_factor(s, net, ni->sigma_min, st, r);
  if (pd < 0) return VX_NEWTON_FAILED;
  if (pd) return VX_NEWTON_STOP;
  /* find the shift that makes it definite, then the direction */
  ni->tau = VX_NEWTON_SHIFT_RESTART * ni->meandiag;
  while ((pd = vx__newton_factor(s, net, ni->tau, st, r)) == 0 &&
         ni->tau < VX_NEWTON_SHIFT_MAX * ni->meandiag)
    ni->tau *= 4;
  if (pd < 0) return VX_NEWTON_FAILED;
  if (!pd) return VX_NEWTON_STOP;
  lam = vx__negative_curvature(s, net, ni->tau, st, r);
  if (*r != VX_OK) return VX_NEWTON_FAILED;
  if (!(lam < -ni->sigma_min)) return VX_NEWTON_STOP; /* zero modes only: a true minimum */
  st->fallbacks |= VX_FALLBACK_SADDLE;
  ni->fallbacks++;
  {
    double a =
        vx__step_cap(net, s->v, VX_NEWTON_SADDLE_STEP, vx__mean_bond(net), s->opt.stop_bond_length);
    /* the move along negative curvature lowers W to second order */
    double *v = s->v, sgn = vx__dot(n, g, v) > 0 ? -1 : 1;
    for (i = 0; i < n; i++) x[i] += sgn * a * v[i];
  }
  ni->fbest = INFINITY;
  ni->tau = ni->sigma_min;
  return VX_NEWTON_NEXT;
}

/* whether the lagged factor preconditions H + tau I (VX_NEWTON_PCG_SHIFT) */
static int vx__newton_lagged_fits(const vx_solver *s, const vx__newton_iter *ni)
{
  return s->opt.lagged_factor && s->pc.valid && s->opt.max_pcg_iterations > 0 &&
         ni->tau <= 4 * s->pc.tau0 + VX_NEWTON_PCG_SHIFT * ni->meandiag;
}

/* The Newton direction p for -g, with sp->slope and sp->pp: the lagged
 * factor's conjugate gradients while it fits the shift, else a factorization
 * of H + tau I. VX_NEWTON_GO; VX_NEWTON_NEXT (tau grown) for an ascent
 * direction; VX_NEWTON_FIRE past the shift limit; VX_NEWTON_FAILED with *r. */
static int vx__newton_direction(vx_solver *s, vx_network *net, vx_relax_stats *st,
                                vx__newton_iter *ni, vx__newton_step *sp, vx_status *r)
{
  size_t n = 2 * net->nv, nv = net->nv, i;
  double *g = s->g, *p = s->p;
  int pd = 0;
  for (i = 0; i < n; i++) s->gtmp[i] = -g[i];
  vx__remove_mean(nv, s->gtmp);
  if (vx__newton_lagged_fits(s, ni)) {
    /* the factor of an earlier topology, through the slot map */
    int rebuild = 0;
    double t0 = vx__now();
    *r = vx__pc_sync(&s->pc, &s->cm, net, &s->pat, s->A->x, s->pat_hash, &rebuild);
    st->seconds_analysis += vx__now() - t0;
    if (*r != VX_OK) return VX_NEWTON_FAILED;
  }
  if (vx__newton_lagged_fits(s, ni)) {
    /* inexact Newton (Dembo, Eisenstat & Steihaug 1982): the forcing term
     * eta = min(0.1, f_max) keeps the convergence quadratic; it need not
     * be smaller than what brings the force below the tolerance, since
     * the next force is ~ eta f_max. The system is shifted by the current
     * Levenberg-Marquardt tau, as a fresh factorization would be; a
     * factor made at a much smaller shift is a poor preconditioner for
     * it, so a grown tau refactors instead. */
    double eta = fmin(0.1, fmax(ni->fmx, VX_NEWTON_FORCING_SAFETY * ni->ftol / ni->fmx));
    pd = vx__newton_pcg(s, nv, s->gtmp, p, ni->tau, eta, s->opt.max_pcg_iterations, st, r);
    if (pd < 0) return VX_NEWTON_FAILED;
    if (pd == 2) {
      ni->indefinite = 1;
      pd = 0;
    }
  }
  if (!pd) {
    /* factorize H + tau I, growing tau on NOT_POSDEF (solver.md step 2) */
    for (;;) {
      pd = vx__newton_factor(s, net, ni->tau, st, r);
      if (pd < 0) return VX_NEWTON_FAILED;
      if (pd) break;
      st->fallbacks |= VX_FALLBACK_SHIFT;
      ni->indefinite = 1;
      ni->tau = fmax(4 * ni->tau, VX_NEWTON_SHIFT_RESTART * ni->meandiag);
      if (ni->tau > VX_NEWTON_SHIFT_MAX * ni->meandiag) break;
    }
    if (!pd) {
      ni->why = "Hessian shift exceeded its limit";
      return VX_NEWTON_FIRE;
    }
    /* (a factorization that succeeded at a Levenberg-Marquardt shift says
     * nothing about the curvature at the minimum: only a failed one, or
     * non-positive curvature in CG, triggers the saddle check) */
    if ((*r = vx__newton_solve(s, s->gtmp, p, n, st)) != VX_OK) return VX_NEWTON_FAILED;
  }
  vx__remove_mean(nv, p);
  sp->slope = vx__dot(n, g, p);
  sp->pp = vx__dot(n, p, p);
  if (!(sp->slope < 0)) {
    ni->tau = fmax(4 * ni->tau, VX_NEWTON_SHIFT_RESTART * ni->meandiag);
    st->fallbacks |= VX_FALLBACK_SHIFT;
    s->pc.valid = 0; /* force a fresh, shifted factorization */
    return VX_NEWTON_NEXT;
  }
  return VX_NEWTON_GO;
}

/* Step cap, then backtracking Armijo line search on W (solver.md steps 3-4)
 * along p. VX_NEWTON_GO with x at the accepted step; after a failed search
 * x is restored: VX_NEWTON_NEXT with a grown tau, or VX_NEWTON_FIRE. */
static int vx__newton_line_search(vx_solver *s, vx_network *net, vx_relax_stats *st,
                                  vx__newton_iter *ni, vx__newton_step *sp)
{
  size_t n = 2 * net->nv, nv = net->nv, i;
  double alpha, slope = sp->slope, W = ni->W, *x = net->pos, *p = s->p, *x0 = s->x0;
  int k;
  sp->lmean = vx__mean_bond(net);
  sp->cap = vx__step_cap(net, p, VX_NEWTON_STEP_CAP, sp->lmean, s->opt.stop_bond_length);
  memcpy(x0, x, n * sizeof(double));
  alpha = sp->cap;
  for (k = 0; k < VX_NEWTON_MAX_BACKTRACK; k++, alpha *= 0.5) {
    int roundoff = fabs(alpha * slope) < VX_NEWTON_ROUNDOFF * DBL_EPSILON * fabs(W), positive;
    for (i = 0; i < n; i++) x[i] = x0[i] + alpha * p[i];
    sp->Wt = vx__energy_checked(net, &positive);
    if (!positive) continue;
    if (roundoff) {
      /* below round-off the energy cannot rank steps: accept on force */
      double ft;
      vx__energy_gradient(net, s->gtmp);
      ft = vx__max_force(nv, s->gtmp);
      if (ft < ni->fmx) {
        st->fallbacks |= VX_FALLBACK_ROUNDOFF;
        break;
      }
      continue;
    }
    if (sp->Wt <= W + VX_NEWTON_ARMIJO * alpha * slope) break;
  }
  sp->alpha = alpha;
  sp->k = k;
  if (k == VX_NEWTON_MAX_BACKTRACK) {
    memcpy(x, x0, n * sizeof(double));
    if (++ni->ls_fail >= 3) {
      ni->why = "line search failed repeatedly";
      return VX_NEWTON_FIRE;
    }
    ni->tau = fmax(16 * ni->tau, VX_NEWTON_SHIFT_RESTART * ni->meandiag);
    return VX_NEWTON_NEXT;
  }
  ni->ls_fail = 0;
  return VX_NEWTON_GO;
}

/* The stops at a short bond after a step (iteration it + 1). */
static vx_status vx__newton_bond_guard(vx_solver *s, vx_network *net, vx_relax_stats *st,
                                       double lmean, int it)
{
  if (!(s->opt.stop_bond_length > 0)) {
    /* a bond the guard of the step cap halves step after step is
     * collapsing (no minimum at finite length): stop before its 1/l
     * Hessian terms overflow; the solver appends the collapse note */
    long sb = vx__short_bond(net, VX_NEWTON_COLLAPSE * lmean);
    if (sb >= 0) {
      st->iterations += it + 1;
      return vx__fail(VX_ERR_NOT_CONVERGED,
                      "Newton: bond %ld shrank below %g of the mean bond length at "
                      "iteration %d",
                      sb, VX_NEWTON_COLLAPSE, it + 1);
    }
  }
  if (s->opt.stop_bond_length > 0 && (st->short_bond = vx__solver_short_bond(s, net)) >= 0) {
    st->iterations += it + 1;
    return vx__fail(VX_ERR_NOT_CONVERGED,
                    "Newton: bond %ld became shorter than stop_bond_length %g at iteration %d",
                    st->short_bond, s->opt.stop_bond_length, it + 1);
  }
  return VX_OK;
}

/* Levenberg-Marquardt update of the shift from the model quality
 * (solver.md step 6): predicted dW = a g.p + a^2/2 p.H.p, p.H.p = -g.p - tau p.p */
static void vx__newton_shift_update(const vx_solver *s, vx__newton_iter *ni,
                                    const vx__newton_step *sp)
{
  double alpha = sp->alpha, slope = sp->slope, pp = sp->pp, cap = sp->cap;
  double pred = alpha * slope + 0.5 * alpha * alpha * (-slope - ni->tau * pp);
  double act = sp->Wt - ni->W;
  double rho = pred != 0 ? act / pred : 1;
  int k = sp->k;
  if (cap < 0.5 && k == 0 && !(s->opt.stop_bond_length > 0)) {
    /* the step cap, not the model, limited the step: a step this
     * short tells nothing of the model's quality (rho ~ 1). (Only for
     * standalone relaxations, like the bond guard: inside the protocol
     * the relaxations start next to their minimum and the stop at
     * lstop handles collapsing bonds; one 10^4-cell step took 16-18
     * topology rounds with or without this rule.) Shift so
     * that the next step along p is about as long as this one:
     * |p(tau)| ~ |p| kappa / (kappa + tau) with kappa = p.H.p / p.p,
     * as a trust-region radius would (the soft modes that made p long
     * are damped, the direction turns toward the gradient) */
    double kappa = (-slope - ni->tau * pp) / pp;
    if (kappa > 0 && cap > 0)
      ni->tau = fmin(fmax(ni->tau, kappa * (1 / cap - 1)), VX_NEWTON_SHIFT_MAX * ni->meandiag);
  } else if (rho > 0.25 && k == 0)
    ni->tau = fmax(ni->sigma_min, ni->tau / 4);
  /* a step the line search had to cut by 4 or more is as bad a model
   * as a low rho: without this, a nearly singular soft mode made the
   * full step ~2^11 too long in every iteration and Newton crept */
  else if (k >= 2)
    ni->tau = fmax(4 * ni->tau, VX_NEWTON_LM_FLOOR * ni->meandiag);
  else if (rho < 0.25)
    ni->tau = fmax(2 * ni->tau, VX_NEWTON_LM_FLOOR * ni->meandiag);
}

vx_status vx__relax_newton(vx_solver *s, vx_network *net, vx_relax_stats *st)
{
  size_t n = 2 * net->nv, nv = net->nv;
  int max_iter = s->opt.max_iterations > 0 ? s->opt.max_iterations : VX_NEWTON_DEFAULT_ITER;
  double *x = net->pos, *g = s->g;
  vx__newton_iter ni = {0};
  vx__newton_step sp;
  int it, c;
  vx_status r;

  if (n == 0) return VX_OK;
  if ((r = vx__newton_start(s)) != VX_OK) return r;
  if ((r = vx__newton_prepare(s, net, st)) != VX_OK) return r;
  memcpy(s->xbest, x, n * sizeof(double));
  ni.ftol = s->opt.force_tolerance;
  ni.fbest = INFINITY;
  ni.fmx = INFINITY;
  ni.why = "iteration limit reached";

  for (it = 0; it < max_iter; it++) {
    ni.W = vx__newton_assemble(s, net, st);
    ni.fmx = vx__max_force(nv, g);
    if (ni.local_total < VX_NEWTON_LOCAL_TOTAL && isfinite(ni.fmx) && ni.fmx >= ni.ftol &&
        (r = vx__newton_prerelax(s, net, st, &ni, it)) != VX_OK)
      return r;
    if (!isfinite(ni.W) || !isfinite(ni.fmx)) {
      memcpy(x, s->xbest, n * sizeof(double));
      return vx__fail(VX_ERR_NUMERIC, "Newton: non-finite energy or force at iteration %d", it);
    }
    if (ni.fmx < ni.fbest) {
      ni.fbest = ni.fmx;
      memcpy(s->xbest, x, n * sizeof(double));
    }
    {
      ni.meandiag = vx__newton_mean_diag(s);
      ni.sigma_min = VX_NEWTON_SIGMA_MIN * ni.meandiag;
      if (ni.tau < ni.sigma_min) ni.tau = ni.sigma_min;
    }
    if (ni.fmx < ni.ftol) {
      if ((c = vx__newton_saddle(s, net, st, &ni, &r)) == VX_NEWTON_FAILED) return r;
      if (c == VX_NEWTON_STOP) break;
      continue;
    }
    if ((c = vx__newton_direction(s, net, st, &ni, &sp, &r)) == VX_NEWTON_FAILED) return r;
    if (c == VX_NEWTON_NEXT) continue;
    if (c == VX_NEWTON_FIRE) goto fire_fallback;
    if ((c = vx__newton_line_search(s, net, st, &ni, &sp)) == VX_NEWTON_NEXT) continue;
    if (c == VX_NEWTON_FIRE) goto fire_fallback;
    if ((r = vx__newton_bond_guard(s, net, st, sp.lmean, it)) != VX_OK) return r;
    vx__newton_shift_update(s, &ni, &sp);
    continue;

  fire_fallback:
    if (ni.fallbacks >= VX_NEWTON_MAX_FALLBACKS) break;
    ni.fallbacks++;
    st->fallbacks |= VX_FALLBACK_FIRE;
    r = vx__relax_fire(s, net, st, 0, VX_NEWTON_FIRE_BURST, ni.ftol);
    if (r != VX_OK && r != VX_ERR_NOT_CONVERGED) return r;
    /* FIRE leaves x at its own best state; track from there */
    ni.fbest = INFINITY;
    ni.tau = VX_NEWTON_SHIFT_RESTART * ni.meandiag;
    ni.ls_fail = 0;
  }
  st->iterations += it;
  if (ni.fmx < ni.ftol) return VX_OK;
  if (ni.fbest < ni.fmx) memcpy(x, s->xbest, n * sizeof(double));
  return vx__fail(VX_ERR_NOT_CONVERGED,
                  "Newton: max force %.3g above tolerance %.3g after %d iterations (%s); "
                  "best state kept",
                  fmin(ni.fbest, ni.fmx), ni.ftol, it, ni.why);
}
