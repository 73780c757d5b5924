/* T1 rate against the T1 threshold (issue 3, acceptance 6).
 *
 * A network with fluctuating line tensions (exact Ornstein-Uhlenbeck
 * update, docs/physics.md section 5.1, DeltaLambda/Lambda0 = 0.5 by default) is
 * run in a fixed box with T1s, extrusions and divisions, once for each T1
 * threshold l_T1 (l_new = 2 l_T1). After a warm-up the full T1 transitions
 * (VX_EVENT_T1 in the event log) are counted; the rate per cell and unit
 * time is printed with its standard error from block averages (at least
 * the Poisson error of the count), with the
 * reverted T1s (merges split back the old way), the merges and the
 * extrusions. Each threshold runs with its own seed (seed + i), so the
 * runs are independent; the rates are compared with their error-weighted
 * mean (z per threshold, chi^2 and its p-value): "insensitive within the
 * statistical error" means chi^2/dof ~ 1.
 *
 *   t1_thresholds [--scale quick|long] [--seed N] [--ratio R] [--size N]
 *                 [--warmup T] [--measure T]
 *
 * quick (default): 12x12 cells, 20 tau warm-up, 100 tau measured, about
 * 3 minutes of CPU (measured); long: 20x20 cells, 50 tau warm-up, 200 tau,
 * about 2 hours on one core (estimated from the first threshold).
 * Output: TSV on stdout (a '#' header with the parameters), progress on
 * stderr. The OU update and the relaxation loop live here because the
 * protocol module is not used: this measures the topology module alone. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "vertex.h"

/* splitmix64: a small deterministic uniform generator for the example */
typedef struct {
  unsigned long long s;
} rng64;

