/* The lagged-factor preconditioner kept across topology changes: slot map
 * and Woodbury capture of changed rows (precond.h; docs/solver.md). */
#include "precond.h"

#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

/* A singular capacitance matrix (pivot below this times its largest
 * entry) means the captured rows made M nearly singular: refactor. */
#define VX_PC_PIVOT_TOL 1e-13

/* pc->Xd = the solve `sys` (CHOLMOD_L or CHOLMOD_Lt) of pc->Bd with the
 * base factor; 1 on success. */
int vx__pc_solve2(vx_precond *pc, cholmod_common *cm, int sys)
{
  return vx__chol_solve(sys, pc->L, pc->Bd, &pc->Xd, &pc->Yd, &pc->Ed, cm);
}

static void vx__pc_free_rows(vx_precond *pc)
{
  vx__free(pc->brow_start);
  vx__free(pc->brow_col);
  vx__free(pc->brow_val);
  vx__free(pc->bcolptr);
  vx__free(pc->browind);
  vx__free(pc->bval);
  pc->brow_start = NULL;
  pc->brow_col = NULL;
  pc->brow_val = NULL;
  pc->bcolptr = NULL;
  pc->browind = NULL;
  pc->bval = NULL;
}

static void vx__pc_rows_free(vx__pc_rows *r)
{
  vx__free(r->start);
  vx__free(r->col);
  vx__free(r->k);
  memset(r, 0, sizeof *r);
}

void vx__pc_free(vx_precond *pc, cholmod_common *cm)
{
  vx__pc_free_rows(pc);
  vx__pc_rows_free(&pc->cur);
  vx__pc_tree_free(&pc->tree);
  vx__free(pc->slot_vid);
  vx__free(pc->slot_pos);
  vx__free(pc->vslot);
  vx__free(pc->slot_v);
  vx__free(pc->captured);
  vx__free(pc->cap_start);
  vx__free(pc->cap_len);
  vx__free(pc->V);
  vx__free(pc->Vnz);
  vx__free(pc->Vnz_len);
  vx__free(pc->K);
  vx__free(pc->Klu);
  vx__free(pc->Kperm);
  vx__free(pc->Cinv_d);
  vx__free(pc->log_dof);
  vx__free(pc->log_start);
  vx__free(pc->log_col);
  vx__free(pc->log_val);
  vx__free(pc->ws);
  vx__free(pc->wy);
  vx__free(pc->wr);
  if (cm) {
    if (pc->Bd) cholmod_free_dense(&pc->Bd, cm);
    if (pc->Xd) cholmod_free_dense(&pc->Xd, cm);
    if (pc->Yd) cholmod_free_dense(&pc->Yd, cm);
    if (pc->Ed) cholmod_free_dense(&pc->Ed, cm);
  }
  memset(pc, 0, sizeof *pc);
}

vx_status vx__pc_nomem(const char *what)
{
  return vx__fail(VX_ERR_NOMEM, "out of memory for the preconditioner (%s)", what);
}

/* A failed CHOLMOD call: out of memory is VX_ERR_NOMEM, the rest numeric. */
vx_status vx__pc_cholmod_fail(const cholmod_common *cm, const char *what)
{
  if (cm->status == CHOLMOD_OUT_OF_MEMORY)
    return vx__fail(VX_ERR_NOMEM, "CHOLMOD ran out of memory in the preconditioner's %s", what);
  return vx__fail(VX_ERR_NUMERIC, "CHOLMOD failed in the preconditioner's %s (status %d)", what,
                  cm->status);
}

/* Full symmetric rows (CSR) of an upper-triangular CSC matrix. */
static vx_status vx__pc_full_rows(vx_precond *pc, size_t n, const int *colptr,
                                  const int *rowind, const double *val)
{
  size_t j, nnz = (size_t)colptr[n], *fill;
  size_t *start = vx__calloc(n + 1, sizeof(size_t));
  int *col = vx__malloc_array(2 * nnz + 1, sizeof(int));
  double *v = vx__malloc_array(2 * nnz + 1, sizeof(double));
  fill = vx__malloc_array(n + 1, sizeof(size_t));
  if (!start || !col || !v || !fill) {
    vx__free(start);
    vx__free(col);
    vx__free(v);
    vx__free(fill);
    return vx__pc_nomem("base rows");
  }
  for (j = 0; j < n; j++) {
    int k;
    for (k = colptr[j]; k < colptr[j + 1]; k++) {
      size_t i = (size_t)rowind[k];
      start[i + 1]++;
      if (i != j) start[j + 1]++;
    }
  }
  for (j = 0; j < n; j++) start[j + 1] += start[j];
  memcpy(fill, start, (n + 1) * sizeof(size_t));
  /* columns in ascending order give every row its entries sorted */
  for (j = 0; j < n; j++) {
    int k;
    for (k = colptr[j]; k < colptr[j + 1]; k++) {
      size_t i = (size_t)rowind[k];
      col[fill[i]] = (int)j;
      v[fill[i]++] = val[k];
    }
  }
  for (j = 0; j < n; j++) {
    int k;
    for (k = colptr[j]; k < colptr[j + 1]; k++) {
      size_t i = (size_t)rowind[k];
      if (i == j) continue;
      col[fill[j]] = (int)i;
      v[fill[j]++] = val[k];
    }
  }
  /* row j got (entries of rows i < j from column j) then (column j
   * entries i < j): sort each row by column (insertion sort, short rows) */
  for (j = 0; j < n; j++) {
    size_t a, b;
    for (a = start[j] + 1; a < start[j + 1]; a++) {
      int c = col[a];
      double x = v[a];
      for (b = a; b > start[j] && col[b - 1] > c; b--) {
        col[b] = col[b - 1];
        v[b] = v[b - 1];
      }
      col[b] = c;
      v[b] = x;
    }
  }
  vx__free(fill);
  pc->brow_start = start;
  pc->brow_col = col;
  pc->brow_val = v;
  return VX_OK;
}

