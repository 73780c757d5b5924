/* convert: a tissue from a plain vertex/face table -> a libvertex network,
 * relaxed, written as VTK XML PolyData for ParaView (issue 20).
 *
 * usage: convert TABLE OUT.vtp [--network OUT.vxn] [--no-relax] [--one-based]
 *                [--reverse] [--merge TOL] [--tol F]
 *
 * The table (docs/polygons-vtk.md, "Vertex/face tables"): one record per
 * line, fields separated by blanks and/or commas, '#' starts a comment:
 *
 *   box LX LY [SKEW]          the periodic box h = [[LX, SKEW], [0, LY]]
 *   v X Y                     a vertex (numbered 0, 1, ... in file order)
 *   c V0 V1 V2 ...            a cell: its vertex numbers, counter-clockwise
 *
 * ("vertex" and "cell", and OBJ's "f", are accepted for v and c.) This is
 * what tyssue's vert_df (x, y) and face-ordered edge_df (srce per face),
 * Chaste's .node/.cell files or cellGPU's vertex positions and cell-vertex
 * lists give after a one-line reshaping (docs/polygons-vtk.md shows how).
 * --one-based: vertex numbers start at 1 (OBJ); --reverse: the cells are
 * listed clockwise; --merge TOL: vertices closer than TOL mean cell
 * diameters (modulo the box) are one vertex (default 1e-9; exports with few
 * decimals need ~1e-5).
 *
 * The network is relaxed with Newton (default solver options, or --tol);
 * a bond that collapses at fixed topology gets a T1 (vx_topology_apply, no
 * noise, no extrusion) and the relaxation goes on. --network also writes
 * the relaxed network in libvertex's own format, for bench_protocol --in,
 * bench_relax --in and speed --in. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "vertex.h"

typedef struct {
  size_t nv, nc, ne, cap_v, cap_c, cap_e;
  double *xy;
  size_t *start, *cv;
  double box[3]; /* Lx, Ly, skew */
  int have_box;
} table;

static int grow(void **p, size_t *cap, size_t need, size_t elem)
{
  size_t c = *cap ? *cap : 64;
  void *q;
  if (need <= *cap) return 1;
  while (c < need) c *= 2;
  q = realloc(*p, c * elem);
  if (!q) return 0;
  *p = q;
  *cap = c;
  return 1;
}

static int parse_number(const char *tok, double *x)
{
  char *end;
  if (!tok) return 0;
  *x = strtod(tok, &end);
  return end != tok && *end == 0;
}

/* Read the table; 0 on success, else prints "file:line: problem". */
static int read_table(const char *path, int one_based, table *t)
{
  FILE *f = fopen(path, "r");
  char *line = NULL, *tok;
  size_t cap = 0;
  long lineno = 0;
  const char *sep = " \t,\r\n";
  memset(t, 0, sizeof *t);
  if (!f) {
    perror(path);
    return 1;
  }
  if (!grow((void **)&t->start, &t->cap_c, 1, sizeof(size_t))) goto nomem;
  t->start[0] = 0;
  while (getline(&line, &cap, f) >= 0) {
    char *hash = strchr(line, '#');
    lineno++;
    if (hash) *hash = 0;
    tok = strtok(line, sep);
    if (!tok) continue;
    if (!strcmp(tok, "box")) {
      int k, n = 0;
      t->box[2] = 0;
      for (k = 0; k < 3; k++) {
        tok = strtok(NULL, sep);
        if (!tok) break;
        if (!parse_number(tok, &t->box[k])) goto bad;
        n++;
      }
      if (n < 2) goto bad;
      t->have_box = 1;
    } else if (!strcmp(tok, "v") || !strcmp(tok, "vertex")) {
      if (!grow((void **)&t->xy, &t->cap_v, 2 * (t->nv + 1), sizeof(double))) goto nomem;
      if (!parse_number(strtok(NULL, sep), &t->xy[2 * t->nv]) ||
          !parse_number(strtok(NULL, sep), &t->xy[2 * t->nv + 1]))
        goto bad;
      t->nv++;
    } else if (!strcmp(tok, "c") || !strcmp(tok, "cell") || !strcmp(tok, "f")) {
      double x;
      while ((tok = strtok(NULL, sep))) {
        if (!parse_number(tok, &x) || !(x >= (one_based ? 1 : 0) && x < 1e15) || x != (double)(long)x)
          goto bad;
        if (!grow((void **)&t->cv, &t->cap_e, t->ne + 1, sizeof(size_t))) goto nomem;
        t->cv[t->ne++] = (size_t)x - (one_based ? 1 : 0);
      }
      if (!grow((void **)&t->start, &t->cap_c, t->nc + 2, sizeof(size_t))) goto nomem;
      t->start[++t->nc] = t->ne;
    } else {
      fprintf(stderr, "%s:%ld: unknown record '%s' (expected box, v or c)\n", path, lineno, tok);
      goto fail;
    }
  }
  free(line);
  fclose(f);
  if (!t->have_box) {
    fprintf(stderr, "%s: no 'box LX LY [SKEW]' line\n", path);
    return 1;
  }
  return 0;
bad:
  fprintf(stderr, "%s:%ld: malformed '%s' record\n", path, lineno, tok ? tok : "(end of line)");
  goto fail;
nomem:
  fprintf(stderr, "%s: out of memory\n", path);
fail:
  free(line);
  fclose(f);
  return 1;
}