static double uniform01(void *ctx)
{
  rng64 *r = ctx;
  unsigned long long z = (r->s += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  z ^= z >> 31;
  return (double)(z >> 11) * (1.0 / 9007199254740992.0);
}

/* Box-Muller: the example's normal deviates, for the tension noise and the
 * tensions of new bonds (one random source, vx_random) */
static double normal01(void *ctx)
{
  double u1 = uniform01(ctx), u2 = uniform01(ctx);
  return sqrt(-2.0 * log(1.0 - u1)) * cos(6.283185307179586 * u2);
}

typedef struct {
  int n;            /* network is n x n */
  double warmup;    /* tau */
  double measure;   /* tau */
  double block;     /* tau per block of the standard error */
  double dt;        /* tau */
  double ratio;     /* DeltaLambda / Lambda0 */
  unsigned long long seed;
} run_params;

typedef struct {
  double rate, se;                        /* full T1s per cell per tau */
  double rev_rate, merge_rate, ext_rate;  /* per cell per tau */
  long failures;                          /* steps without force balance */
  double seconds;
} run_result;

/* Upper tail Q(a, x) of the regularized incomplete gamma function, for the
 * p-value of chi^2 with k dof: Q(k/2, chi^2/2) (series below a + 1,
 * continued fraction above; 1e-12 relative accuracy). */
static double gamma_q(double a, double x)
{
  double gln = lgamma(a), sum, del, ap, b, c, d, h;
  int n;
  if (x <= 0) return 1.0;
  if (x < a + 1) {
    ap = a;
    sum = del = 1.0 / a;
    for (n = 0; n < 1000 && fabs(del) > 1e-14 * fabs(sum); n++) {
      ap += 1;
      del *= x / ap;
      sum += del;
    }
    return 1.0 - sum * exp(-x + a * log(x) - gln);
  }
  b = x + 1 - a;
  c = 1e300;
  d = 1.0 / b;
  h = d;
  for (n = 1; n < 1000; n++) {
    double an = -n * (n - a);
    b += 2;
    d = an * d + b;
    if (fabs(d) < 1e-300) d = 1e-300;
    c = b + an / c;
    if (fabs(c) < 1e-300) c = 1e-300;
    d = 1.0 / d;
    del = d * c;
    h *= del;
    if (fabs(del - 1) < 1e-14) break;
  }
  return exp(-x + a * log(x) - gln) * h;
}

static int run(const run_params *rp, double l_t1, unsigned long long seed, run_result *out)
{
  const double lambda0 = VX_TABLE1_LAMBDA0, dlam = rp->ratio * lambda0, tau = VX_TABLE1_TAU;
  vx_network *net = NULL;
  vx_solver *solver = NULL;
  vx_solver_options so;
  vx_topology_options to;
  vx_event_counts cnt;
  rng64 rng = {seed};
  vx_random noise = {uniform01, normal01, &rng};
  long nsteps = (long)floor((rp->warmup + rp->measure) / rp->dt + 0.5);
  long nwarm = (long)floor(rp->warmup / rp->dt + 0.5);
  long per_block = (long)floor(rp->block / rp->dt + 0.5), k;
  long nblocks = (nsteps - nwarm) / per_block, blk = 0;
  double *block_t1 = calloc((size_t)nblocks + 1, sizeof(double));
  size_t t1_block = 0;
  vx_event_counts at_warm;
  double t_start;
  if (!block_t1) return 1;
  memset(&cnt, 0, sizeof cnt);
  memset(out, 0, sizeof *out);
  if (vx_network_create_hexagonal(&net, rp->n, rp->n, NULL) != VX_OK) goto fail;
  vx_solver_options_init(&so);
  /* stop a relaxation as soon as a collapsing bond can be merged (as the
   * protocol does) instead of following it down to round-off */
  so.stop_bond_length = l_t1;
  if (vx_solver_create(&solver, &so) != VX_OK) goto fail;
  vx_topology_options_init(&to);
  to.l_t1 = l_t1;
  to.l_new = 2.0 * l_t1;
  to.lambda0 = lambda0;
  to.delta_lambda = dlam;
  t_start = (double)clock() / CLOCKS_PER_SEC;
  at_warm = cnt;
  for (k = 0; k < nsteps; k++) {
    size_t e, ne;
    int round, changed = 1;
    vx_status st = VX_OK;
    /* the exact OU step of the tensions (paper Eq. 2) */
    if (vx_network_ou_step(net, lambda0, dlam, rp->dt, tau, &noise) != VX_OK) goto fail;
    /* force balance, topology, again until nothing changes (docs/physics.md
     * section 5 steps 3-4); a collapsing bond makes the relaxation fail
     * until the topology pass merges it */
    for (round = 0; round < 50; round++) {
      vx_status ts;
      st = vx_solver_relax(solver, net, NULL);
      if (st != VX_OK && st != VX_ERR_NOT_CONVERGED) break;
      ts = vx_topology_pass(net, &to, &noise, (k + 1) * rp->dt, NULL, NULL, &cnt, &changed);
      if (ts != VX_OK) {
        fprintf(stderr, "topology failed at step %ld: %s\n", k, vx_last_error());
        goto fail;
      }
      if (!changed && st == VX_OK) break;
    }
    if (st != VX_OK || changed) out->failures++;
    if (k == nwarm - 1) at_warm = cnt;
    if (k >= nwarm) {
      ne = vx_network_event_count(net);
      for (e = 0; e < ne; e++) {
        vx_event ev;
        vx_network_event(net, e, &ev);
        if (ev.type == VX_EVENT_T1) t1_block++;
      }
      if ((k - nwarm + 1) % per_block == 0 && blk < nblocks) {
        block_t1[blk++] = (double)t1_block;
        t1_block = 0;
      }
    }
    vx_network_clear_events(net);
    if (k % 500 == 0)
      fprintf(stderr, "\r  l_T1 %.4f: t = %.1f / %.1f tau, T1s so far %zu    ", l_t1,
              (k + 1) * rp->dt, (rp->warmup + rp->measure), cnt.t1);
  }
  fprintf(stderr, "\n");
  {
    /* rate and standard error of the mean over blocks */
    double cells = (double)vx_network_cell_count(net), T = blk * rp->block, mean = 0, var = 0;
    int j;
    for (j = 0; j < blk; j++) mean += block_t1[j];
    mean /= blk;
    for (j = 0; j < blk; j++) var += (block_t1[j] - mean) * (block_t1[j] - mean);
    var /= (blk - 1);
    out->rate = mean / (cells * rp->block);
    out->se = sqrt(var / blk) / (cells * rp->block);
    /* never below the Poisson error of the count (few blocks can show
     * almost no scatter by chance) */
    out->se = fmax(out->se, sqrt(fmax(mean * blk, 1.0)) / (cells * T));
    out->rev_rate = (double)(cnt.t1_reverted - at_warm.t1_reverted) / (cells * T);
    out->merge_rate = (double)(cnt.merges - at_warm.merges) / (cells * T);
    out->ext_rate = (double)(cnt.extrusions - at_warm.extrusions) / (cells * T);
  }
  out->seconds = (double)clock() / CLOCKS_PER_SEC - t_start;
  free(block_t1);
  vx_solver_destroy(solver);
  vx_network_destroy(net);
  return 0;
fail:
  fprintf(stderr, "failed: %s\n", vx_last_error());
  free(block_t1);
  vx_solver_destroy(solver);
  vx_network_destroy(net);
  return 1;
}

int main(int argc, char **argv)
{
  static const double thresholds[] = {0.005, 0.0075, 0.01, 0.015, 0.02};
  const int nt = (int)(sizeof thresholds / sizeof thresholds[0]);
  run_params rp = {12, 20.0, 100.0, 5.0, 0.01, 0.5, 1};
  double wsum = 0, wmean = 0, chi2 = 0;
  run_result res[5];
  int i;
  for (i = 1; i < argc; i++) {
    if (!strcmp(argv[i], "--scale") && i + 1 < argc) {
      i++;
      if (!strcmp(argv[i], "long")) {
        rp.n = 20;
        rp.warmup = 50;
        rp.measure = 200;
        rp.block = 10;
      } else if (strcmp(argv[i], "quick")) {
        fprintf(stderr, "unknown scale %s (quick, long)\n", argv[i]);
        return 2;
      }
    } else if (!strcmp(argv[i], "--seed") && i + 1 < argc) {
      rp.seed = strtoull(argv[++i], NULL, 10);
    } else if (!strcmp(argv[i], "--ratio") && i + 1 < argc) {
      rp.ratio = atof(argv[++i]);
    } else if (!strcmp(argv[i], "--size") && i + 1 < argc) {
      rp.n = atoi(argv[++i]);
    } else if (!strcmp(argv[i], "--warmup") && i + 1 < argc) {
      rp.warmup = atof(argv[++i]);
    } else if (!strcmp(argv[i], "--measure") && i + 1 < argc) {
      rp.measure = atof(argv[++i]);
    } else {
      fprintf(stderr,
              "usage: %s [--scale quick|long] [--seed N] [--ratio R] [--size N] [--warmup T] "
              "[--measure T]\n",
              argv[0]);
      return 2;
    }
  }
  if (rp.n < 2 || (rp.n & 1) || !(rp.warmup >= 0) || !(rp.measure >= 2 * rp.block)) {
    fprintf(stderr, "need an even size >= 2, warm-up >= 0 and at least two %g tau blocks\n",
            rp.block);
    return 2;
  }
  printf("# T1 rate vs T1 threshold; libvertex %s\n", vx_version());
  printf("# network %dx%d, fixed box, DeltaLambda/Lambda0 = %g, Lambda0 = %g, dt = %g tau, "
         "warm-up %g tau, measured %g tau (blocks of %g tau), seed %llu\n",
         rp.n, rp.n, rp.ratio, VX_TABLE1_LAMBDA0, rp.dt, rp.warmup, rp.measure, rp.block,
         rp.seed);
  printf("# l_new = 2 l_T1, A_min = 0.02, constant cell number; threshold i runs with seed "
         "%llu + i; rates per cell per tau; z = (rate - pooled rate) / standard error\n",
         rp.seed);
  printf("# l_T1\tl_new\tseed\tT1_rate\tT1_rate_se\tz_vs_pooled\treverted_rate\tmerge_rate\t"
         "extrusion_rate\tunbalanced_steps\tcpu_s\n");
  fflush(stdout);
  for (i = 0; i < nt; i++)
    if (run(&rp, thresholds[i], rp.seed + (unsigned long long)i, &res[i])) return 1;
  for (i = 0; i < nt; i++) {
    double w = 1.0 / (res[i].se * res[i].se);
    wsum += w;
    wmean += w * res[i].rate;
  }
  wmean /= wsum;
  for (i = 0; i < nt; i++) {
    double z = (res[i].rate - wmean) / res[i].se;
    chi2 += z * z;
    printf("%.4f\t%.4f\t%llu\t%.5f\t%.5f\t%+.2f\t%.5f\t%.5f\t%.6f\t%ld\t%.0f\n",
           thresholds[i], 2 * thresholds[i], rp.seed + (unsigned long long)i, res[i].rate,
           res[i].se, z, res[i].rev_rate, res[i].merge_rate, res[i].ext_rate, res[i].failures,
           res[i].seconds);
  }
  printf("# pooled T1 rate %.5f +- %.5f per cell per tau; chi^2 = %.2f for %d dof "
         "(p = %.2f): %s\n",
         wmean, 1.0 / sqrt(wsum), chi2, nt - 1, gamma_q(0.5 * (nt - 1), 0.5 * chi2),
         gamma_q(0.5 * (nt - 1), 0.5 * chi2) > 0.05
             ? "the rates agree within their statistical errors"
             : "the rates differ by more than their statistical errors");
  return 0;
}