static vx_status vx__pc_work(vx_precond *pc, cholmod_common *cm, size_t ns)
{
  double *a, *b, *c;
  if (pc->work_ns >= ns && pc->Bd && pc->Bd->nrow == ns) return VX_OK;
  a = vx__realloc_array(pc->ws, ns, sizeof(double));
  if (a) pc->ws = a;
  b = vx__realloc_array(pc->wy, ns, sizeof(double));
  if (b) pc->wy = b;
  c = vx__realloc_array(pc->wr, ns > VX_PRECOND_MAX_RANK ? ns : VX_PRECOND_MAX_RANK,
                         sizeof(double));
  if (c) pc->wr = c;
  if (!a || !b || !c) return vx__pc_nomem("work vectors");
  pc->work_ns = ns;
  if (pc->Bd) cholmod_free_dense(&pc->Bd, cm);
  if (pc->Xd) cholmod_free_dense(&pc->Xd, cm);
  if (pc->Yd) cholmod_free_dense(&pc->Yd, cm);
  if (pc->Ed) cholmod_free_dense(&pc->Ed, cm);
  pc->Bd = cholmod_zeros(ns, 1, CHOLMOD_REAL, cm);
  if (!pc->Bd) return vx__pc_cholmod_fail(cm, "work vector");
  return VX_OK;
}

/* Install a base: L is the factor of (colptr, rowind, values) + tau I, a
 * matrix over nslot vertex slots (upper CSC, as the solver stores it). */
static vx_status vx__pc_base(vx_precond *pc, cholmod_common *cm, cholmod_factor *L,
                             size_t nslot, const int *colptr, const int *rowind,
                             const double *values, double tau)
{
  size_t ns = 2 * nslot, nnz = (size_t)colptr[ns], d;
  vx_status st;
  pc->valid = 0;
  pc->L = L;
  pc->tree.ready = 0;
  pc->r = 0;
  pc->log_n = 0;
  pc->cap_n = 0;
  vx__pc_free_rows(pc);
  pc->bcolptr = vx__malloc_array(ns + 1, sizeof(int));
  pc->browind = vx__malloc_array(nnz ? nnz : 1, sizeof(int));
  pc->bval = vx__malloc_array(nnz ? nnz : 1, sizeof(double));
  if (!pc->bcolptr || !pc->browind || !pc->bval) return vx__pc_nomem("base matrix");
  memcpy(pc->bcolptr, colptr, (ns + 1) * sizeof(int));
  memcpy(pc->browind, rowind, nnz * sizeof(int));
  memcpy(pc->bval, values, nnz * sizeof(double));
  pc->bnnz = nnz;
  if ((st = vx__pc_full_rows(pc, ns, pc->bcolptr, pc->browind, pc->bval)) != VX_OK) return st;
  /* the rows of M0 + tau I, as L factors them */
  for (d = 0; d < ns; d++) {
    size_t k;
    for (k = pc->brow_start[d]; k < pc->brow_start[d + 1]; k++)
      if ((size_t)pc->brow_col[k] == d) pc->brow_val[k] += tau;
  }
  if (nslot > pc->nslot || !pc->slot_vid) {
    long *a = vx__realloc_array(pc->slot_vid, nslot ? nslot : 1, sizeof(long));
    double *b, *g;
    int *c;
    unsigned char *e;
    size_t *f, *h;
    int *z;
    if (a) pc->slot_vid = a;
    b = vx__realloc_array(pc->slot_pos, 2 * (nslot ? nslot : 1), sizeof(double));
    if (b) pc->slot_pos = b;
    c = vx__realloc_array(pc->slot_v, nslot ? nslot : 1, sizeof(int));
    if (c) pc->slot_v = c;
    e = vx__realloc_array(pc->captured, ns ? ns : 1, 1);
    if (e) pc->captured = e;
    f = vx__realloc_array(pc->cap_start, ns ? ns : 1, sizeof(size_t));
    if (f) pc->cap_start = f;
    h = vx__realloc_array(pc->cap_len, ns ? ns : 1, sizeof(size_t));
    if (h) pc->cap_len = h;
    g = vx__realloc_array(pc->V, (ns ? ns : 1) * VX_PRECOND_MAX_RANK, sizeof(double));
    if (g) pc->V = g;
    z = vx__realloc_array(pc->Vnz, (ns ? ns : 1) * VX_PRECOND_MAX_RANK, sizeof(int));
    if (z) pc->Vnz = z;
    if (!a || !b || !c || !e || !f || !h || !g || !z) return vx__pc_nomem("slots");
  }
  /* (each once: a failure half-way leaves the others for the next call) */
  if (!pc->K) pc->K = vx__malloc_array(VX_PRECOND_MAX_RANK * VX_PRECOND_MAX_RANK, sizeof(double));
  if (!pc->Klu)
    pc->Klu = vx__malloc_array(VX_PRECOND_MAX_RANK * VX_PRECOND_MAX_RANK, sizeof(double));
  if (!pc->Kperm) pc->Kperm = vx__malloc_array(VX_PRECOND_MAX_RANK, sizeof(size_t));
  if (!pc->Cinv_d) pc->Cinv_d = vx__malloc_array(VX_PRECOND_MAX_RANK, sizeof(double));
  if (!pc->Vnz_len) pc->Vnz_len = vx__malloc_array(VX_PRECOND_MAX_RANK, sizeof(size_t));
  if (!pc->K || !pc->Klu || !pc->Kperm || !pc->Cinv_d || !pc->Vnz_len)
    return vx__pc_nomem("capacitance matrix");
  pc->nslot = nslot;
  pc->ns = ns;
  if ((st = vx__pc_work(pc, cm, ns)) != VX_OK) return st;
  memset(pc->captured, 0, ns);
  vx__pc_rows_free(&pc->cur);
  pc->tau0 = tau;
  return VX_OK;
}

