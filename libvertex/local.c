/* Local relaxation of a patch of vertices (local.h; docs/solver.md). */
#include "local.h"

#include <float.h>
#include <math.h>
#include <string.h>

#define VX_LOCAL_ARMIJO 1e-4      /* Armijo constant c1 of the line search */
#define VX_LOCAL_BACKTRACK 30     /* halvings in one line search */
#define VX_LOCAL_STEP_CAP 0.5     /* max vertex displacement / mean patch bond */
#define VX_LOCAL_SHIFT_START 1e-6 /* first shift of an indefinite block / mean(H_ii) */
#define VX_LOCAL_SHIFT_MAX 1e6    /* largest shift / mean(H_ii) */
#define VX_LOCAL_ROUNDOFF 1e3     /* |predicted dW| < this eps |W|: round-off */

void vx__local_free(vx_local *lc)
{
  vx__free(lc->vc_start);
  vx__free(lc->vb_start);
  vx__free(lc->vc);
  vx__free(lc->vb);
  vx__free(lc->lidx);
  vx__free(lc->cmark);
  vx__free(lc->bmark);
  vx__free(lc->pv);
  vx__free(lc->pcell);
  vx__free(lc->pbond);
  vx__free(lc->H);
  vx__free(lc->g);
  vx__free(lc->p);
  vx__free(lc->x0);
  vx__free(lc->blk);
  memset(lc, 0, sizeof *lc);
}

static vx_status vx__local_nomem(void)
{
  return vx__fail(VX_ERR_NOMEM, "out of memory for a local relaxation");
}

/* Vertex -> cells and vertex -> bonds incidence of the current topology. */
static vx_status vx__local_incidence(vx_local *lc, const vx_network *net,
                                     unsigned long long hash)
{
  size_t nv = net->nv, c, b, k, ne = net->cell_start[net->nc];
  size_t *fill;
  if (lc->vc_start && lc->hash == hash && lc->nv == nv && lc->nc == net->nc && lc->nb == net->nb)
    return VX_OK;
  vx__local_free(lc);
  lc->vc_start = vx__calloc(nv + 1, sizeof(size_t));
  lc->vb_start = vx__calloc(nv + 1, sizeof(size_t));
  lc->vc = vx__malloc_array(ne ? ne : 1, sizeof(int));
  lc->vb = vx__malloc_array(2 * net->nb + 1, sizeof(int));
  lc->lidx = vx__malloc_array(nv ? nv : 1, sizeof(int));
  lc->cmark = vx__calloc(net->nc + 1, sizeof(unsigned));
  lc->bmark = vx__calloc(net->nb + 1, sizeof(unsigned));
  lc->pv = vx__malloc_array(nv ? nv : 1, sizeof(int));
  lc->pcell = vx__malloc_array(net->nc + 1, sizeof(int));
  lc->pbond = vx__malloc_array(net->nb + 1, sizeof(int));
  fill = vx__malloc_array(nv + 1, sizeof(size_t));
  if (!lc->vc_start || !lc->vb_start || !lc->vc || !lc->vb || !lc->lidx || !lc->cmark ||
      !lc->bmark || !lc->pv || !lc->pcell || !lc->pbond || !fill) {
    vx__free(fill);
    vx__local_free(lc);
    return vx__local_nomem();
  }
  for (c = 0; c < net->nc; c++)
    for (k = net->cell_start[c]; k < net->cell_start[c + 1]; k++)
      lc->vc_start[vx__edge_from(net, net->cell_edge[k]) + 1]++;
  for (b = 0; b < net->nb; b++) {
    lc->vb_start[net->bond_v[2 * b] + 1]++;
    lc->vb_start[net->bond_v[2 * b + 1] + 1]++;
  }
  for (k = 0; k < nv; k++) {
    lc->vc_start[k + 1] += lc->vc_start[k];
    lc->vb_start[k + 1] += lc->vb_start[k];
  }
  memcpy(fill, lc->vc_start, (nv + 1) * sizeof(size_t));
  for (c = 0; c < net->nc; c++)
    for (k = net->cell_start[c]; k < net->cell_start[c + 1]; k++)
      lc->vc[fill[vx__edge_from(net, net->cell_edge[k])]++] = (int)c;
  memcpy(fill, lc->vb_start, (nv + 1) * sizeof(size_t));
  for (b = 0; b < net->nb; b++) {
    lc->vb[fill[net->bond_v[2 * b]]++] = (int)b;
    lc->vb[fill[net->bond_v[2 * b + 1]]++] = (int)b;
  }
  vx__free(fill);
  for (k = 0; k < nv; k++) lc->lidx[k] = -1;
  lc->hash = hash;
  lc->nv = nv;
  lc->nc = net->nc;
  lc->nb = net->nb;
  return VX_OK;
}

