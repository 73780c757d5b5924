/* fig1: paper Fig. 1D, a relaxed noisy network under the three boundary
 * conditions of the protocol: fixed box, pure shear, and simple shear with
 * its Lees-Edwards skew.
 *
 * One realization (seed S): an N x N hexagonal network (10 x 10 at quick
 * and paper scale, 6 x 6 at smoke) is prepared in a fixed box with
 * fluctuating tensions, DeltaLambda/Lambda0 = 0.5 (paper App. A), for
 * t_prep (50 tau at paper scale, as the paper prepares its networks).
 * Its checkpoint is then continued three times for t_box = 2 tau, once per
 * box mode: fixed, pure shear at V~xx = --pure (default 0.1/tau: Lx grows by
 * e^0.2) and simple shear at V~xy = --simple (default 0.07/tau: skew s =
 * 2 v0 Ly t_box, about a quarter of Lx). The three continuations load the
 * same checkpoint, so they see the same tension noise and differ only by
 * the box. They run as the three tasks of one ensemble (one per thread,
 * results kept in OUT/runs/, see figcommon.h).
 *
 * Output: OUT/fig1_cells.tsv (every cell polygon, unwrapped, vertices in
 * counter-clockwise order, closed by repeating the first vertex, with its
 * neighbour number; polygons separated by a blank line, panels by two, so
 * gnuplot's `index` selects a panel), OUT/fig1_box.tsv (the box outline of
 * each panel), OUT/fig1.png (examples/plots/fig1.gp). Only what the scene
 * needs is modelled: no analyser. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "figcommon.h"

/** Polygons with more sides than this are not expected in a relaxed
 *  Table I network (the largest seen are 9-10); the run fails if one is. */
#define FIG1_MAX_SIDES 16
/** Per panel: lx, ly, skew, time, cells, T1 count, then per cell: id,
 *  sides, FIG1_MAX_SIDES x (x, y). */
#define FIG1_HEAD 6
#define FIG1_CELL (2 + 2 * FIG1_MAX_SIDES)

static const char *const panel_name[3] = {"fixed box", "pure shear", "simple shear"};

typedef struct {
  const char *prep;   /* checkpoint of the prepared network */
  size_t n_cells;
  double t_box;       /* duration of the box phase [tau] */
  double rate[3];     /* box rate per panel [1/tau] */
} fig1_ctx;

typedef struct {
  fig_task *task;
  double t0, total;
} progress_ctx;

static vx_status progress(void *ctx, const vx_network *net, vx_phase phase,
                          const vx_observables *o)
{
  progress_ctx *p = ctx;
  (void)net;
  if (phase == VX_PHASE_STEP_END) fig_task_progress(p->task, o->time - p->t0, p->total);
  return VX_OK;
}

/* Centroid-wrap a polygon into the primary cell of the box h = [[lx, s],
 * [0, ly]] (shift by whole lattice vectors (lx, 0), (s, ly)), so the
 * picture tiles the box with cells overhanging its edges by at most half a
 * cell. */
static void wrap_polygon(double *xy, size_t n, double lx, double ly, double s)
{
  double cx = 0, cy = 0, fx, fy;
  size_t k;
  for (k = 0; k < n; k++) {
    cx += xy[2 * k];
    cy += xy[2 * k + 1];
  }
  cx /= (double)n;
  cy /= (double)n;
  fy = floor(cy / ly);
  fx = floor((cx - s * cy / ly) / lx);
  for (k = 0; k < n; k++) {
    xy[2 * k] -= fx * lx + fy * s;
    xy[2 * k + 1] -= fy * ly;
  }
}