/* Room for the map of nv vertices. */
static vx_status vx__pc_vmap(vx_precond *pc, size_t nv)
{
  if (nv > pc->cap_nv || !pc->vslot) {
    int *q = vx__realloc_array(pc->vslot, nv ? nv : 1, sizeof(int));
    if (!q) return vx__pc_nomem("vertex map");
    pc->vslot = q;
    pc->cap_nv = nv ? nv : 1;
  }
  return VX_OK;
}

vx_status vx__pc_reset(vx_precond *pc, cholmod_common *cm, cholmod_factor *L,
                       const vx_network *net, const vx_hessian_pattern *pat,
                       const double *values, double tau, unsigned long long hash)
{
  size_t nv = net->nv, v;
  vx_status st;
  if ((st = vx__pc_base(pc, cm, L, nv, pat->colptr, pat->rowind, values, tau)) != VX_OK)
    return st;
  if ((st = vx__pc_vmap(pc, nv)) != VX_OK) return st;
  pc->nv = nv;
  for (v = 0; v < nv; v++) {
    pc->slot_vid[v] = net->vid[v];
    pc->slot_pos[2 * v] = net->pos[2 * v];
    pc->slot_pos[2 * v + 1] = net->pos[2 * v + 1];
    pc->slot_v[v] = (int)v;
    pc->vslot[v] = (int)v;
  }
  pc->hash = hash;
  pc->base_hash = hash;
  pc->map_hash = 0;
  pc->valid = 1;
  return VX_OK;
}

/* ---- slot map ---------------------------------------------------------- */

/* Squared periodic distance between two wrapped points (nearest image
 * along the two lattice vectors, enough to pick the nearest slot). */
static double vx__pc_dist2(const vx_network *net, const double a[2], const double b[2])
{
  double dx = a[0] - b[0], dy = a[1] - b[1], best = INFINITY;
  int i, j;
  for (i = -1; i <= 1; i++)
    for (j = -1; j <= 1; j++) {
      double x = dx + net->h[0] * i + net->h[1] * j, y = dy + net->h[2] * i + net->h[3] * j;
      double d = x * x + y * y;
      if (d < best) best = d;
    }
  return best;
}

static int vx__cmp_long_pair(const void *a, const void *b)
{
  const long *x = a, *y = b;
  return x[0] < y[0] ? -1 : x[0] > y[0];
}

/* Map the current vertices to slots by id; new ids take the nearest free
 * slot. Returns 1 (in *rebuild) when there are not enough free slots. */
