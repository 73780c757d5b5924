/* pureshear.c: the pure-shear realization of fig3, fig4 and fig6 (see
 * pureshear.h). */
#include "pureshear.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void pureshear_defaults(pureshear_params *p, fig_scale scale, double rate)
{
  p->noise = 0.5;
  p->dt = 0.01;
  p->shear_time = 6.0;
  p->rate = rate;
  p->sample_dt = 0.1;
  switch (scale) {
  case FIG_SMOKE:
    p->nx = 4;
    p->ny = 8;
    p->prepare = 1.0;
    p->shear_time = 1.0;
    p->relax_time = 0.5;
    break;
  case FIG_QUICK:
    p->nx = 6;
    p->ny = 24;
    p->prepare = 30.0;
    p->relax_time = 6.0;
    break;
  case FIG_PAPER:
  default:
    p->nx = 10;
    p->ny = 40;
    p->prepare = 50.0;
    p->relax_time = 6.0;
    break;
  }
}

int pureshear_samples(const pureshear_params *p)
{
  return 1 + (int)floor((p->shear_time + p->relax_time) / p->sample_dt + 0.5);
}

int pureshear_result_size(const pureshear_params *p)
{
  return pureshear_samples(p) * PS_NFIELD;
}

int pureshear_tag(const pureshear_params *p, fig_scale scale, char *buf, size_t size)
{
  int n = snprintf(buf, size, "pureshear-%s-n%dx%d-nz%g-dt%g-p%g-s%g-r%g-g%g-v%g",
                   fig_scale_name(scale), p->nx, p->ny, p->noise, p->dt, p->prepare,
                   p->shear_time, p->relax_time, p->sample_dt, p->rate);
  return (n < 0 || (size_t)n >= size) ? -1 : 0;
}

void pureshear_describe(fig_tsv *t, const char *prefix, const pureshear_params *p)
{
  fig_tsv_param(t, "network", "%s%d x %d hexagonal cells (nx along x, ny rows along y), %d vertices",
                prefix, p->nx, p->ny, 2 * p->nx * p->ny);
  fig_tsv_param(t, "noise", "%sDeltaLambda/Lambda0 = %g, dt = %g tau, paper Table I otherwise",
                prefix, p->noise, p->dt);
  fig_tsv_param(t, "protocol",
                "%sprepare %g tau fixed box; pure shear V~xx = %g for %g tau from t = 0; fixed box "
                "until t = %g; samples every %g tau",
                prefix, p->prepare, p->rate, p->shear_time, p->shear_time + p->relax_time,
                p->sample_dt);
}

void pureshear_mean_se(const pureshear_params *p, const double *results, int n, int k, int f,
                       double *mean, double *se)
{
  int size = pureshear_result_size(p);
  fig_mean_se(results + (size_t)k * PS_NFIELD + f, n, size, mean, se);
}

/* ------------------------------------------------------------------ */

typedef struct {
  const pureshear_params *p;
} run_ctx;

static int fail(const fig_task *task, const char *what)
{
  fprintf(stderr, "pureshear realization %d (seed %lu): %s: %s\n", task->index, task->seed, what,
          vx_last_error());
  return 1;
}

static void put_nematic(double *row, int off, vx_nematic v)
{
  row[off] = v.xx;
  row[off + 1] = v.xy;
}

static int record(fig_task *task, vx_protocol *pr, vx_analyser *an[2], double t0, size_t t1_0,
                  int k)
{
  double *row = task->result + (size_t)k * PS_NFIELD;
  vx_observables obs = {.struct_size = sizeof(vx_observables)};
  int j;
  if (vx_protocol_observables(pr, &obs) != VX_OK) return fail(task, "vx_protocol_observables");
  row[PS_T] = obs.time - t0;
  for (j = 0; j < 2; j++) {
    vx_shear_decomposition d = {.struct_size = sizeof(vx_shear_decomposition)};
    int base = j == 0 ? PS_DUAL : PS_SUB;
    if (vx_analyser_cumulative(an[j], &d) != VX_OK) return fail(task, "vx_analyser_cumulative");
    put_nematic(row, base + PS_TOTAL, d.total);
    put_nematic(row, base + PS_ELONG, d.elongation);
    put_nematic(row, base + PS_T1, d.t1);
    put_nematic(row, base + PS_CORR, d.correlation);
    put_nematic(row, base + PS_EXTR, d.extrusion);
    put_nematic(row, base + PS_DIV, d.division);
    put_nematic(row, base + PS_RESID, d.residual);
    put_nematic(row, base + PS_Q, d.mean_elongation);
  }
  row[PS_STRESS_XX] = obs.shear_stress.xx;
  row[PS_STRESS_XY] = obs.shear_stress.xy;
  row[PS_T1_COUNT] = (double)(obs.counts.t1 - t1_0);
  return 0;
}

