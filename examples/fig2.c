/* fig2: paper Fig. 2C-D (App. B), the shear decomposition of a single
 * forced T1 transition in both triangulations.
 *
 * A 10 x 10 network of regular hexagons in its ground state (Table I, no
 * noise). The vertical bond nearest to the centre of the box is shrunk
 * linearly to zero length in 50 steps, the network is brought to force
 * balance after each (with the bond held at its imposed length), the T1
 * swap is made at zero length (vx_network_t1), and the new, horizontal
 * bond is grown linearly to the ground-state length in 50 steps, again
 * with force balance after each. Every state feeds two analysers, dual and
 * subcellular (vertex/triangulation.h): the motion between two states with
 * vx_analyser_advance, the swap with vx_analyser_rearrange.
 *
 * Holding the bond at length L (docs/topology.md, "Recipe for the fig2
 * scene"): the constrained force balance is the free force balance with
 * the bond's line tension Lambda_b set to the Lagrange multiplier of the
 * constraint, i.e. to the tension at which the relaxed bond has length L.
 * l_b(Lambda_b) decreases with Lambda_b and drops to zero when the bond
 * collapses, so Lambda_b is found by a bracketed Illinois (modified regula
 * falsi) iteration, each trial relaxing a copy of the last accepted state;
 * a collapsed trial counts as length 0 and never becomes a starting point.
 * At L = 0 the bond has no defined force, so that state is the previous
 * balanced state with the bond's two ends moved together (no relaxation).
 *
 * The scene is deterministic and the same at every --scale (smoke, quick
 * and paper all run the paper's 10 x 10 scene; --seed, --threads and
 * --realizations have no effect). Time is counted in steps: t_k = 50 is the
 * swap, T = 100 the end.
 *
 * Output: OUT/fig2.tsv (one row per state, two rows at t_k: before and
 * after the swap), OUT/fig2.png (examples/plots/fig2.gp), and the checks
 * of paper App. B on stdout (and as `# check:` lines in the TSV). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "figcommon.h"

/** Steps to shrink and to grow (paper App. B). */
#define FIG2_STEPS 50
/** The relaxed bond length must match the imposed one to this [sqrt(A0)]:
 *  10x the length change that the force tolerance 1e-10 allows for the
 *  softest bond met (dl/dLambda ~ 10 near collapse). */
#define FIG2_LENGTH_TOL 1e-9
/** Root-finder iterations per step before giving up. */
#define FIG2_MAX_TRIALS 100
/** A trial whose relaxation drives any bond below this fraction of the
 *  shortest imposed length has collapsed (length 0). */
#define FIG2_COLLAPSE_FRACTION 0.25

typedef struct {
  vx_solver *solver;
  size_t bond;
  int relaxations; /* total relaxations so far */
} scene;

/* Relax a copy of `start` with the bond's tension at lam. *len = relaxed
 * length (0 if the bond collapsed, then *out = NULL); 0 or -1 (message). */
static int trial(scene *sc, const vx_network *start, double lam, vx_network **out, double *len)
{
  vx_network *t = NULL;
  vx_relax_stats rs = {.struct_size = sizeof(vx_relax_stats)};
  vx_status st;
  *out = NULL;
  if ((st = vx_network_clone(&t, start)) != VX_OK ||
      (st = vx_network_set_tension(t, sc->bond, lam)) != VX_OK) {
    fprintf(stderr, "fig2: %s\n", vx_last_error());
    vx_network_destroy(t);
    return -1;
  }
  st = vx_solver_relax(sc->solver, t, &rs);
  sc->relaxations++;
  if (st == VX_ERR_NOT_CONVERGED && rs.short_bond >= 0) {
    /* the held bond (or, impossibly here, another one) collapsed */
    vx_network_destroy(t);
    *len = 0;
    return 0;
  }
  if (st != VX_OK) {
    fprintf(stderr, "fig2: force balance at bond tension %.10g: %s\n", lam, vx_last_error());
    vx_network_destroy(t);
    return -1;
  }
  *len = vx_network_bond(t, sc->bond, NULL, NULL, NULL);
  *out = t;
  return 0;
}