/* The patch: seeds, grown by whole cells `rings` times; then the cells and
 * bonds that touch it (the only terms of W that its motion changes). */
static void vx__local_patch(vx_local *lc, const vx_network *net, const int *seeds,
                            size_t nseeds, int rings)
{
  size_t i, k, from = 0;
  int r;
  lc->npv = lc->npc = lc->npb = 0;
  for (i = 0; i < nseeds; i++) {
    int v = seeds[i];
    if (v < 0 || (size_t)v >= net->nv || lc->lidx[v] >= 0) continue;
    lc->lidx[v] = (int)lc->npv;
    lc->pv[lc->npv++] = v;
  }
  for (r = 0; r < rings; r++) {
    size_t to = lc->npv;
    for (i = from; i < to; i++) {
      int v = lc->pv[i];
      for (k = lc->vc_start[v]; k < lc->vc_start[v + 1]; k++) {
        size_t c = (size_t)lc->vc[k], e;
        for (e = net->cell_start[c]; e < net->cell_start[c + 1]; e++) {
          int w = vx__edge_from(net, net->cell_edge[e]);
          if (lc->lidx[w] >= 0) continue;
          lc->lidx[w] = (int)lc->npv;
          lc->pv[lc->npv++] = w;
        }
      }
    }
    from = to;
  }
  lc->stamp++;
  if (lc->stamp == 0) {
    memset(lc->cmark, 0, (net->nc + 1) * sizeof(unsigned));
    memset(lc->bmark, 0, (net->nb + 1) * sizeof(unsigned));
    lc->stamp = 1;
  }
  for (i = 0; i < lc->npv; i++) {
    int v = lc->pv[i];
    for (k = lc->vc_start[v]; k < lc->vc_start[v + 1]; k++) {
      int c = lc->vc[k];
      if (lc->cmark[c] == lc->stamp) continue;
      lc->cmark[c] = lc->stamp;
      lc->pcell[lc->npc++] = c;
    }
    for (k = lc->vb_start[v]; k < lc->vb_start[v + 1]; k++) {
      int b = lc->vb[k];
      if (lc->bmark[b] == lc->stamp) continue;
      lc->bmark[b] = lc->stamp;
      lc->pbond[lc->npb++] = b;
    }
  }
}

/* Energy of the touched terms; 0 in *ok if a touched cell is not positive. */
static double vx__local_energy(const vx_local *lc, const vx_network *net, double pc, double ps,
                               int *ok)
{
  double W = 0, A;
  size_t i;
  *ok = 1;
  for (i = 0; i < lc->npc; i++) {
    W += vx__cell_energy(net, (size_t)lc->pcell[i], &A);
    if (!(A > 0)) *ok = 0;
  }
  for (i = 0; i < lc->npb; i++) W += vx__bond_energy(net, (size_t)lc->pbond[i], pc, ps);
  return W;
}

/* Dense gradient g and Hessian H (n x n, n = 2 npv) of the touched terms
 * with respect to the patch dofs; returns their energy. */
static double vx__local_assemble(vx_local *lc, const vx_network *net, double pc, double ps)
{
  size_t n = 2 * lc->npv, i, a, bb;
  double W = 0;
  memset(lc->H, 0, n * n * sizeof(double));
  memset(lc->g, 0, n * sizeof(double));
  for (i = 0; i < lc->npc; i++) {
    size_t c = (size_t)lc->pcell[i], s = net->cell_start[c], N = 2 * (net->cell_start[c + 1] - s);
    double *blk = lc->blk, *grad = blk + N * N, *dA = grad + N;
    W += vx__cell_block(net, c, 0, blk, grad, dA);
    for (a = 0; a < N; a++) {
      int la = lc->lidx[vx__edge_from(net, net->cell_edge[s + a / 2])];
      size_t ra;
      if (la < 0) continue;
      ra = 2 * (size_t)la + (a & 1);
      lc->g[ra] += grad[a];
      for (bb = 0; bb < N; bb++) {
        int lb = lc->lidx[vx__edge_from(net, net->cell_edge[s + bb / 2])];
        if (lb >= 0) lc->H[ra * n + 2 * (size_t)lb + (bb & 1)] += blk[a * N + bb];
      }
    }
  }
  for (i = 0; i < lc->npb; i++) {
    size_t b = (size_t)lc->pbond[i];
    int end[2], j, k, x, y;
    double f[2], Hb[4];
    W += vx__bond_block(net, b, pc, ps, 0, f, Hb);
    end[0] = lc->lidx[net->bond_v[2 * b]];
    end[1] = lc->lidx[net->bond_v[2 * b + 1]];
    /* l = R_n - R_m: dW/dR_n = f, dW/dR_m = -f; the block has signs
     * + on (m, m), (n, n) and - on (m, n) */
    for (j = 0; j < 2; j++) {
      double sj = j ? 1 : -1;
      if (end[j] < 0) continue;
      for (x = 0; x < 2; x++) lc->g[2 * (size_t)end[j] + (size_t)x] += sj * f[x];
      for (k = 0; k < 2; k++) {
        double sk = k ? 1 : -1;
        if (end[k] < 0) continue;
        for (x = 0; x < 2; x++)
          for (y = 0; y < 2; y++)
            lc->H[(2 * (size_t)end[j] + (size_t)x) * n + 2 * (size_t)end[k] + (size_t)y] +=
                sj * sk * Hb[2 * x + y];
      }
    }
  }
  return W;
}