static int realization(fig_task *task, const fig_args *a, void *vctx)
{
  const pureshear_params *p = ((const run_ctx *)vctx)->p;
  vx_network *net = NULL;
  vx_protocol *pr = NULL;
  vx_analyser *an[2] = {NULL, NULL};
  vx_protocol_options o;
  vx_topology_options topo;
  vx_mechanics mech;
  vx_observables obs = {.struct_size = sizeof(vx_observables)};
  double total = p->prepare + p->shear_time + p->relax_time, t0;
  int ns = pureshear_samples(p), k, rc = 1, loaded = 0;
  (void)a;

  /* Resume from the prepared state if an earlier run saved it. */
  if (task->checkpoint) {
    FILE *f = fopen(task->checkpoint, "rb");
    if (f) {
      fclose(f);
      if (vx_protocol_load(&pr, &net, task->checkpoint) == VX_OK)
        loaded = 1;
      else
        fprintf(stderr, "pureshear realization %d: ignoring unreadable checkpoint %s: %s\n",
                task->index, task->checkpoint, vx_last_error());
    }
  }
  if (!loaded) {
    vx_mechanics_init(&mech);
    if (vx_network_create_hexagonal(&net, p->nx, p->ny, &mech) != VX_OK) {
      rc = fail(task, "vx_network_create_hexagonal");
      goto done;
    }
    vx_protocol_options_init(&o);
    o.dt = p->dt;
    o.delta_lambda = p->noise * mech.Lambda0;
    vx_topology_options_init(&topo);
    topo.lambda0 = mech.Lambda0;
    topo.delta_lambda = o.delta_lambda;
    o.topo = &topo;
    o.seed = task->seed + 1000003UL * (unsigned long)lround(1e4 * fabs(p->rate));
    if (vx_protocol_create(&pr, net, &o) != VX_OK) {
      rc = fail(task, "vx_protocol_create");
      goto done;
    }
    if (vx_protocol_set_box(pr, VX_BOX_FIXED, 0.0) != VX_OK) {
      rc = fail(task, "vx_protocol_set_box");
      goto done;
    }
    /* Preparation in whole tau so that progress is reported. */
    while (vx_protocol_time(pr) < p->prepare - 0.5 * p->dt) {
      double chunk = p->prepare - vx_protocol_time(pr);
      if (chunk > 1.0) chunk = 1.0;
      if (vx_protocol_advance(pr, chunk) != VX_OK) {
        rc = fail(task, "preparation: vx_protocol_advance");
        goto done;
      }
      fig_task_progress(task, vx_protocol_time(pr), total);
    }
    if (task->checkpoint && vx_protocol_save(pr, task->checkpoint) != VX_OK)
      fprintf(stderr, "pureshear realization %d: checkpoint not written (continuing): %s\n",
              task->index, vx_last_error());
  }

  t0 = vx_protocol_time(pr);
  if (vx_protocol_observables(pr, &obs) != VX_OK) {
    rc = fail(task, "vx_protocol_observables");
    goto done;
  }
  if (vx_analyser_create(&an[0], VX_TRIANGULATION_DUAL, net) != VX_OK ||
      vx_analyser_create(&an[1], VX_TRIANGULATION_SUBCELLULAR, net) != VX_OK) {
    rc = fail(task, "vx_analyser_create");
    goto done;
  }
  if (vx_protocol_attach(pr, an[0]) != VX_OK || vx_protocol_attach(pr, an[1]) != VX_OK) {
    rc = fail(task, "vx_protocol_attach");
    goto done;
  }
  if (record(task, pr, an, t0, obs.counts.t1, 0)) goto done;
  for (k = 1; k < ns; k++) {
    /* Sample k ends at k sample_dt after the onset; the box shears while
     * the step starts before shear_time (the grid is aligned with it). */
    double tk = (double)k * p->sample_dt, now = vx_protocol_time(pr) - t0;
    vx_box_mode mode = now < p->shear_time - 0.5 * p->dt ? VX_BOX_PURE_SHEAR : VX_BOX_FIXED;
    double until_switch = p->shear_time - now;
    double chunk = tk - now;
    if (mode == VX_BOX_PURE_SHEAR && chunk > until_switch) chunk = until_switch;
    if (vx_protocol_set_box(pr, mode, mode == VX_BOX_PURE_SHEAR ? p->rate : 0.0) != VX_OK) {
      rc = fail(task, "vx_protocol_set_box");
      goto done;
    }
    if (vx_protocol_advance(pr, chunk) != VX_OK) {
      rc = fail(task, "vx_protocol_advance");
      goto done;
    }
    if (mode == VX_BOX_PURE_SHEAR && vx_protocol_time(pr) - t0 < tk - 0.5 * p->dt) {
      /* the shear ended inside this sample interval: finish it fixed */
      if (vx_protocol_set_box(pr, VX_BOX_FIXED, 0.0) != VX_OK ||
          vx_protocol_advance(pr, tk - (vx_protocol_time(pr) - t0)) != VX_OK) {
        rc = fail(task, "vx_protocol_advance");
        goto done;
      }
    }
    if (record(task, pr, an, t0, obs.counts.t1, k)) goto done;
    fig_task_progress(task, p->prepare + tk, total);
  }
  rc = 0;
done:
  vx_protocol_destroy(pr);
  vx_analyser_destroy(an[0]);
  vx_analyser_destroy(an[1]);
  vx_network_destroy(net);
  return rc;
}