static vx_status vx__pc_map(vx_precond *pc, const vx_network *net, int *rebuild)
{
  size_t nv = net->nv, ns = pc->nslot, i, j, nfree = 0, nnew = 0;
  long *key = vx__malloc_array(2 * (ns ? ns : 1), sizeof(long));
  int *isnew = vx__calloc(nv ? nv : 1, sizeof(int));
  *rebuild = 0;
  if (!key || !isnew) {
    vx__free(key);
    vx__free(isnew);
    return vx__pc_nomem("slot map");
  }
  if (vx__pc_vmap(pc, nv) != VX_OK) {
    vx__free(key);
    vx__free(isnew);
    return vx__pc_nomem("vertex map");
  }
  /* sorted (id, slot) of the occupied slots */
  for (i = 0, j = 0; i < ns; i++)
    if (pc->slot_vid[i] >= 0) {
      key[2 * j] = pc->slot_vid[i];
      key[2 * j + 1] = (long)i;
      j++;
    }
  qsort(key, j, 2 * sizeof(long), vx__cmp_long_pair);
  for (i = 0; i < ns; i++) pc->slot_v[i] = -1;
  for (i = 0; i < nv; i++) {
    long id = net->vid[i], lo = 0, hi = (long)j - 1, found = -1;
    while (lo <= hi) {
      long mid = (lo + hi) / 2;
      if (key[2 * mid] == id) {
        found = key[2 * mid + 1];
        break;
      }
      if (key[2 * mid] < id) lo = mid + 1;
      else hi = mid - 1;
    }
    if (found >= 0) {
      pc->vslot[i] = (int)found;
      pc->slot_v[found] = (int)i;
    } else {
      isnew[i] = 1;
      nnew++;
    }
  }
  for (i = 0; i < ns; i++)
    if (pc->slot_v[i] < 0) nfree++;
  if (nnew > nfree) {
    *rebuild = 1;
  } else {
    /* new vertices, in index order, take the nearest free slot (a merged
     * or split vertex sits where the vertices it replaces were) */
    for (i = 0; i < nv; i++) {
      size_t best = SIZE_MAX;
      double bd = INFINITY;
      if (!isnew[i]) continue;
      for (j = 0; j < ns; j++) {
        double d;
        if (pc->slot_v[j] >= 0) continue;
        d = vx__pc_dist2(net, net->pos + 2 * i, pc->slot_pos + 2 * j);
        if (d < bd) {
          bd = d;
          best = j;
        }
      }
      pc->vslot[i] = (int)best;
      pc->slot_v[best] = (int)i;
    }
    for (i = 0; i < ns; i++) {
      int v = pc->slot_v[i];
      pc->slot_vid[i] = v >= 0 ? net->vid[v] : -1;
      if (v >= 0) {
        pc->slot_pos[2 * i] = net->pos[2 * v];
        pc->slot_pos[2 * i + 1] = net->pos[2 * v + 1];
      }
    }
  }
  pc->nv = nv;
  vx__free(key);
  vx__free(isnew);
  return VX_OK;
}

/* ---- rows of M and of the current Hessian -------------------------------- */

/* Row of M for dof d as (col, val) arrays: the captured row or the base. */
static size_t vx__pc_mrow(const vx_precond *pc, size_t d, const int **col, const double **val)
{
  if (pc->captured[d]) {
    *col = pc->log_col + pc->cap_start[d];
    *val = pc->log_val + pc->cap_start[d];
    return pc->cap_len[d];
  }
  *col = pc->brow_col + pc->brow_start[d];
  *val = pc->brow_val + pc->brow_start[d];
  return pc->brow_start[d + 1] - pc->brow_start[d];
}

/* Sorted unique slots coupled to slot s in M (including s). */
static size_t vx__pc_mrow_slots(const vx_precond *pc, size_t s, int *out)
{
  const int *col;
  const double *val;
  size_t n = vx__pc_mrow(pc, 2 * s, &col, &val), k, m = 0;
  for (k = 0; k < n; k++) {
    int sl = col[k] / 2;
    if (m == 0 || out[m - 1] != sl) out[m++] = sl;
  }
  return m;
}

/* Index of the current Hessian's full rows in slot space (CSR over slot
 * dofs; k = position of the entry in the solver's value array), built once
 * per topology from the upper CSC pattern of the current network. */