/* Replace *net by the force-balanced state with the bond held at length L
 * (found from the bond's current tension, first step `dlam`). Returns 0 or
 * -1 (message); *lam_out is the tension found. */
static int hold_length(scene *sc, vx_network **net, double L, double dlam, double *lam_out)
{
  vx_network *start = NULL, *a_net = NULL, *b_net = NULL, *c_net = NULL;
  double a, b, fa, fb, la, lb, d, sgn;
  int k, rc = -1;
  vx_status st;
  if ((st = vx_network_clone(&start, *net)) != VX_OK ||
      (st = vx_network_set_bond_length(start, sc->bond, L)) != VX_OK) {
    fprintf(stderr, "fig2: setting the bond length to %.6g: %s\n", L, vx_last_error());
    goto out;
  }
  a = vx_network_tension(start, sc->bond);
  if (trial(sc, start, a, &a_net, &la) != 0) goto out;
  fa = la - L;
  if (fabs(fa) <= FIG2_LENGTH_TOL && a_net) {
    c_net = a_net;
    a_net = NULL;
    *lam_out = a;
    rc = 0;
    goto out;
  }
  /* Bracket: too long -> raise the tension, too short -> lower it. */
  sgn = fa > 0 ? 1.0 : -1.0;
  d = fmax(fabs(dlam), 1e-4);
  for (k = 0;; k++) {
    b = a + sgn * d;
    if (trial(sc, start, b, &b_net, &lb) != 0) goto out;
    fb = lb - L;
    if ((fb > 0) != (fa > 0) || fabs(fb) <= FIG2_LENGTH_TOL) break;
    vx_network_destroy(a_net);
    a_net = b_net;
    b_net = NULL;
    a = b;
    fa = fb;
    d *= 2;
    if (k > 40) {
      fprintf(stderr, "fig2: no bond tension holds the bond at length %.6g (last %.6g gives "
              "%.6g)\n", L, b, lb);
      goto out;
    }
  }
  /* Illinois iteration on [a, b]; b is the newest point. */
  for (k = 0; fabs(fb) > FIG2_LENGTH_TOL || !b_net; k++) {
    double c, fc, lc;
    if (k >= FIG2_MAX_TRIALS || a == b) {
      fprintf(stderr, "fig2: the bond tension holding length %.6g did not converge (%.10g: "
              "%.3g, %.10g: %.3g)\n", L, a, fa, b, fb);
      goto out;
    }
    c = (a * fb - b * fa) / (fb - fa);
    if (!(c > fmin(a, b) && c < fmax(a, b))) c = 0.5 * (a + b);
    if (trial(sc, start, c, &c_net, &lc) != 0) goto out;
    fc = lc - L;
    if ((fc > 0) != (fb > 0)) {
      vx_network_destroy(a_net);
      a_net = b_net;
      a = b;
      fa = fb;
    } else {
      vx_network_destroy(b_net);
      fa *= 0.5; /* Illinois: halve the retained end's value */
    }
    b_net = c_net;
    c_net = NULL;
    b = c;
    fb = fc;
  }
  c_net = b_net;
  b_net = NULL;
  *lam_out = b;
  rc = 0;
out:
  if (rc == 0) {
    vx_network_destroy(*net);
    *net = c_net;
  } else {
    vx_network_destroy(c_net);
  }
  vx_network_destroy(start);
  vx_network_destroy(a_net);
  vx_network_destroy(b_net);
  return rc;
}