int pureshear_run(const fig_args *a, const pureshear_params *p, int n, double *results)
{
  char tag[256];
  run_ctx ctx;
  if (pureshear_tag(p, a->scale, tag, sizeof tag)) {
    fprintf(stderr, "%s: sweep tag too long\n", a->name);
    return -1;
  }
  ctx.p = p;
  return fig_run_ensemble(a, tag, n, pureshear_result_size(p), realization, &ctx, results) ? -1
                                                                                             : 0;
}

/* ------------------------------------------------- continuum fits --- */

double pureshear_param_value(const vx_continuum_model *m, vx_continuum_param prm)
{
  switch (prm) {
  case VX_PARAM_MU_S: return m->mu_s;
  case VX_PARAM_K1: return m->k1;
  case VX_PARAM_K3: return m->k3;
  default: return NAN;
  }
}

/* Arrays of one set's series. */
typedef struct {
  double *t, *q, *q_se, *s, *s_se;
  vx_continuum_series series;
} series_buf;

/* Mean over the realizations of `set` except `skip` of field f at sample k. */
static double mean_skip(const pureshear_set *set, int skip, int k, int f)
{
  int size = pureshear_result_size(set->p), i, c = 0;
  double s = 0;
  for (i = 0; i < set->n; i++) {
    double v;
    if (i == skip) continue;
    v = set->results[(size_t)i * size + (size_t)k * PS_NFIELD + f];
    if (isnan(v)) continue;
    s += v;
    c++;
  }
  return c ? s / c : NAN;
}

static void series_free(series_buf *b)
{
  free(b->t);
  b->t = NULL;
}