static vx_status vx__pc_current_rows(vx_precond *pc, const vx_hessian_pattern *pat)
{
  size_t ns = pc->ns, nd = pat->ndof, nnz = pat->nnz, j, *fill;
  vx__pc_rows *out = &pc->cur;
  vx__pc_rows_free(out);
  out->start = vx__calloc(ns + 1, sizeof(size_t));
  out->col = vx__malloc_array(2 * nnz + 1, sizeof(int));
  out->k = vx__malloc_array(2 * nnz + 1, sizeof(int));
  fill = vx__malloc_array(ns + 1, sizeof(size_t));
  if (!out->start || !out->col || !out->k || !fill) {
    vx__free(fill);
    vx__pc_rows_free(out);
    return vx__pc_nomem("current rows");
  }
#define VX_SLOTDOF(d) ((size_t)(2 * pc->vslot[(d) / 2] + (int)((d)&1)))
  for (j = 0; j < nd; j++) {
    int k;
    size_t sj = VX_SLOTDOF(j);
    for (k = pat->colptr[j]; k < pat->colptr[j + 1]; k++) {
      size_t i = (size_t)pat->rowind[k], si = VX_SLOTDOF(i);
      out->start[si + 1]++;
      if (i != j) out->start[sj + 1]++;
    }
  }
  for (j = 0; j < ns; j++) out->start[j + 1] += out->start[j];
  memcpy(fill, out->start, (ns + 1) * sizeof(size_t));
  for (j = 0; j < nd; j++) {
    int k;
    size_t sj = VX_SLOTDOF(j);
    for (k = pat->colptr[j]; k < pat->colptr[j + 1]; k++) {
      size_t i = (size_t)pat->rowind[k], si = VX_SLOTDOF(i);
      out->col[fill[si]] = (int)sj;
      out->k[fill[si]++] = k;
      if (i != j) {
        out->col[fill[sj]] = (int)si;
        out->k[fill[sj]++] = k;
      }
    }
  }
#undef VX_SLOTDOF
  /* sort each row by column (slot order differs from vertex order) */
  for (j = 0; j < ns; j++) {
    size_t a, b;
    for (a = out->start[j] + 1; a < out->start[j + 1]; a++) {
      int c = out->col[a], x = out->k[a];
      for (b = a; b > out->start[j] && out->col[b - 1] > c; b--) {
        out->col[b] = out->col[b - 1];
        out->k[b] = out->k[b - 1];
      }
      out->col[b] = c;
      out->k[b] = x;
    }
  }
  vx__free(fill);
  return VX_OK;
}

/* Sorted unique slots coupled to slot s in the current Hessian. */
static size_t vx__pc_cur_slots(const vx__pc_rows *cur, size_t s, int *out)
{
  size_t k, m = 0, d = 2 * s;
  for (k = cur->start[d]; k < cur->start[d + 1]; k++) {
    int sl = cur->col[k] / 2;
    if (m == 0 || out[m - 1] != sl) out[m++] = sl;
  }
  if (m == 0) out[m++] = (int)s; /* a dormant slot couples to itself */
  return m;
}

/* ---- Woodbury ------------------------------------------------------------ */

/* LU with partial pivoting of the r x r capacitance matrix (leading
 * dimension VX_PRECOND_MAX_RANK); 0 if singular. */
static int vx__pc_lu(vx_precond *pc)
{
  size_t n = pc->r, ld = VX_PRECOND_MAX_RANK, i, j, k;
  double *a = pc->Klu, amax = 0;
  for (i = 0; i < n; i++)
    for (j = 0; j < n; j++) {
      a[i * ld + j] = pc->K[i * ld + j];
      if (fabs(a[i * ld + j]) > amax) amax = fabs(a[i * ld + j]);
    }
  for (k = 0; k < n; k++) {
    size_t p = k;
    double m = fabs(a[k * ld + k]);
    for (i = k + 1; i < n; i++)
      if (fabs(a[i * ld + k]) > m) {
        m = fabs(a[i * ld + k]);
        p = i;
      }
    if (!(m > VX_PC_PIVOT_TOL * amax)) return 0;
    pc->Kperm[k] = p;
    if (p != k)
      for (j = 0; j < n; j++) {
        double t = a[k * ld + j];
        a[k * ld + j] = a[p * ld + j];
        a[p * ld + j] = t;
      }
    for (i = k + 1; i < n; i++) {
      double f = a[i * ld + k] / a[k * ld + k];
      a[i * ld + k] = f;
      for (j = k + 1; j < n; j++) a[i * ld + j] -= f * a[k * ld + j];
    }
  }
  return 1;
}

static void vx__pc_lu_solve(const vx_precond *pc, double *x)
{
  size_t n = pc->r, ld = VX_PRECOND_MAX_RANK, i, j;
  const double *a = pc->Klu;
  for (i = 0; i < n; i++) {
    size_t p = pc->Kperm[i];
    if (p != i) {
      double t = x[i];
      x[i] = x[p];
      x[p] = t;
    }
  }
  for (i = 0; i < n; i++)
    for (j = 0; j < i; j++) x[i] -= a[i * ld + j] * x[j];
  for (i = n; i-- > 0;) {
    for (j = i + 1; j < n; j++) x[i] -= a[i * ld + j] * x[j];
    x[i] /= a[i * ld + i];
  }
}

