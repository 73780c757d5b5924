/* The lagged-factor preconditioner in checkpoints: writing its state and
 * reading it back (section "precond", docs/file-format.md); the restore,
 * which needs the factorization internals, is in precond.c. */
#include "precond.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void vx__pc_print_ints(FILE *f, const int *a, size_t n)
{
  size_t i;
  for (i = 0; i < n; i++) fprintf(f, "%d%c", a[i], (i % 16 == 15 || i + 1 == n) ? '\n' : ' ');
}

static void vx__pc_print_doubles(FILE *f, const double *a, size_t n)
{
  size_t i;
  for (i = 0; i < n; i++) fprintf(f, "%a%c", a[i], (i % 8 == 7 || i + 1 == n) ? '\n' : ' ');
}

vx_status vx__pc_print(FILE *f, const vx_precond *pc)
{
  size_t i;
  if (!pc->valid) {
    fprintf(f, "precond 0\n");
    return VX_OK;
  }
  fprintf(f, "precond 1 %zu %zu %a %llu %llu %llu %zu %zu\n", pc->nslot, pc->bnnz, pc->tau0,
          pc->hash, pc->base_hash, pc->map_hash, pc->nv, pc->log_n);
  vx__pc_print_ints(f, pc->bcolptr, pc->ns + 1);
  vx__pc_print_ints(f, pc->browind, pc->bnnz);
  vx__pc_print_doubles(f, pc->bval, pc->bnnz);
  for (i = 0; i < pc->nslot; i++)
    fprintf(f, "%ld%c", pc->slot_vid[i], (i % 16 == 15 || i + 1 == pc->nslot) ? '\n' : ' ');
  vx__pc_print_doubles(f, pc->slot_pos, 2 * pc->nslot);
  vx__pc_print_ints(f, pc->vslot, pc->nv);
  for (i = 0; i < pc->log_n; i++) {
    size_t a = pc->log_start[i], n = pc->log_start[i + 1] - a;
    fprintf(f, "%d %zu\n", pc->log_dof[i], n);
    vx__pc_print_ints(f, pc->log_col + a, n);
    vx__pc_print_doubles(f, pc->log_val + a, n);
  }
  return VX_OK;
}

void vx__pc_saved_free(vx__pc_saved *sv)
{
  vx__free(sv->colptr);
  vx__free(sv->rowind);
  vx__free(sv->val);
  vx__free(sv->slot_vid);
  vx__free(sv->slot_pos);
  vx__free(sv->vslot);
  vx__free(sv->log_dof);
  vx__free(sv->log_start);
  vx__free(sv->log_col);
  vx__free(sv->log_val);
  memset(sv, 0, sizeof *sv);
}

static vx_status vx__pc_read_ull(vx_reader *r, const char *what, unsigned long long *x)
{
  char *e;
  if (!vx__read_token(r))
    return vx__fail(VX_ERR_FORMAT, "line %ld: expected %s, found end of file", r->line, what);
  *x = strtoull(r->tok, &e, 10);
  if (e == r->tok || *e != 0)
    return vx__fail(VX_ERR_FORMAT, "line %ld: %s: '%s' is not an unsigned integer", r->line, what,
                    r->tok);
  return VX_OK;
}

static vx_status vx__pc_read_ints(vx_reader *r, const char *what, long lo, long hi, int *a,
                                  size_t n)
{
  size_t i;
  vx_status st;
  for (i = 0; i < n; i++) {
    long v;
    if ((st = vx__read_long(r, what, lo, hi, &v)) != VX_OK) return st;
    a[i] = (int)v;
  }
  return VX_OK;
}

static vx_status vx__pc_read_doubles(vx_reader *r, const char *what, double *a, size_t n)
{
  size_t i;
  vx_status st;
  for (i = 0; i < n; i++)
    if ((st = vx__read_double(r, what, &a[i])) != VX_OK) return st;
  return VX_OK;
}