static int series_fill(series_buf *b, const pureshear_set *set, int skip)
{
  const pureshear_params *p = set->p;
  int ns = pureshear_samples(p), m = ns - 1, k, weights = set->n >= 3 && !set->unit_weights;
  double se, mean;
  if (set->t_end > 0) /* samples k = 1 .. m at t = k sample_dt <= t_end */
    while (m > 1 && (double)m * p->sample_dt > set->t_end + 1e-9) m--;
  b->t = malloc((size_t)5 * (size_t)m * sizeof *b->t);
  if (!b->t) return -1;
  b->q = b->t + m;
  b->q_se = b->q + m;
  b->s = b->q_se + m;
  b->s_se = b->s + m;
  for (k = 1; k <= m; k++) {
    b->t[k - 1] = (double)k * p->sample_dt;
    b->q[k - 1] = mean_skip(set, skip, k, PS_FIT_Q);
    b->s[k - 1] = mean_skip(set, skip, k, PS_STRESS_XX);
    pureshear_mean_se(p, set->results, set->n, k, PS_FIT_Q, &mean, &se);
    b->q_se[k - 1] = se;
    if (!(se > 0)) weights = 0;
    pureshear_mean_se(p, set->results, set->n, k, PS_STRESS_XX, &mean, &se);
    b->s_se[k - 1] = se;
    if (!(se > 0)) weights = 0;
  }
  vx_continuum_series_init(&b->series);
  vx_continuum_schedule_init(&b->series.schedule, VX_BOX_PURE_SHEAR, p->rate, 0.0, p->shear_time);
  b->series.q0.xx = mean_skip(set, skip, 0, PS_FIT_Q);
  b->series.q0.xy = mean_skip(set, skip, 0, PS_FIT_Q + 1);
  b->series.t0 = 0.0;
  b->series.count = (size_t)m;
  b->series.t = b->t;
  b->series.q_xx = b->q;
  b->series.stress_xx = set->q_only ? NULL : b->s;
  b->series.q_xx_sigma = weights ? b->q_se : NULL;
  b->series.stress_xx_sigma = weights && !set->q_only ? b->s_se : NULL;
  return 0;
}

vx_status pureshear_fit(vx_continuum_model *model, vx_continuum_fit_result *fit,
                        unsigned long free_params, const pureshear_set *sets, int n_sets,
                        int skip_set, int skip)
{
  series_buf buf[8];
  const vx_continuum_series *ptr[8];
  vx_continuum_fit_options fo;
  vx_status st = VX_OK;
  int g, ok = 1;
  if (n_sets < 1 || n_sets > 8) return VX_ERR_INVALID_ARG;
  memset(buf, 0, sizeof buf);
  for (g = 0; g < n_sets && ok; g++) {
    if (series_fill(&buf[g], &sets[g], g == skip_set ? skip : -1) != 0) ok = 0;
    ptr[g] = &buf[g].series;
  }
  if (!ok) st = VX_ERR_NOMEM;
  else {
    vx_continuum_fit_options_init(&fo);
    fo.free_params = free_params;
    st = vx_continuum_fit_series(fit, model, ptr, (size_t)n_sets, &fo);
  }
  for (g = 0; g < n_sets; g++) series_free(&buf[g]);
  return st;
}

int pureshear_jackknife(const vx_continuum_model *best, const vx_continuum_fit_result *fit,
                        unsigned long free_params, const pureshear_set *sets, int n_sets,
                        double se[VX_FIT_MAX_PARAMS])
{
  size_t j, np = fit->n_params;
  double var[VX_FIT_MAX_PARAMS] = {0};
  int g, i, bad = 0;
  for (j = 0; j < VX_FIT_MAX_PARAMS; j++) se[j] = NAN;
  for (g = 0; g < n_sets; g++)
    if (sets[g].n < 3) return -1;
  for (g = 0; g < n_sets && !bad; g++) {
    int n = sets[g].n;
    double *theta = malloc((size_t)n * np * sizeof *theta), mean[VX_FIT_MAX_PARAMS] = {0};
    if (!theta) return -1;
    for (i = 0; i < n && !bad; i++) {
      vx_continuum_model m = *best;
      vx_continuum_fit_result r;
      if (pureshear_fit(&m, &r, free_params, sets, n_sets, g, i) != VX_OK) {
        fprintf(stderr, "jackknife refit without realization %d of set %d failed: %s\n", i, g,
                vx_last_error());
        bad = 1;
        break;
      }
      for (j = 0; j < np; j++) theta[(size_t)i * np + j] = pureshear_param_value(&m, fit->param[j]);
    }
    if (!bad) {
      for (j = 0; j < np; j++) {
        for (i = 0; i < n; i++) mean[j] += theta[(size_t)i * np + j] / n;
        for (i = 0; i < n; i++) {
          double d = theta[(size_t)i * np + j] - mean[j];
          var[j] += (double)(n - 1) / n * d * d;
        }
      }
    }
    free(theta);
  }
  if (bad) return -1;
  for (j = 0; j < np; j++) se[j] = sqrt(var[j]);
  return 0;
}