static int run_panel(fig_task *task, const fig_args *a, void *vctx)
{
  const fig1_ctx *c = vctx;
  vx_protocol *p = NULL;
  vx_network *net = NULL;
  vx_observables o = {.struct_size = sizeof(vx_observables)};
  vx_event_counts counts;
  progress_ctx pc;
  double *r = task->result, xy[2 * FIG1_MAX_SIDES];
  const vx_box_mode modes[3] = {VX_BOX_FIXED, VX_BOX_PURE_SHEAR, VX_BOX_SIMPLE_SHEAR};
  size_t cidx, k;
  int i = task->index, rc = 1;
  vx_status st;
  (void)a;
  st = vx_protocol_load(&p, &net, c->prep);
  if (st != VX_OK) {
    fprintf(stderr, "fig1: vx_protocol_load(%s): %s\n", c->prep, vx_last_error());
    return 1;
  }
  pc.task = task;
  pc.t0 = vx_protocol_time(p);
  pc.total = c->t_box;
  if ((st = vx_protocol_set_box(p, modes[i], c->rate[i])) != VX_OK ||
      (st = vx_protocol_set_observer(p, progress, &pc)) != VX_OK ||
      (st = vx_protocol_advance(p, c->t_box)) != VX_OK ||
      (st = vx_protocol_observables(p, &o)) != VX_OK) {
    fprintf(stderr, "fig1: %s panel: %s\n", panel_name[i], vx_last_error());
    goto out;
  }
  if (vx_network_cell_count(net) != c->n_cells) {
    fprintf(stderr, "fig1: %s panel: cell count changed from %zu to %zu\n", panel_name[i],
            c->n_cells, vx_network_cell_count(net));
    goto out;
  }
  vx_protocol_counts(p, &counts);
  r[0] = o.lx;
  r[1] = o.ly;
  r[2] = o.skew;
  r[3] = o.time;
  r[4] = (double)c->n_cells;
  r[5] = (double)counts.t1;
  for (cidx = 0; cidx < c->n_cells; cidx++) {
    double *row = r + FIG1_HEAD + cidx * FIG1_CELL;
    size_t n = vx_network_cell_polygon(net, cidx, FIG1_MAX_SIDES, NULL, xy);
    if (n < 3 || n > FIG1_MAX_SIDES) {
      fprintf(stderr, "fig1: %s panel: cell %zu has %zu sides (supported: 3 to %d)\n",
              panel_name[i], cidx, n, FIG1_MAX_SIDES);
      goto out;
    }
    wrap_polygon(xy, n, o.lx, o.ly, o.skew);
    row[0] = (double)vx_network_cell_id(net, cidx);
    row[1] = (double)n;
    for (k = 0; k < 2 * n; k++) row[2 + k] = xy[k];
  }
  rc = 0;
out:
  vx_protocol_destroy(p);
  vx_network_destroy(net);
  return rc;
}

/* Prepare the network: hexagons relaxed with fluctuating tensions in a
 * fixed box, saved as a checkpoint the panels continue from. */
static int prepare(const fig_args *a, int n, double t_prep, const char *path)
{
  vx_network *net = NULL;
  vx_protocol *p = NULL;
  vx_protocol_options o;
  double t, last = fig_now(), start = last;
  const double chunk = 1.0; /* tau between progress checks */
  int rc = 1;
  vx_status st;
  if ((st = vx_network_create_hexagonal(&net, n, n, NULL)) != VX_OK) {
    fprintf(stderr, "fig1: vx_network_create_hexagonal(%d, %d): %s\n", n, n, vx_last_error());
    return 1;
  }
  vx_protocol_options_init(&o);
  o.seed = a->seed; /* Table I: DeltaLambda = 0.06 = 0.5 Lambda0, dt = 0.01 */
  if ((st = vx_protocol_create(&p, net, &o)) != VX_OK) {
    fprintf(stderr, "fig1: vx_protocol_create: %s\n", vx_last_error());
    goto out;
  }
  for (t = 0; t < t_prep - 1e-9; t += chunk) {
    double dur = fmin(chunk, t_prep - t), now;
    if ((st = vx_protocol_advance(p, dur)) != VX_OK) {
      fprintf(stderr, "fig1: preparation at t = %g: %s\n", vx_protocol_time(p), vx_last_error());
      goto out;
    }
    now = fig_now();
    if (now - last >= 2.0) {
      double eta = (now - start) * (t_prep - t - dur) / (t + dur);
      fprintf(stderr, "fig1 [prepare]: t %.3g/%.3g, ETA %.0fs\n", t + dur, t_prep, eta);
      last = now;
    }
  }
  if ((st = vx_protocol_save(p, path)) != VX_OK) {
    fprintf(stderr, "fig1: vx_protocol_save(%s): %s\n", path, vx_last_error());
    goto out;
  }
  rc = 0;
out:
  vx_protocol_destroy(p);
  vx_network_destroy(net);
  return rc;
}