vx_status vx__pc_parse(vx_reader *r, vx__pc_saved *sv)
{
  long valid;
  size_t i, ns, budget = (size_t)(r->end - r->p) / 2 + 1, total = 0;
  vx_status st;
  memset(sv, 0, sizeof *sv);
  if ((st = vx__read_keyword(r, "precond")) != VX_OK ||
      (st = vx__read_long(r, "preconditioner flag", 0, 1, &valid)) != VX_OK)
    return st;
  if (!valid) return VX_OK;
  if ((st = vx__read_size(r, "slot count", budget / 4, &sv->nslot)) != VX_OK ||
      (st = vx__read_size(r, "base entries", budget, &sv->bnnz)) != VX_OK ||
      (st = vx__read_double(r, "base shift", &sv->tau0)) != VX_OK ||
      (st = vx__pc_read_ull(r, "mapped topology", &sv->hash)) != VX_OK ||
      (st = vx__pc_read_ull(r, "base topology", &sv->base_hash)) != VX_OK ||
      (st = vx__pc_read_ull(r, "remapped topology", &sv->map_hash)) != VX_OK ||
      (st = vx__read_size(r, "mapped vertex count", budget, &sv->nv)) != VX_OK ||
      (st = vx__read_size(r, "capture count", budget, &sv->log_n)) != VX_OK)
    return st;
  if (sv->nslot == 0 || sv->nslot > (size_t)INT32_MAX / 4)
    return vx__fail(VX_ERR_FORMAT, "line %ld: preconditioner slot count %zu", r->line, sv->nslot);
  ns = 2 * sv->nslot;
  sv->colptr = vx__malloc_array(ns + 1, sizeof(int));
  sv->rowind = vx__malloc_array(sv->bnnz ? sv->bnnz : 1, sizeof(int));
  sv->val = vx__malloc_array(sv->bnnz ? sv->bnnz : 1, sizeof(double));
  sv->slot_vid = vx__malloc_array(sv->nslot, sizeof(long));
  sv->slot_pos = vx__malloc_array(2 * sv->nslot, sizeof(double));
  sv->vslot = vx__malloc_array(sv->nv ? sv->nv : 1, sizeof(int));
  sv->log_dof = vx__malloc_array(sv->log_n ? sv->log_n : 1, sizeof(int));
  sv->log_start = vx__malloc_array(sv->log_n + 1, sizeof(size_t));
  if (!sv->colptr || !sv->rowind || !sv->val || !sv->slot_vid || !sv->slot_pos || !sv->vslot ||
      !sv->log_dof || !sv->log_start)
    return vx__pc_nomem("reading the preconditioner");
  if ((st = vx__pc_read_ints(r, "base column pointer", 0, (long)sv->bnnz, sv->colptr, ns + 1)) !=
          VX_OK ||
      (st = vx__pc_read_ints(r, "base row index", 0, (long)ns - 1, sv->rowind, sv->bnnz)) != VX_OK ||
      (st = vx__pc_read_doubles(r, "base value", sv->val, sv->bnnz)) != VX_OK)
    return st;
  /* the base must be an upper-triangular CSC matrix with sorted columns */
  if (sv->colptr[0] != 0 || (size_t)sv->colptr[ns] != sv->bnnz)
    return vx__fail(VX_ERR_FORMAT, "line %ld: preconditioner base: bad column pointers", r->line);
  for (i = 0; i < ns; i++) {
    int k;
    if (sv->colptr[i + 1] < sv->colptr[i])
      return vx__fail(VX_ERR_FORMAT, "line %ld: preconditioner base: bad column pointers",
                      r->line);
    for (k = sv->colptr[i]; k < sv->colptr[i + 1]; k++)
      if ((size_t)sv->rowind[k] > i || (k > sv->colptr[i] && sv->rowind[k] <= sv->rowind[k - 1]))
        return vx__fail(VX_ERR_FORMAT,
                        "line %ld: preconditioner base: column %zu is not upper and sorted",
                        r->line, i);
  }
  for (i = 0; i < sv->nslot; i++) {
    long v;
    if ((st = vx__read_long(r, "slot vertex id", -1, LONG_MAX, &v)) != VX_OK) return st;
    sv->slot_vid[i] = v;
  }
  if ((st = vx__pc_read_doubles(r, "slot position", sv->slot_pos, 2 * sv->nslot)) != VX_OK ||
      (st = vx__pc_read_ints(r, "vertex slot", 0, (long)sv->nslot - 1, sv->vslot, sv->nv)) !=
          VX_OK)
    return st;
  sv->log_start[0] = 0;
  for (i = 0; i < sv->log_n; i++) {
    long d;
    size_t n;
    int *c;
    double *v;
    if ((st = vx__read_long(r, "captured dof", 0, (long)ns - 1, &d)) != VX_OK ||
        (st = vx__read_size(r, "captured row length", ns, &n)) != VX_OK)
      return st;
    c = vx__realloc_array(sv->log_col, total + n + 1, sizeof(int));
    if (c) sv->log_col = c;
    v = vx__realloc_array(sv->log_val, total + n + 1, sizeof(double));
    if (v) sv->log_val = v;
    if (!c || !v) return vx__pc_nomem("reading the preconditioner");
    if ((st = vx__pc_read_ints(r, "captured column", 0, (long)ns - 1, sv->log_col + total, n)) !=
            VX_OK ||
        (st = vx__pc_read_doubles(r, "captured value", sv->log_val + total, n)) != VX_OK)
      return st;
    sv->log_dof[i] = (int)d;
    total += n;
    sv->log_start[i + 1] = total;
  }
  sv->valid = 1;
  return VX_OK;
}