vx_status pureshear_model_q(const pureshear_set *set, const vx_continuum_model *model,
                            double *q_xx)
{
  const pureshear_params *p = set->p;
  int ns = pureshear_samples(p), k;
  double *t = malloc((size_t)ns * sizeof *t);
  vx_nematic *q = malloc((size_t)ns * sizeof *q), q0;
  vx_continuum_schedule sch;
  vx_status st;
  if (!t || !q) {
    free(t);
    free(q);
    return VX_ERR_NOMEM;
  }
  for (k = 0; k < ns; k++) t[k] = (double)k * p->sample_dt;
  q0.xx = mean_skip(set, -1, 0, PS_FIT_Q);
  q0.xy = mean_skip(set, -1, 0, PS_FIT_Q + 1);
  vx_continuum_schedule_init(&sch, VX_BOX_PURE_SHEAR, p->rate, 0.0, p->shear_time);
  st = vx_continuum_integrate(q, model, &sch, q0, 0.0, t, (size_t)ns, NULL);
  if (st == VX_OK)
    for (k = 0; k < ns; k++) q_xx[k] = q[k].xx;
  free(t);
  free(q);
  return st;
}

int pureshear_write_model(const fig_args *a, const char *file, const char *description,
                          const pureshear_set *set, const vx_continuum_model *model)
{
  const pureshear_params *p = set->p;
  int ns = pureshear_samples(p), k, size = pureshear_result_size(p), i;
  double *q = malloc((size_t)ns * sizeof *q), *v = malloc((size_t)(set->n + 1) * sizeof *v);
  fig_tsv *t;
  int rc = -1;
  if (!q || !v) {
    fprintf(stderr, "%s: error: out of memory\n", a->name);
    goto done;
  }
  if (pureshear_model_q(set, model, q) != VX_OK) {
    fprintf(stderr, "%s: error: integrating the continuum model: %s\n", a->name, vx_last_error());
    goto done;
  }
  t = fig_tsv_open(a, file, description);
  if (!t) goto done;
  pureshear_describe(t, "", p);
  fig_tsv_param(t, "model", "%s: mu_s = %.6g K A0, k1 = %.6g /tau, k3 = %.6g /tau (App. D form, r = (k1 + 2 k3 |q|^2) q)",
                model->kind == VX_MODEL_LINEAR ? "linear" : "nonlinear", model->mu_s, model->k1,
                model->kind == VX_MODEL_LINEAR ? 0.0 : model->k3);
  fig_tsv_param(t, "data", "Q = dual-triangulation mean elongation; rearr = T + D (dual); "
                           "model_rearr = int r dt = V~ - (q - q0)");
  fig_tsv_columns(t, "t[tau]", "Q_xx[1]", "Q_xx_se[1]", "stress_xx[K A0]", "stress_xx_se[K A0]",
                  "rearr_xx[1]", "rearr_xx_se[1]", "model_q_xx[1]", "model_stress_xx[K A0]",
                  "model_rearr_xx[1]", NULL);
  for (k = 0; k < ns; k++) {
    double tk = (double)k * p->sample_dt, m1, s1, m2, s2, m3, s3;
    double imposed = p->rate * (tk < p->shear_time ? tk : p->shear_time);
    pureshear_mean_se(p, set->results, set->n, k, PS_FIT_Q, &m1, &s1);
    pureshear_mean_se(p, set->results, set->n, k, PS_STRESS_XX, &m2, &s2);
    for (i = 0; i < set->n; i++) {
      const double *r = set->results + (size_t)i * size + (size_t)k * PS_NFIELD;
      v[i] = r[PS_DUAL + PS_T1] + r[PS_DUAL + PS_CORR];
    }
    fig_mean_se(v, set->n, 1, &m3, &s3);
    fprintf(fig_tsv_file(t), "%.4f\t%.10g\t%.10g\t%.10g\t%.10g\t%.10g\t%.10g\t%.10g\t%.10g\t%.10g\n",
            tk, m1, s1, m2, s2, m3, s3, q[k], model->mu_s * q[k], imposed - (q[k] - q[0]));
  }
  rc = fig_tsv_close(t);
done:
  free(q);
  free(v);
  return rc;
}