static int write_outputs(const fig_args *a, const fig1_ctx *c, const double *res, int n,
                         double t_prep, size_t n_result)
{
  fig_tsv *cells, *box;
  FILE *f;
  int i, bad;
  size_t cidx, k;
  cells = fig_tsv_open(a, "fig1_cells.tsv",
                       "paper Fig. 1D: cell polygons of a noisy network under three boundary "
                       "conditions");
  if (!cells) return 1;
  fig_tsv_param(cells, "network", "%d x %d hexagons, Table I parameters, dt = 0.01 tau", n, n);
  fig_tsv_param(cells, "preparation", "%g tau fixed box, DeltaLambda/Lambda0 = 0.5, seed %lu",
                t_prep, a->seed);
  fig_tsv_param(cells, "panels",
                "then %g tau from the same checkpoint (same tension noise) in each box: "
                "0 fixed box, 1 pure shear V~xx = %g/tau, 2 simple shear V~xy = %g/tau",
                c->t_box, c->rate[1], c->rate[2]);
  for (i = 0; i < 3; i++) {
    const double *r = res + (size_t)i * n_result;
    fig_tsv_param(cells, "panel", "%d %s: t = %g tau, box Lx = %.6f, Ly = %.6f, skew s = %.6f, "
                  "%g T1 transitions since the start",
                  i, panel_name[i], r[3], r[0], r[1], r[2], r[5]);
  }
  fig_tsv_param(cells, "layout", "one polygon per cell (first vertex repeated at the end), "
                "centroid wrapped into the box; blank line between cells, two between panels");
  fig_tsv_columns(cells, "panel[1]", "cell_id[1]", "neighbours[1]", "vertex[1]", "x[sqrt(A0)]",
                  "y[sqrt(A0)]", NULL);
  f = fig_tsv_file(cells);
  for (i = 0; i < 3; i++) {
    const double *r = res + (size_t)i * n_result;
    if (i > 0) fputs("\n\n", f);
    for (cidx = 0; cidx < c->n_cells; cidx++) {
      const double *row = r + FIG1_HEAD + cidx * FIG1_CELL;
      size_t ns = (size_t)row[1];
      if (cidx > 0) fputc('\n', f);
      for (k = 0; k <= ns; k++) {
        size_t v = k % ns;
        fprintf(f, "%d\t%ld\t%zu\t%zu\t%.9g\t%.9g\n", i, (long)row[0], ns, v, row[2 + 2 * v],
                row[3 + 2 * v]);
      }
    }
  }
  bad = fig_tsv_close(cells) != 0;
  box = fig_tsv_open(a, "fig1_box.tsv", "paper Fig. 1D: box outline of each panel");
  if (!box) return 1;
  fig_tsv_param(box, "layout", "corners (0,0), (Lx,0), (Lx+s,Ly), (s,Ly), closed; panels "
                "separated by two blank lines");
  fig_tsv_columns(box, "panel[1]", "x[sqrt(A0)]", "y[sqrt(A0)]", NULL);
  f = fig_tsv_file(box);
  for (i = 0; i < 3; i++) {
    const double *r = res + (size_t)i * n_result;
    const double cx[5] = {0, r[0], r[0] + r[2], r[2], 0}, cy[5] = {0, 0, r[1], r[1], 0};
    if (i > 0) fputs("\n\n", f);
    for (k = 0; k < 5; k++) fprintf(f, "%d\t%.9g\t%.9g\n", i, cx[k], cy[k]);
  }
  bad |= fig_tsv_close(box) != 0;
  return bad;
}