/* Append one capture to the log: dof d and its target row. */
static vx_status vx__pc_log(vx_precond *pc, int d, size_t n, const int *col, const double *val)
{
  size_t need = pc->cap_n + n, slots = pc->log_n + 2;
  if (need > pc->cap_cap) {
    size_t cap = need * 2 + 64;
    int *c = vx__realloc_array(pc->log_col, cap, sizeof(int));
    double *v;
    if (!c) return vx__pc_nomem("capture log");
    pc->log_col = c;
    v = vx__realloc_array(pc->log_val, cap, sizeof(double));
    if (!v) return vx__pc_nomem("capture log");
    pc->log_val = v;
    pc->cap_cap = cap;
  }
  if (slots > pc->log_cap || !pc->log_dof) {
    size_t cap = slots * 2 + 16;
    int *a = vx__realloc_array(pc->log_dof, cap, sizeof(int));
    size_t *b;
    if (!a) return vx__pc_nomem("capture log");
    pc->log_dof = a;
    b = vx__realloc_array(pc->log_start, cap + 1, sizeof(size_t));
    if (!b) return vx__pc_nomem("capture log");
    pc->log_start = b;
    pc->log_cap = cap;
  }
  if (pc->log_n == 0) pc->log_start[0] = 0;
  memcpy(pc->log_col + pc->cap_n, col, n * sizeof(int));
  memcpy(pc->log_val + pc->cap_n, val, n * sizeof(double));
  pc->log_dof[pc->log_n] = d;
  pc->cap_start[d] = pc->cap_n;
  pc->cap_len[d] = n;
  pc->cap_n += n;
  pc->log_n++;
  pc->log_start[pc->log_n] = pc->cap_n;
  return VX_OK;
}

/* Capture dof d with target row (col, val) (sorted, over slot dofs): the
 * change a = target - M row on the columns not captured yet (and the
 * diagonal) enters U as the pair (e_d, a). */
static vx_status vx__pc_capture(vx_precond *pc, cholmod_common *cm, size_t d, size_t n,
                                const int *col, const double *val)
{
  const int *mc;
  const double *mv;
  size_t mn = vx__pc_mrow(pc, d, &mc, &mv), i = 0, j = 0, c0 = pc->r, c, ld = VX_PRECOND_MAX_RANK;
  double *a = pc->ws, add = 0, *v1, *v2;
  vx_status st;
  int any = 0;
  if (pc->r + 2 > VX_PRECOND_MAX_RANK) return VX_OK; /* caller sees r and rebuilds */
  memset(a, 0, pc->ns * sizeof(double));
  /* merge the two sorted rows */
  while (i < n || j < mn) {
    int ci = i < n ? col[i] : INT32_MAX, cj = j < mn ? mc[j] : INT32_MAX, k;
    double t = 0, m = 0;
    if (ci <= cj) t = val[i++];
    if (cj <= ci) m = mv[j++];
    k = ci < cj ? ci : cj;
    if ((size_t)k != d && pc->captured[k]) continue;
    a[k] = t - m;
    if (a[k] != 0) any = 1;
  }
  add = a[d];
  if ((st = vx__pc_log(pc, (int)d, n, col, val)) != VX_OK) return st;
  pc->captured[d] = 1;
  pc->captures++;
  if (!any) return VX_OK; /* M already has this row */
  v1 = pc->V + c0 * pc->ns;
  v2 = pc->V + (c0 + 1) * pc->ns;
  memset(pc->wr, 0, pc->ns * sizeof(double));
  pc->wr[d] = 1;
  if ((st = vx__pc_lsolve(pc, cm, pc->wr, v1)) != VX_OK) return st;
  if ((st = vx__pc_lsolve(pc, cm, a, v2)) != VX_OK) return st;
  vx__pc_index_column(pc, c0);
  vx__pc_index_column(pc, c0 + 1);
  pc->r += 2;
  pc->Cinv_d[c0 / 2] = add;
  /* K = C^-1 + V' V: the two new rows and columns */
  for (c = 0; c < pc->r; c++) {
    const double *vc = pc->V + c * pc->ns;
    const int *nz = pc->Vnz + c * pc->ns;
    double s1 = 0, s2 = 0;
    size_t k, m = pc->Vnz_len[c];
    for (k = 0; k < m; k++) {
      s1 += v1[nz[k]] * vc[nz[k]];
      s2 += v2[nz[k]] * vc[nz[k]];
    }
    pc->K[c0 * ld + c] = pc->K[c * ld + c0] = s1;
    pc->K[(c0 + 1) * ld + c] = pc->K[c * ld + c0 + 1] = s2;
  }
  pc->K[c0 * ld + c0 + 1] += 1;
  pc->K[(c0 + 1) * ld + c0] += 1;
  pc->K[(c0 + 1) * ld + c0 + 1] += add;
  return VX_OK;
}

/* Capture both dofs of slot s from the current rows (or as a decoupled
 * dormant slot that keeps its diagonal). */