void pureshear_row(fig_tsv *t, const char *name, double value, double se, double paper,
                   const char *note)
{
  if (note) fig_tsv_param(t, name, "%s", note);
  if (isfinite(value)) {
    fig_fit_row(t, name, value, se, paper, NAN);
  } else {
    fig_tsv_param(t, name, "not available at this scale (the run is too short or has too few "
                           "realizations)");
    printf("  %s: not available at this scale\n", name);
  }
}

int pureshear_run_rates(const fig_args *a, const double *rates, int n_rates,
                        pureshear_params *p, double **res, pureshear_set *set)
{
  int g;
  for (g = 0; g < n_rates; g++) {
    pureshear_defaults(&p[g], a->scale, rates[g]);
    res[g] = malloc((size_t)a->realizations * (size_t)pureshear_result_size(&p[g]) *
                    sizeof *res[g]);
    if (!res[g]) {
      fprintf(stderr, "%s: error: out of memory\n", a->name);
      return 1;
    }
    if (pureshear_run(a, &p[g], a->realizations, res[g]) != 0) return 1;
    set[g].p = &p[g];
    set[g].results = res[g];
    set[g].n = a->realizations;
    set[g].unit_weights = 0;
    set[g].q_only = 0;
    set[g].t_end = 0.0;
  }
  return 0;
}

int pureshear_finish(const fig_args *a, fig_tsv *t, const pureshear_set *set,
                     const vx_continuum_model *model, const char *const desc[2], double t_start)
{
  static const char *const rate[2] = {"0.05", "0.2"};
  char file[128];
  int g;
  if (t && fig_tsv_close(t) != 0) return -1;
  for (g = 0; g < 2; g++) {
    snprintf(file, sizeof file, "%s_v%s.tsv", a->name, rate[g]);
    if (pureshear_write_model(a, file, desc[g], &set[g], model) != 0) return -1;
  }
  printf("%s: %.1f s\n", a->name, fig_now() - t_start);
  return fig_plot(a, a->name);
}

int pureshear_start(const fig_args *a, const double rates[2], pureshear_params p[2],
                    double *res[2], pureshear_set set[2], double t_start)
{
  if (pureshear_run_rates(a, rates, 2, p, res, set) != 0) return -1;
  if (!fig_is_root(a)) return 0;
  printf("%s: %d realizations per rate of %dx%d, %s scale (simulation %.1f s)\n", a->name,
         a->realizations, p[0].nx, p[0].ny, fig_scale_name(a->scale), fig_now() - t_start);
  return 1;
}

void pureshear_fit_rows(fig_tsv *t, const vx_continuum_model *model,
                        const vx_continuum_fit_result *fit, const double *se,
                        const pureshear_paper *paper, size_t n_paper)
{
  size_t j, k;
  for (j = 0; j < fit->n_params; j++) {
    vx_continuum_param prm = fit->param[j];
    double pv = NAN;
    char name[64];
    for (k = 0; k < n_paper; k++)
      if (paper[k].param == prm) pv = paper[k].value;
    pureshear_row(t, vx_continuum_param_name(prm), pureshear_param_value(model, prm), se[j], pv,
                  NULL);
    snprintf(name, sizeof name, "%s_lsq_se", vx_continuum_param_name(prm));
    pureshear_row(t, name, fit->std_error[j], NAN, NAN, NULL);
  }
}

void pureshear_lsq_rows(fig_tsv *t, const vx_continuum_model *model,
                        const vx_continuum_fit_result *fit, const char *suffix)
{
  size_t j;
  for (j = 0; j < fit->n_params; j++) {
    char name[64];
    snprintf(name, sizeof name, "%s%s", vx_continuum_param_name(fit->param[j]), suffix);
    pureshear_row(t, name, pureshear_param_value(model, fit->param[j]), fit->std_error[j], NAN,
                  NULL);
  }
}

void pureshear_release(double **res, int n_rates)
{
  int g;
  for (g = 0; g < n_rates; g++) free(res[g]);
}