/* In-place Cholesky of H + tau I (n x n, lower triangle into H's copy in
 * `fac`); 0 if not positive definite. */
static int vx__local_cholesky(const double *H, double *fac, size_t n, double tau)
{
  size_t i, j, k;
  for (i = 0; i < n; i++)
    for (j = 0; j <= i; j++) {
      double s = H[i * n + j] + (i == j ? tau : 0);
      for (k = 0; k < j; k++) s -= fac[i * n + k] * fac[j * n + k];
      if (i == j) {
        if (!(s > 0)) return 0;
        fac[i * n + i] = sqrt(s);
      } else {
        fac[i * n + j] = s / fac[j * n + j];
      }
    }
  return 1;
}

static void vx__local_solve(const double *fac, size_t n, double *x)
{
  size_t i, k;
  for (i = 0; i < n; i++) {
    for (k = 0; k < i; k++) x[i] -= fac[i * n + k] * x[k];
    x[i] /= fac[i * n + i];
  }
  for (i = n; i-- > 0;) {
    for (k = i + 1; k < n; k++) x[i] -= fac[k * n + i] * x[k];
    x[i] /= fac[i * n + i];
  }
}

static double vx__local_max_force(const vx_local *lc)
{
  double f = 0;
  size_t i;
  for (i = 0; i < lc->npv; i++) {
    double x = lc->g[2 * i] * lc->g[2 * i] + lc->g[2 * i + 1] * lc->g[2 * i + 1];
    if (x > f || x != x) f = x;
  }
  return sqrt(f);
}

/* Room for an n-dof dense problem (H and its factor) and the cell blocks. */
static vx_status vx__local_work(vx_local *lc, const vx_network *net, size_t n)
{
  size_t ms = vx__max_sides(net), need = 4 * ms * ms + 6 * ms + 1;
  if (n * n * 2 > lc->hcap) {
    size_t cap = 2 * n * n;
    double *h = vx__realloc_array(lc->H, cap, sizeof(double));
    double *g, *p, *x;
    if (!h) return vx__local_nomem();
    lc->H = h;
    g = vx__realloc_array(lc->g, n, sizeof(double));
    if (!g) return vx__local_nomem();
    lc->g = g;
    p = vx__realloc_array(lc->p, n, sizeof(double));
    if (!p) return vx__local_nomem();
    lc->p = p;
    x = vx__realloc_array(lc->x0, n, sizeof(double));
    if (!x) return vx__local_nomem();
    lc->x0 = x;
    lc->hcap = cap;
  }
  if (need > lc->blkcap) {
    double *b = vx__realloc_array(lc->blk, need, sizeof(double));
    if (!b) return vx__local_nomem();
    lc->blk = b;
    lc->blkcap = need;
  }
  return VX_OK;
}

/* A touched bond shorter than lstop that was not that short at the start
 * (-1 if none). */
static long vx__local_short(const vx_local *lc, const vx_network *net, double lstop)
{
  size_t i;
  for (i = 0; i < lc->npb; i++) {
    double l[2];
    if (lc->bmark[lc->pbond[i]] != lc->stamp) continue; /* already short at the start */
    vx__bond_vector(net, lc->pbond[i], l);
    if (l[0] * l[0] + l[1] * l[1] < lstop * lstop) return lc->pbond[i];
  }
  return -1;
}