int main(int argc, char **argv)
{
  const int realizations[3] = {3, 3, 3};
  double pure = 0.1, simple = 0.07;
  const fig_option opts[] = {
    {"pure", "pure-shear rate V~xx of panel 1 [1/tau] (default 0.1)", &pure},
    {"simple", "simple-shear rate V~xy = v0 of panel 2 [1/tau] (default 0.07)", &simple},
  };
  fig_args a;
  fig1_ctx c;
  char tag[128], file[256], prep[4096];
  double *res = NULL, t_prep, t0 = fig_now();
  size_t n_result;
  int n, r, rc = 1;
  r = fig_parse(&a, argc, argv, "fig1",
                "paper Fig. 1D: a relaxed noisy network under the fixed, pure-shear and "
                "simple-shear (Lees-Edwards) boundary conditions, cells coloured by neighbour "
                "number. One realization (--seed); --realizations is ignored (three panels).",
                realizations, opts, 2);
  if (r != 0) return fig_finish(&a, r < 0);
  a.realizations = 3;
  /* smoke: small and short; quick/paper: the paper's 10 x 10 (Fig. 1D) */
  n = a.scale == FIG_SMOKE ? 6 : 10;
  t_prep = a.scale == FIG_SMOKE ? 0.5 : a.scale == FIG_QUICK ? 10.0 : 50.0;
  c.t_box = a.scale == FIG_SMOKE ? 0.5 : 2.0;
  c.rate[0] = 0;
  c.rate[1] = pure;
  c.rate[2] = simple;
  c.n_cells = (size_t)n * (size_t)n;
  /* The tag names everything the result depends on (the seed is checked
   * separately from each result file). */
  snprintf(tag, sizeof tag, "fig1-%s-n%d-prep%g-box%g-pure%g-simple%g", fig_scale_name(a.scale),
           n, t_prep, c.t_box, pure, simple);
  /* The preparation is deterministic, so MPI ranks and FIG_SHARD processes
   * that share a file system may all write it (vx_protocol_save writes a
   * unique temporary file and renames it: the content is the same). */
  snprintf(file, sizeof file, "runs/%s-prep.ckpt", tag);
  if (fig_out_path(&a, file, prep, sizeof prep) != 0) return fig_finish(&a, 1);
  c.prep = prep;
  n_result = FIG1_HEAD + c.n_cells * FIG1_CELL;
  res = malloc(3 * n_result * sizeof *res);
  if (!res) {
    fprintf(stderr, "fig1: out of memory\n");
    return fig_finish(&a, 1);
  }
  if (!fig_ensemble_finished(&a, tag, 3, (int)n_result) && prepare(&a, n, t_prep, prep) != 0)
    goto out;
  if (fig_run_ensemble(&a, tag, 3, (int)n_result, run_panel, &c, res) != 0) goto out;
  remove(prep);
  if (fig_is_root(&a)) {
    if (write_outputs(&a, &c, res, n, t_prep, n_result) != 0) goto out;
    if (fig_plot(&a, "fig1") != 0) goto out;
    printf("fig1: %d x %d network, %g tau preparation, %g tau per panel; T1 transitions "
           "%g / %g / %g (fixed / pure / simple); simple-shear skew s = %.3f of Lx = %.3f; "
           "%.1f s; wrote %s/fig1_cells.tsv, fig1_box.tsv, fig1.png\n",
           n, n, t_prep, c.t_box, res[5], res[n_result + 5], res[2 * n_result + 5],
           res[2 * n_result + 2], res[2 * n_result + 0], fig_now() - t0, a.out);
  }
  rc = 0;
out:
  free(res);
  return fig_finish(&a, rc);
}