static vx_status vx__pc_capture_slot(vx_precond *pc, cholmod_common *cm, const double *values,
                                     size_t s)
{
  size_t c;
  vx_status st;
  const vx__pc_rows *cur = &pc->cur;
  for (c = 0; c < 2; c++) {
    size_t d = 2 * s + c, n = cur->start[d + 1] - cur->start[d], k;
    const int *col = cur->col + cur->start[d];
    double *val = pc->wy;
    if (n == 0) {
      /* dormant: decoupled, with the diagonal M had */
      const int *mc;
      const double *mv;
      size_t mn = vx__pc_mrow(pc, d, &mc, &mv);
      int dc = (int)d;
      double dv = 1;
      for (k = 0; k < mn; k++)
        if (mc[k] == dc) dv = mv[k];
      if ((st = vx__pc_capture(pc, cm, d, 1, &dc, &dv)) != VX_OK) return st;
      continue;
    }
    /* the base was factored with the shift tau0: the captured rows too */
    for (k = 0; k < n; k++)
      val[k] = values[cur->k[cur->start[d] + k]] + ((size_t)col[k] == d ? pc->tau0 : 0);
    if ((st = vx__pc_capture(pc, cm, d, n, col, val)) != VX_OK) return st;
  }
  return VX_OK;
}

vx_status vx__pc_sync(vx_precond *pc, cholmod_common *cm, const vx_network *net,
                      const vx_hessian_pattern *pat, const double *values,
                      unsigned long long hash, int *rebuild)
{
  size_t ns = pc->nslot, s, npairs = 0, cap_pairs = 0, i, nmark = 0;
  int *la = NULL, *lb = NULL, *pairs = NULL, *mark = NULL, *cnt = NULL;
  vx_status st = VX_OK;
  *rebuild = 0;
  if (!pc->valid) {
    *rebuild = 1;
    return VX_OK;
  }
  if (pc->hash == hash && pc->nv == net->nv) return VX_OK;
  pc->syncs++;
  if ((st = vx__pc_map(pc, net, rebuild)) != VX_OK || *rebuild) {
    pc->valid = 0;
    return st;
  }
  if ((st = vx__pc_current_rows(pc, pat)) != VX_OK) {
    pc->valid = 0;
    return st;
  }
  la = vx__malloc_array(ns + 1, sizeof(int));
  lb = vx__malloc_array(ns + 1, sizeof(int));
  mark = vx__calloc(ns + 1, sizeof(int));
  cnt = vx__calloc(ns + 1, sizeof(int));
  if (!la || !lb || !mark || !cnt) {
    st = vx__pc_nomem("pattern comparison");
    goto done;
  }
  {
    /* captured slots whose couplings changed are captured again; for the
     * others, entries between uncaptured slots must agree with the base */
    for (s = 0; s < ns; s++) {
      size_t na = vx__pc_cur_slots(&pc->cur, s, la), nb;
      if (!pc->captured[2 * s]) continue;
      nb = vx__pc_mrow_slots(pc, s, lb);
      if (na != nb || memcmp(la, lb, na * sizeof(int))) mark[s] = 1;
    }
    for (s = 0; s < ns; s++) {
      size_t na, nb, x = 0, y = 0;
      if (pc->captured[2 * s] || mark[s]) continue;
      na = vx__pc_cur_slots(&pc->cur, s, la);
      nb = vx__pc_mrow_slots(pc, s, lb);
      /* symmetric difference over columns t > s that are uncaptured */
      while (x < na || y < nb) {
        int a = x < na ? la[x] : INT32_MAX, b = y < nb ? lb[y] : INT32_MAX, t;
        if (a == b) {
          x++;
          y++;
          continue;
        }
        t = a < b ? a : b;
        if (a < b) x++;
        else y++;
        if (t <= (int)s || pc->captured[2 * t] || mark[t]) continue;
        if (npairs + 1 > cap_pairs) {
          size_t cap = 2 * cap_pairs + 32;
          int *q = vx__realloc_array(pairs, 2 * cap, sizeof(int));
          if (!q) {
            st = vx__pc_nomem("pattern comparison");
            goto done;
          }
          pairs = q;
          cap_pairs = cap;
        }
        pairs[2 * npairs] = (int)s;
        pairs[2 * npairs + 1] = t;
        npairs++;
      }
    }
    /* greedy vertex cover of the differing pairs: the touched vertices of
     * the topology change */
    for (;;) {
      int bi = -1, bc = 0;
      memset(cnt, 0, (ns + 1) * sizeof(int));
      for (i = 0; i < npairs; i++) {
        int a = pairs[2 * i], b = pairs[2 * i + 1];
        if (mark[a] || mark[b]) continue;
        cnt[a]++;
        cnt[b]++;
      }
      for (s = 0; s < ns; s++)
        if (cnt[s] > bc) {
          bc = cnt[s];
          bi = (int)s;
        }
      if (bi < 0) break;
      mark[bi] = 1;
    }
  }
  for (s = 0; s < ns; s++) nmark += mark[s] != 0;
  /* capturing costs two forward solves per dof: beyond a few slots a fresh
   * factorization is cheaper, and better */
  if (nmark > VX_PRECOND_MAX_CAPTURE || pc->r + 4 * nmark > VX_PRECOND_MAX_RANK) {
    *rebuild = 1;
    goto done;
  }
  for (s = 0; s < ns; s++)
    if (mark[s] && (st = vx__pc_capture_slot(pc, cm, values, s)) != VX_OK) goto done;
  if (nmark > 0 && pc->r > 0 && !vx__pc_lu(pc)) {
    *rebuild = 1;
    goto done;
  }
  pc->hash = hash;
done:
  vx__free(la);
  vx__free(lb);
  vx__free(pairs);
  vx__free(mark);
  vx__free(cnt);
  if (st != VX_OK || *rebuild) pc->valid = 0;
  return st;
}