vx_status vx__local_relax(vx_local *lc, vx_network *net, unsigned long long hash,
                          const int *seeds, size_t nseeds, int rings, double ftol, int maxit,
                          double lstop, long *short_bond, int *moved)
{
  size_t n, i;
  double pc, ps, lmean = 0;
  int it;
  vx_status st;
  *moved = 0;
  *short_bond = -1;
  if ((st = vx__local_incidence(lc, net, hash)) != VX_OK) return st;
  vx__local_patch(lc, net, seeds, nseeds, rings);
  n = 2 * lc->npv;
  if (n == 0) return VX_OK;
  if (lstop > 0)
    for (i = 0; i < lc->npb; i++) {
      /* bonds already shorter than lstop do not stop it: unmark them */
      double l[2];
      vx__bond_vector(net, lc->pbond[i], l);
      if (l[0] * l[0] + l[1] * l[1] < lstop * lstop) lc->bmark[lc->pbond[i]] = 0;
    }
  if ((st = vx__local_work(lc, net, n)) != VX_OK) goto done;
  vx__active_nematic(net, &pc, &ps);
  for (i = 0; i < lc->npb; i++) {
    double l[2];
    vx__bond_vector(net, lc->pbond[i], l);
    lmean += sqrt(l[0] * l[0] + l[1] * l[1]);
  }
  lmean = lc->npb ? lmean / (double)lc->npb : 1;
  for (it = 0; it < maxit; it++) {
    double W = vx__local_assemble(lc, net, pc, ps), meandiag = 0, tau = 0, slope = 0, alpha, pmax = 0;
    double *fac = lc->H + n * n;
    int k, ok, accepted;
    if (!(vx__local_max_force(lc) >= ftol)) break; /* converged (or not finite: the caller sees it) */
    lc->iterations++;
    for (i = 0; i < n; i++) meandiag += fabs(lc->H[i * n + i]);
    meandiag = meandiag > 0 ? meandiag / (double)n : 1;
    while (!vx__local_cholesky(lc->H, fac, n, tau)) {
      tau = tau > 0 ? 10 * tau : VX_LOCAL_SHIFT_START * meandiag;
      if (tau > VX_LOCAL_SHIFT_MAX * meandiag) goto done; /* leave it to the global solver */
    }
    for (i = 0; i < n; i++) lc->p[i] = -lc->g[i];
    vx__local_solve(fac, n, lc->p);
    for (i = 0; i < n; i++) slope += lc->g[i] * lc->p[i];
    if (!(slope < 0)) break;
    for (i = 0; i < lc->npv; i++) {
      double d = sqrt(lc->p[2 * i] * lc->p[2 * i] + lc->p[2 * i + 1] * lc->p[2 * i + 1]);
      if (d > pmax) pmax = d;
    }
    alpha = pmax > VX_LOCAL_STEP_CAP * lmean ? VX_LOCAL_STEP_CAP * lmean / pmax : 1;
    for (i = 0; i < lc->npv; i++) {
      lc->x0[2 * i] = net->pos[2 * lc->pv[i]];
      lc->x0[2 * i + 1] = net->pos[2 * lc->pv[i] + 1];
    }
    accepted = 0;
    for (k = 0; k < VX_LOCAL_BACKTRACK; k++, alpha *= 0.5) {
      double Wt;
      for (i = 0; i < lc->npv; i++) {
        net->pos[2 * lc->pv[i]] = lc->x0[2 * i] + alpha * lc->p[2 * i];
        net->pos[2 * lc->pv[i] + 1] = lc->x0[2 * i + 1] + alpha * lc->p[2 * i + 1];
      }
      Wt = vx__local_energy(lc, net, pc, ps, &ok);
      if (ok && Wt <= W + VX_LOCAL_ARMIJO * alpha * slope) {
        accepted = 1;
        break;
      }
      /* below round-off the energy cannot rank steps: leave it to the
       * global iteration */
      if (fabs(alpha * slope) < VX_LOCAL_ROUNDOFF * DBL_EPSILON * fabs(W)) break;
    }
    if (!accepted) {
      for (i = 0; i < lc->npv; i++) {
        net->pos[2 * lc->pv[i]] = lc->x0[2 * i];
        net->pos[2 * lc->pv[i] + 1] = lc->x0[2 * i + 1];
      }
      break;
    }
    *moved = 1;
    if (lstop > 0 && (*short_bond = vx__local_short(lc, net, lstop)) >= 0) break;
  }
done:
  for (i = 0; i < lc->npv; i++) lc->lidx[lc->pv[i]] = -1;
  return st;
}