static void table_free(table *t)
{
  free(t->xy);
  free(t->start);
  free(t->cv);
}

/* Newton; T1s where a bond collapses (as the protocol does in a step). */
static vx_status relax(vx_network *net, double tol, vx_relax_stats *stats, int *rounds)
{
  vx_solver *s = NULL;
  vx_solver_options so;
  vx_topology_options to;
  vx_status st;
  vx_solver_options_init(&so);
  if (tol > 0) so.force_tolerance = tol;
  vx_topology_options_init(&to);
  to.delta_lambda = 0;
  to.a_min = 0;
  if ((st = vx_solver_create(&s, &so)) != VX_OK) return st;
  for (*rounds = 0;; (*rounds)++) {
    int changed = 0;
    st = vx_solver_relax(s, net, stats);
    if (st != VX_ERR_NOT_CONVERGED || *rounds == 1000) break;
    if (vx_topology_apply(net, &to, NULL, NULL, 0, NULL, &changed) != VX_OK || !changed) break;
  }
  vx_solver_destroy(s);
  return st;
}

int main(int argc, char **argv)
{
  const char *in = NULL, *out = NULL, *netout = NULL;
  int one_based = 0, reverse = 0, do_relax = 1, i, rounds = 0;
  double merge = 1e-9, tol = 0, si0, si1;
  table t;
  vx_network *net = NULL;
  vx_polygon_options po;
  vx_tensor box;
  vx_relax_stats stats = {.struct_size = sizeof(vx_relax_stats)};
  vx_status st;
  for (i = 1; i < argc; i++) {
    if (!strcmp(argv[i], "--network") && i + 1 < argc) netout = argv[++i];
    else if (!strcmp(argv[i], "--no-relax")) do_relax = 0;
    else if (!strcmp(argv[i], "--one-based")) one_based = 1;
    else if (!strcmp(argv[i], "--reverse")) reverse = 1;
    else if (!strcmp(argv[i], "--merge") && i + 1 < argc) merge = atof(argv[++i]);
    else if (!strcmp(argv[i], "--tol") && i + 1 < argc) tol = atof(argv[++i]);
    else if (argv[i][0] != '-' && !in) in = argv[i];
    else if (argv[i][0] != '-' && !out) out = argv[i];
    else {
      fprintf(stderr,
              "usage: %s TABLE OUT.vtp [--network OUT.vxn] [--no-relax] [--one-based] "
              "[--reverse] [--merge TOL] [--tol F]\n",
              argv[0]);
      return strcmp(argv[i], "--help") ? 2 : 0;
    }
  }
  if (!in || !out) {
    fprintf(stderr, "usage: %s TABLE OUT.vtp [options] (--help)\n", argv[0]);
    return 2;
  }
  if (read_table(in, one_based, &t) != 0) return 1;
  if (reverse) {
    size_t c, a, b;
    for (c = 0; c < t.nc; c++)
      for (a = t.start[c], b = t.start[c + 1] - 1; a < b; a++, b--) {
        size_t x = t.cv[a];
        t.cv[a] = t.cv[b];
        t.cv[b] = x;
      }
  }
  box.xx = t.box[0];
  box.xy = t.box[2];
  box.yx = 0;
  box.yy = t.box[1];
  vx_polygon_options_init(&po);
  po.merge_tolerance = merge;
  st = vx_network_create_polygons_with_options(&net, t.nv, t.xy, t.nc, t.start, t.cv, &box, NULL,
                                               &po);
  table_free(&t);
  if (st != VX_OK) {
    fprintf(stderr, "%s: not a tiling: %s: %s\n", in, vx_status_string(st), vx_last_error());
    return 1;
  }
  vx_network_mean_shape(net, NULL, NULL, &si0, NULL);
  printf("%s: %zu cells, %zu vertices, %zu bonds; max force %.3e, mean shape index %.4f\n", in,
         vx_network_cell_count(net), vx_network_vertex_count(net), vx_network_bond_count(net),
         vx_network_max_force(net), si0);
  if (do_relax) {
    st = relax(net, tol, &stats, &rounds);
    if (st != VX_OK) {
      fprintf(stderr, "relaxation failed: %s: %s\n", vx_status_string(st), vx_last_error());
      vx_network_destroy(net);
      return 1;
    }
    vx_network_mean_shape(net, NULL, NULL, &si1, NULL);
    printf("relaxed: max force %.3e after %d T1 rounds; %zu cells, %zu vertices; mean shape "
           "index %.4f; energy %.10f\n",
           stats.max_force, rounds, vx_network_cell_count(net), vx_network_vertex_count(net), si1,
           stats.energy);
  }
  if ((st = vx_network_write_vtk(net, out)) != VX_OK ||
      (netout && (st = vx_network_write(net, netout)) != VX_OK)) {
    fprintf(stderr, "writing: %s: %s\n", vx_status_string(st), vx_last_error());
    vx_network_destroy(net);
    return 1;
  }
  printf("wrote %s%s%s\n", out, netout ? " and " : "", netout ? netout : "");
  vx_network_destroy(net);
  return 0;
}