vx_status vx__pc_apply(vx_precond *pc, cholmod_common *cm, const double *in, double *out)
{
  size_t ns = pc->ns, v, k, c;
  const int *perm = pc->L->Perm;
  double *bs = pc->ws, *y = pc->wy, *w = pc->wr, *b = pc->Bd->x;
  memset(bs, 0, ns * sizeof(double));
  for (v = 0; v < pc->nv; v++) {
    bs[2 * pc->vslot[v]] = in[2 * v];
    bs[2 * pc->vslot[v] + 1] = in[2 * v + 1];
  }
  for (k = 0; k < ns; k++) b[k] = bs[perm ? perm[k] : (int)k];
  if (!vx__pc_solve2(pc, cm, CHOLMOD_L)) return vx__pc_cholmod_fail(cm, "forward solve");
  memcpy(y, pc->Xd->x, ns * sizeof(double));
  if (pc->r > 0) {
    /* y -= V K^-1 V' y */
    for (c = 0; c < pc->r; c++) {
      const double *vc = pc->V + c * ns;
      const int *nz = pc->Vnz + c * ns;
      size_t m = pc->Vnz_len[c];
      double s = 0;
      for (k = 0; k < m; k++) s += vc[nz[k]] * y[nz[k]];
      w[c] = s;
    }
    vx__pc_lu_solve(pc, w);
    for (c = 0; c < pc->r; c++) {
      const double *vc = pc->V + c * ns;
      const int *nz = pc->Vnz + c * ns;
      size_t m = pc->Vnz_len[c];
      double s = w[c];
      for (k = 0; k < m; k++) y[nz[k]] -= vc[nz[k]] * s;
    }
  }
  memcpy(b, y, ns * sizeof(double));
  if (!vx__pc_solve2(pc, cm, CHOLMOD_Lt)) return vx__pc_cholmod_fail(cm, "backward solve");
  {
    const double *x = pc->Xd->x;
    for (k = 0; k < ns; k++) bs[perm ? perm[k] : (int)k] = x[k];
  }
  for (v = 0; v < pc->nv; v++) {
    out[2 * v] = bs[2 * pc->vslot[v]];
    out[2 * v + 1] = bs[2 * pc->vslot[v] + 1];
  }
  return VX_OK;
}

/* ---- checkpoints (writing and reading: precond_io.c) --------------------- */

vx_status vx__pc_restore(vx_precond *pc, cholmod_common *cm, cholmod_factor *L,
                         const vx__pc_saved *sv)
{
  size_t i;
  vx_status st;
  if ((st = vx__pc_base(pc, cm, L, sv->nslot, sv->colptr, sv->rowind, sv->val, sv->tau0)) !=
      VX_OK)
    return st;
  if ((st = vx__pc_vmap(pc, sv->nv)) != VX_OK) return st;
  memcpy(pc->slot_vid, sv->slot_vid, sv->nslot * sizeof(long));
  memcpy(pc->slot_pos, sv->slot_pos, 2 * sv->nslot * sizeof(double));
  memcpy(pc->vslot, sv->vslot, sv->nv * sizeof(int));
  pc->nv = sv->nv;
  /* replaying the captures in order recomputes V and K bitwise */
  for (i = 0; i < sv->log_n; i++) {
    size_t a = sv->log_start[i];
    if ((st = vx__pc_capture(pc, cm, (size_t)sv->log_dof[i], sv->log_start[i + 1] - a,
                             sv->log_col + a, sv->log_val + a)) != VX_OK)
      return st;
  }
  if (pc->r > 0 && !vx__pc_lu(pc))
    return vx__fail(VX_ERR_FORMAT, "stored preconditioner has a singular capacitance matrix");
  pc->hash = sv->hash;
  pc->base_hash = sv->base_hash;
  pc->map_hash = sv->map_hash;
  pc->valid = 1;
  return VX_OK;
}