/* The vertical bond nearest to the centre of the box (paper Fig. 2C). */
static int central_vertical_bond(const vx_network *net, size_t *bond)
{
  size_t nv = vx_network_vertex_count(net), nb = vx_network_bond_count(net), b;
  double *xy = malloc(2 * nv * sizeof *xy), lx, ly, best = INFINITY;
  if (!xy) {
    fprintf(stderr, "fig2: out of memory\n");
    return -1;
  }
  vx_network_get_positions(net, xy);
  vx_network_box(net, &lx, &ly, NULL);
  for (b = 0; b < nb; b++) {
    size_t m, n;
    int sh[2];
    double mx, my, d;
    vx_network_bond(net, b, &m, &n, sh);
    if (sh[0] || sh[1] || fabs(xy[2 * m] - xy[2 * n]) > 1e-9) continue;
    mx = 0.5 * (xy[2 * m] + xy[2 * n]) - 0.5 * lx;
    my = 0.5 * (xy[2 * m + 1] + xy[2 * n + 1]) - 0.5 * ly;
    d = mx * mx + my * my;
    if (d < best) {
      best = d;
      *bond = b;
    }
  }
  free(xy);
  if (!isfinite(best)) {
    fprintf(stderr, "fig2: no vertical bond found\n");
    return -1;
  }
  return 0;
}

/* Mean area of the triangles drawn in paper Fig. 2C: dual, the triangles
 * of the bond's two vertices; subcellular, the two triangles on the bond
 * (corners: centroid, m, n). */
static double t1_triangle_area(const vx_analyser *an, long id_m, long id_n)
{
  size_t i, n = vx_analyser_triangle_count(an), cnt = 0;
  double s = 0;
  for (i = 0; i < n; i++) {
    vx_triangle tr;
    int hit;
    if (vx_analyser_triangle(an, i, &tr) != VX_OK) return NAN;
    if (vx_analyser_kind(an) == VX_TRIANGULATION_DUAL)
      hit = tr.owner == id_m || tr.owner == id_n;
    else
      hit = (tr.corner_id[1] == id_m && tr.corner_id[2] == id_n) ||
            (tr.corner_id[1] == id_n && tr.corner_id[2] == id_m);
    if (hit) {
      s += tr.area;
      cnt++;
    }
  }
  return cnt ? s / (double)cnt : NAN;
}

typedef struct {
  double step, L, len, lam, energy, force;
  vx_shear_decomposition d[2];
  double t1_area[2];
} row;

static int record(row *r, double step, double L, double lam, const vx_network *net,
                  vx_analyser *const an[2], size_t bond, long id_m, long id_n)
{
  int k;
  r->step = step;
  r->L = L;
  r->len = vx_network_bond(net, bond, NULL, NULL, NULL);
  r->lam = lam;
  r->energy = vx_network_energy(net);
  r->force = vx_network_max_force(net);
  if (!isfinite(r->force)) {
    /* L = 0: the bond's own force is undefined (docs/topology.md); report
     * the largest force on every other vertex */
    size_t nv = vx_network_vertex_count(net), v, m, n;
    double *g = malloc(2 * nv * sizeof *g);
    if (!g || vx_network_gradient(net, g) != VX_OK) {
      fprintf(stderr, "fig2: gradient: out of memory or %s\n", vx_last_error());
      free(g);
      return -1;
    }
    vx_network_bond(net, bond, &m, &n, NULL);
    r->force = 0;
    for (v = 0; v < nv; v++)
      if (v != m && v != n) r->force = fmax(r->force, hypot(g[2 * v], g[2 * v + 1]));
    free(g);
  }
  for (k = 0; k < 2; k++) {
    r->d[k].struct_size = sizeof r->d[k];
    if (vx_analyser_cumulative(an[k], &r->d[k]) != VX_OK) {
      fprintf(stderr, "fig2: vx_analyser_cumulative: %s\n", vx_last_error());
      return -1;
    }
    r->t1_area[k] = t1_triangle_area(an[k], id_m, id_n);
  }
  return 0;
}

static double nrm(vx_nematic q)
{
  return hypot(q.xx, q.xy);
}

int main(int argc, char **argv)
{
  const int realizations[3] = {1, 1, 1};
  fig_args a;
  scene sc;
  vx_network *net = NULL;
  vx_analyser *an[2] = {NULL, NULL};
  vx_solver_options so;
  vx_mechanics mech;
  row *rows = NULL;
  int nrows = 0, step, k, rc = 1, r;
  size_t m, n;
  long id_m, id_n;
  double L0, lam, lam_prev, dlam = 1e-3, t_start = fig_now(), max_force = 0;
  double max_total = 0, max_sub_t1 = 0, max_res[2] = {0, 0};
  vx_status st;
  fig_tsv *t = NULL;

  r = fig_parse(&a, argc, argv, "fig2",
                "paper Fig. 2C-D: shear decomposition of a single forced T1 in a 10x10 "
                "hexagonal network (no noise, force balance after each of 50 + 50 steps), dual "
                "and subcellular triangulation. Deterministic: the same at every --scale.",
                realizations, NULL, 0);
  if (r != 0) return fig_finish(&a, r < 0);
  a.realizations = 1;
  memset(&sc, 0, sizeof sc);
  rows = calloc(2 * FIG2_STEPS + 2, sizeof *rows);
  if (!rows) {
    fprintf(stderr, "fig2: out of memory\n");
    goto out;
  }
  vx_mechanics_init(&mech);
  if ((st = vx_network_create_hexagonal(&net, 10, 10, &mech)) != VX_OK) {
    fprintf(stderr, "fig2: vx_network_create_hexagonal: %s\n", vx_last_error());
    goto out;
  }
  if (central_vertical_bond(net, &sc.bond) != 0) goto out;
  L0 = vx_network_bond(net, sc.bond, &m, &n, NULL);
  id_m = vx_network_vertex_id(net, m);
  id_n = vx_network_vertex_id(net, n);
  vx_solver_options_init(&so);
  so.stop_bond_length = FIG2_COLLAPSE_FRACTION * L0 / FIG2_STEPS;
  if ((st = vx_solver_create(&sc.solver, &so)) != VX_OK) {
    fprintf(stderr, "fig2: vx_solver_create: %s\n", vx_last_error());
    goto out;
  }
  for (k = 0; k < 2; k++) {
    st = vx_analyser_create(&an[k], k == 0 ? VX_TRIANGULATION_DUAL : VX_TRIANGULATION_SUBCELLULAR,
                            net);
    if (st != VX_OK) {
      fprintf(stderr, "fig2: vx_analyser_create: %s\n", vx_last_error());
      goto out;
    }
  }
  lam = lam_prev = vx_network_tension(net, sc.bond);
  if (record(&rows[nrows++], 0, L0, lam, net, an, sc.bond, id_m, id_n) != 0) goto out;
  for (step = 1; step <= 2 * FIG2_STEPS; step++) {
    double L = step <= FIG2_STEPS ? L0 * (FIG2_STEPS - step) / FIG2_STEPS
                                  : L0 * (step - FIG2_STEPS) / FIG2_STEPS;
    if (L > 0) {
      if (hold_length(&sc, &net, L, dlam, &lam) != 0) {
        fprintf(stderr, "fig2: step %d (bond length %.6g) failed\n", step, L);
        goto out;
      }
      if (step > 1 && step != FIG2_STEPS + 1) dlam = lam - lam_prev;
      lam_prev = lam;
      max_force = fmax(max_force, vx_network_max_force(net));
    } else if ((st = vx_network_set_bond_length(net, sc.bond, 0)) != VX_OK) {
      fprintf(stderr, "fig2: shrinking the bond to zero: %s\n", vx_last_error());
      goto out;
    }
    for (k = 0; k < 2; k++)
      if ((st = vx_analyser_advance(an[k], net, step)) != VX_OK) {
        fprintf(stderr, "fig2: vx_analyser_advance at step %d: %s\n", step, vx_last_error());
        goto out;
      }
    if (record(&rows[nrows++], step, L, lam, net, an, sc.bond, id_m, id_n) != 0) goto out;
    if (step == FIG2_STEPS) {
      /* the swap at t_k, zero length: the topology changes at fixed positions */
      if ((st = vx_network_t1(net, sc.bond, 1, 0, step)) != VX_OK) {
        fprintf(stderr, "fig2: vx_network_t1: %s\n", vx_last_error());
        goto out;
      }
      for (k = 0; k < 2; k++)
        if ((st = vx_analyser_rearrange(an[k], net, VX_REARRANGEMENT_T1)) != VX_OK) {
          fprintf(stderr, "fig2: vx_analyser_rearrange: %s\n", vx_last_error());
          goto out;
        }
      if (record(&rows[nrows++], step, 0, lam, net, an, sc.bond, id_m, id_n) != 0) goto out;
    }
  }

  /* The checks of paper App. B. */
  for (r = 0; r < nrows; r++) {
    for (k = 0; k < 2; k++) {
      max_total = fmax(max_total, nrm(rows[r].d[k].total));
      max_res[k] = fmax(max_res[k], nrm(rows[r].d[k].residual));
    }
    max_sub_t1 = fmax(max_sub_t1, nrm(rows[r].d[1].t1));
  }
  if (fig_is_root(&a)) {
    /* (every MPI rank runs the same deterministic scene; the root writes) */
    const row *before = &rows[FIG2_STEPS], *after = &rows[FIG2_STEPS + 1], *end = &rows[nrows - 1];
    vx_nematic jump = {after->d[0].t1.xx - before->d[0].t1.xx,
                       after->d[0].t1.xy - before->d[0].t1.xy};
    vx_nematic rd = {end->d[0].t1.xx + end->d[0].correlation.xx,
                     end->d[0].t1.xy + end->d[0].correlation.xy};
    vx_nematic rs = {end->d[1].t1.xx + end->d[1].correlation.xx,
                     end->d[1].t1.xy + end->d[1].correlation.xy};
    t = fig_tsv_open(&a, "fig2.tsv", "paper Fig. 2C-D: shear decomposition of a forced T1, dual "
                     "and subcellular triangulation");
    if (!t) goto out;
    fig_tsv_param(t, "scene", "10 x 10 regular hexagons, Table I (K = %g, A0 = %g, Gamma = %g, "
                  "Lambda0 = %g), no noise; deterministic, the same at every scale", mech.K,
                  mech.A0, mech.Gamma, mech.Lambda0);
    fig_tsv_param(t, "protocol", "bond %zu (vertical, nearest the box centre, L0 = %.10g) shrunk "
                  "to 0 in %d steps with force balance after each (bond tension = Lagrange "
                  "multiplier, |l - L| <= %g), T1 swap at t_k = %d (two rows: before, after), new "
                  "bond grown to L0 in %d steps; time in steps", sc.bond, L0, FIG2_STEPS,
                  FIG2_LENGTH_TOL, FIG2_STEPS, FIG2_STEPS);
    fig_tsv_param(t, "columns", "max_force: largest |dW/dR| of the state (at L = 0, where the bond's force is undefined, over the other vertices); per triangulation X = dual, sub: Q (mean elongation), total "
                  "(V~, cumulative), shape (DQ/Dt, cumulative), T1, corr (D), residual, "
                  "area (mean triangle area of the box), area_T1 (mean area of the triangles of "
                  "paper Fig. 2C: dual, of the bond's two vertices; sub, on the bond)");
    fig_tsv_param(t, "check", "max |total| over all rows and both triangulations = %.3e "
                  "(fixed box: 0 up to round-off)", max_total);
    fig_tsv_param(t, "check", "max |T1_sub| = %.3e (subcellular T1 term: 0)", max_sub_t1);
    fig_tsv_param(t, "check", "dual T1 jump at t_k = (%.6e, %.6e), |T1_dual| before t_k = %.3e",
                  jump.xx, jump.xy, nrm(before->d[0].t1));
    fig_tsv_param(t, "check", "at T: T1 + corr dual = (%.6e, %.6e), subcellular = (%.6e, %.6e); "
                  "corr sub = (%.6e, %.6e)", rd.xx, rd.xy, rs.xx, rs.xy,
                  end->d[1].correlation.xx, end->d[1].correlation.xy);
    fig_tsv_param(t, "check", "max |residual| dual %.3e, sub %.3e; max force of the balanced "
                  "states %.3e; %d relaxations", max_res[0], max_res[1], max_force,
                  sc.relaxations);
    fig_tsv_columns(t, "t[step]", "L[sqrt(A0)]", "l[sqrt(A0)]", "Lambda_b[K A0^1.5]", "W[K A0^2]",
                    "max_force[K A0^1.5]",
                    "Q_dual_xx[1]", "Q_dual_xy[1]", "total_dual_xx[1]", "total_dual_xy[1]",
                    "shape_dual_xx[1]", "shape_dual_xy[1]", "T1_dual_xx[1]", "T1_dual_xy[1]",
                    "corr_dual_xx[1]", "corr_dual_xy[1]", "residual_dual_xx[1]",
                    "residual_dual_xy[1]", "area_dual[A0]", "area_T1_dual[A0]",
                    "Q_sub_xx[1]", "Q_sub_xy[1]", "total_sub_xx[1]", "total_sub_xy[1]",
                    "shape_sub_xx[1]", "shape_sub_xy[1]", "T1_sub_xx[1]", "T1_sub_xy[1]",
                    "corr_sub_xx[1]", "corr_sub_xy[1]", "residual_sub_xx[1]",
                    "residual_sub_xy[1]", "area_sub[A0]", "area_T1_sub[A0]", NULL);
    for (r = 0; r < nrows; r++) {
      FILE *f = fig_tsv_file(t);
      const row *w = &rows[r];
      /* %.17g: the checks (total = 0 to round-off) need every digit */
      fprintf(f, "%g\t%.17g\t%.17g\t%.17g\t%.17g\t%.3e", w->step, w->L, w->len, w->lam, w->energy,
              w->force);
      for (k = 0; k < 2; k++) {
        const vx_shear_decomposition *d = &w->d[k];
        fprintf(f, "\t%.17g\t%.17g\t%.17g\t%.17g\t%.17g\t%.17g\t%.17g\t%.17g\t%.17g\t%.17g\t%.17g"
                   "\t%.17g\t%.17g\t%.17g",
                d->mean_elongation.xx, d->mean_elongation.xy, d->total.xx, d->total.xy,
                d->elongation.xx, d->elongation.xy, d->t1.xx, d->t1.xy, d->correlation.xx,
                d->correlation.xy, d->residual.xx, d->residual.xy, d->mean_area, w->t1_area[k]);
      }
      fputc('\n', fig_tsv_file(t));
    }
    if (fig_tsv_close(t) != 0) goto out;
    printf("fig2: forced T1 of bond %zu (L0 = %.6f) in 10x10, %d + %d steps, %d relaxations, "
           "%.2f s\n", sc.bond, L0, FIG2_STEPS, FIG2_STEPS, sc.relaxations, fig_now() - t_start);
    printf("  max |total shear| (both triangulations, all states): %.3e\n", max_total);
    printf("  max |subcellular T1 term|: %.3e\n", max_sub_t1);
    printf("  dual T1 jump at t_k: (%.6e, %.6e) (|T1| before t_k: %.1e)\n", jump.xx, jump.xy,
           nrm(before->d[0].t1));
    printf("  at T: dual T1 %.6e + corr %.6e = %.6e; subcellular T1 %.1e + corr %.6e = %.6e "
           "(xx)\n", end->d[0].t1.xx, end->d[0].correlation.xx, rd.xx, end->d[1].t1.xx,
           end->d[1].correlation.xx, rs.xx);
    printf("  at T: shape (DQ/Dt) dual %.6e, subcellular %.6e (xx); max |residual| %.1e / %.1e\n",
           end->d[0].elongation.xx, end->d[1].elongation.xx, max_res[0], max_res[1]);
    printf("  wrote %s/fig2.tsv\n", a.out);
  }
  if (fig_plot(&a, "fig2") != 0) goto out;
  rc = 0;
out:
  for (k = 0; k < 2; k++) vx_analyser_destroy(an[k]);
  vx_solver_destroy(sc.solver);
  vx_network_destroy(net);
  free(rows);
  return fig_finish(&a, rc);
}
