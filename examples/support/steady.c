/* steady.c: constant-rate runs to a plateau of Q and their averages
 * (steady.h). */
#include "steady.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int steady_result_size(const steady_options *o)
{
  return SS_NFIELD + 2 * o->n_series;
}

/* Angle of a nematic, (-pi/2, pi/2]. */
static double steady_angle(double xx, double xy)
{
  return 0.5 * atan2(xy, xx);
}

/* Wrap an angle difference of nematics into (-pi/2, pi/2]. */
double steady_wrap(double d)
{
  while (d > (STEADY_PI / 2)) d -= STEADY_PI;
  while (d <= -(STEADY_PI / 2)) d += STEADY_PI;
  return d;
}

/* Drift b * window of y over the samples [k0, k0 + m), STEADY_BLOCKS
 * blocks. */
static double steady_drift(const double *t, const double *y, int k0, int m, double window)
{
  double tb[STEADY_BLOCKS], yb[STEADY_BLOCKS], tm = 0, ym = 0, sxy = 0, sxx = 0;
  int b, j;
  for (b = 0; b < STEADY_BLOCKS; b++) {
    int lo = k0 + (b * m) / STEADY_BLOCKS, hi = k0 + ((b + 1) * m) / STEADY_BLOCKS;
    tb[b] = yb[b] = 0;
    for (j = lo; j < hi; j++) {
      tb[b] += t[j];
      yb[b] += y[j];
    }
    tb[b] /= (double)(hi - lo);
    yb[b] /= (double)(hi - lo);
    tm += tb[b];
    ym += yb[b];
  }
  tm /= STEADY_BLOCKS;
  ym /= STEADY_BLOCKS;
  for (b = 0; b < STEADY_BLOCKS; b++) {
    sxy += (tb[b] - tm) * (yb[b] - ym);
    sxx += (tb[b] - tm) * (tb[b] - tm);
  }
  return sxx > 0 ? sxy / sxx * window : NAN;
}

/* Mean and batch-means standard error of x[k0 .. k0+m). */
static void steady_mean_se(const double *x, int k0, int m, double *mean, double *se)
{
  double bm[STEADY_BATCHES], s = 0, ss = 0;
  int b, j;
  for (j = 0; j < m; j++) s += x[k0 + j];
  *mean = m > 0 ? s / m : NAN;
  if (m < STEADY_BATCHES) {
    *se = NAN;
    return;
  }
  s = 0;
  for (b = 0; b < STEADY_BATCHES; b++) {
    int lo = k0 + (b * m) / STEADY_BATCHES, hi = k0 + ((b + 1) * m) / STEADY_BATCHES;
    bm[b] = 0;
    for (j = lo; j < hi; j++) bm[b] += x[j];
    bm[b] /= (double)(hi - lo);
    s += bm[b];
  }
  s /= STEADY_BATCHES;
  for (b = 0; b < STEADY_BATCHES; b++) ss += (bm[b] - s) * (bm[b] - s);
  *se = sqrt(ss / (STEADY_BATCHES - 1) / STEADY_BATCHES);
}

/* Batch statistics of the norm and angle of the batch-mean tensors
 * (xx[k0..], xy[k0..]): SE of the norm and of the angle. */
static void steady_norm_se(const double *xx, const double *xy, int k0, int m,
                           double *norm_se, double *phi_se)
{
  double n[STEADY_BATCHES], p[STEADY_BATCHES], nm = 0, pm = 0, sn = 0, sp = 0, ref = 0, mx = 0,
         my = 0;
  int b, j;
  if (m < STEADY_BATCHES) {
    *norm_se = *phi_se = NAN;
    return;
  }
  for (j = 0; j < m; j++) {
    mx += xx[k0 + j];
    my += xy[k0 + j];
  }
  ref = steady_angle(mx, my);
  for (b = 0; b < STEADY_BATCHES; b++) {
    int lo = k0 + (b * m) / STEADY_BATCHES, hi = k0 + ((b + 1) * m) / STEADY_BATCHES;
    double sx = 0, sy = 0;
    for (j = lo; j < hi; j++) {
      sx += xx[j];
      sy += xy[j];
    }
    sx /= (double)(hi - lo);
    sy /= (double)(hi - lo);
    n[b] = hypot(sx, sy);
    p[b] = steady_wrap(steady_angle(sx, sy) - ref);
    nm += n[b];
    pm += p[b];
  }
  nm /= STEADY_BATCHES;
  pm /= STEADY_BATCHES;
  for (b = 0; b < STEADY_BATCHES; b++) {
    sn += (n[b] - nm) * (n[b] - nm);
    sp += (p[b] - pm) * (p[b] - pm);
  }
  *norm_se = sqrt(sn / (STEADY_BATCHES - 1) / STEADY_BATCHES);
  *phi_se = sqrt(sp / (STEADY_BATCHES - 1) / STEADY_BATCHES);
}

/* Write "\t" and v as %.8g (%.3g when `se`), or "\tNA" when v is not
 * finite (a failed run, no fit, no stable model state): data rows hold
 * finite numbers only; gnuplot skips NA (`set datafile missing "NA"`). */
void steady_put(FILE *f, double v, int se)
{
  if (isfinite(v))
    fprintf(f, se ? "\t%.3g" : "\t%.8g", v);
  else
    fputs("\tNA", f);
}

/* ------------------------------------------------ mid-shear checkpoints ---
 * With a checkpoint path C, every ckpt_every tau of shear the samples so
 * far and the plateau state go to C.steady (hex floats, atomically:
 * temporary file + rename), then the protocol to C (vx_protocol_save).
 * C.steady records the protocol time it belongs to; a restart resumes only
 * when the loaded protocol has exactly that time (a crash between the two
 * writes leaves them inconsistent: then C is either the prepared state or
 * is discarded, steady_checkpoint_state()). The resumed run is bitwise the
 * uninterrupted one (the protocol restarts bitwise, the samples are
 * exact). */

typedef struct {
  int k, kp;
  double t0, strain0, t_p, d_xx, d_xy;
  size_t t1_p;
} steady_state;

static int steady_sidecar(char *buf, size_t size, const char *ckpt)
{
  int n = snprintf(buf, size, "%s.steady", ckpt);
  return n < 0 || (size_t)n >= size ? -1 : 0;
}

/* Read C.steady: 1 if it exists, is well formed, belongs to protocol time
 * `time` and fits n_max samples (arrays filled when `arr` is non-NULL: 7
 * arrays of n_max), else 0. */
static int steady_read_sidecar(const char *ckpt, double time, int n_max, double *const *arr,
                               steady_state *st)
{
  char path[4096], line[64];
  double ft;
  int ok = 0, j, a, fn;
  unsigned long t1;
  FILE *f;
  if (!ckpt || steady_sidecar(path, sizeof path, ckpt) != 0) return 0;
  f = fopen(path, "r");
  if (!f) return 0;
  if (fscanf(f, "steady-ckpt 1 time %lf n_max %d k %d kp %d t0 %lf strain0 %lf t_p %lf "
                "d_xx %lf d_xy %lf t1_p %lu",
             &ft, &fn, &st->k, &st->kp, &st->t0, &st->strain0, &st->t_p, &st->d_xx, &st->d_xy,
             &t1) != 10)
    goto out;
  st->t1_p = (size_t)t1;
  if (ft != time || fn != n_max || st->k < 1 || st->k > n_max || st->kp >= st->k) goto out;
  for (j = 0; j < st->k; j++)
    for (a = 0; a < 7; a++) {
      double v;
      if (fscanf(f, "%lf", &v) != 1) goto out;
      if (arr) arr[a][j] = v;
    }
  if (fscanf(f, "%63s", line) != 1 || strcmp(line, "end") != 0) goto out;
  ok = 1;
out:
  fclose(f);
  return ok;
}

/* Write C.steady for the first st->k samples; 0 or -1 (message). */
static int steady_write_sidecar(const char *ckpt, double time, int n_max,
                                double *const *arr, const steady_state *st,
                                const char *who)
{
  char path[4096], tmp[4200];
  int j, a;
  FILE *f;
  if (steady_sidecar(path, sizeof path, ckpt) != 0) return -1;
  snprintf(tmp, sizeof tmp, "%s.tmp", path);
  f = fopen(tmp, "w");
  if (!f) {
    fprintf(stderr, "%s: cannot write %s: %s\n", who, tmp, strerror(errno));
    return -1;
  }
  fprintf(f, "steady-ckpt 1 time %a n_max %d k %d kp %d t0 %a strain0 %a t_p %a d_xx %a d_xy %a "
             "t1_p %lu\n",
          time, n_max, st->k, st->kp, st->t0, st->strain0, st->t_p, st->d_xx, st->d_xy,
          (unsigned long)st->t1_p);
  for (j = 0; j < st->k; j++)
    for (a = 0; a < 7; a++) fprintf(f, "%a%c", arr[a][j], a == 6 ? '\n' : ' ');
  fprintf(f, "end\n");
  return fig_commit_file(f, tmp, path, who);
}

/* Remove C.steady (after the run, or when it is stale). */
static void steady_remove_sidecar(const char *ckpt)
{
  char path[4096];
  if (ckpt && steady_sidecar(path, sizeof path, ckpt) == 0) remove(path);
}

/* What a protocol loaded from checkpoint C holds: 2 a mid-shear state
 * (C.steady matches its time), 1 the prepared state (time = t_prepare;
 * a stale C.steady is removed), 0 neither (discard it and start over). */
static int steady_checkpoint_state(const char *ckpt, double time, double t_prepare,
                                   double dt, int n_max)
{
  steady_state st;
  if (steady_read_sidecar(ckpt, time, n_max, NULL, &st)) return 2;
  steady_remove_sidecar(ckpt);
  return fabs(time - t_prepare) < 0.5 * dt ? 1 : 0;
}

static int steady_max_samples(const steady_options *o)
{
  return (int)ceil((o->t_max + o->t_avg) / o->sample_dt) + 2;
}

/* Resume a task from its checkpoint `ckpt` (may be NULL or absent):
 * returns steady_checkpoint_state() of the loaded protocol (1 prepared,
 * 2 mid-shear) with *pr, *net set, or 0 with both NULL when there is
 * nothing usable (an unreadable or inconsistent checkpoint is noted on
 * stderr and ignored; `who` names the run). */
int steady_resume(const char *ckpt, const char *who, double t_prepare, double dt,
                  const steady_options *so, vx_protocol **pr, vx_network **net)
{
  FILE *f;
  int loaded;
  *pr = NULL;
  *net = NULL;
  if (!ckpt || !(f = fopen(ckpt, "rb"))) return 0;
  fclose(f);
  if (vx_protocol_load(pr, net, ckpt) != VX_OK) {
    fprintf(stderr, "%s: ignoring unreadable checkpoint %s: %s\n", who, ckpt, vx_last_error());
    return 0;
  }
  /* the prepared state, or a mid-shear state that steady_measure resumes;
   * anything else is discarded */
  loaded = steady_checkpoint_state(ckpt, vx_protocol_time(*pr), t_prepare, dt,
                                   steady_max_samples(so));
  if (!loaded) {
    fprintf(stderr, "%s: note: checkpoint %s is inconsistent with its samples: starting over\n",
            who, ckpt);
    vx_protocol_destroy(*pr);
    vx_network_destroy(*net);
    *pr = NULL;
    *net = NULL;
  }
  return loaded;
}

/* Mark `out` (n values) as a failed run at time t. */
void steady_failed(double *out, int n, double t)
{
  int i;
  for (i = 0; i < n; i++) out[i] = NAN;
  out[SS_FAILED] = 1;
  out[SS_T_PLATEAU] = t;
}

/* Run the fixed-box preparation of `pr` up to t_prepare in chunks of
 * 1 tau (progress to `task` out of t_total), then save the prepared state
 * to the task's checkpoint. Returns 0 when prepared, 1 when the protocol
 * failed (recorded with steady_failed in task->result, note on stderr). */
int steady_prepare(vx_protocol *pr, fig_task *task, const char *who,
                   double t_prepare, double dt, double t_total,
                   const steady_options *so)
{
  while (vx_protocol_time(pr) < t_prepare - 0.5 * dt) {
    double chunk = t_prepare - vx_protocol_time(pr);
    if (chunk > 1.0) chunk = 1.0;
    if (vx_protocol_advance(pr, chunk) != VX_OK) {
      fprintf(stderr, "%s: note: protocol failed in the preparation at t = %g (recorded as "
                      "a failed run): %s\n",
              who, vx_protocol_time(pr), vx_last_error());
      steady_failed(task->result, steady_result_size(so), -vx_protocol_time(pr));
      return 1;
    }
    fig_task_progress(task, vx_protocol_time(pr), t_total);
  }
  if (task->checkpoint && vx_protocol_save(pr, task->checkpoint) != VX_OK)
    fprintf(stderr, "%s: prepared state not saved (continuing): %s\n", who, vx_last_error());
  return 0;
}

/* Shear the prepared protocol `pr` (network `net`) at `rate` in `mode`
 * from now on, until the plateau and t_avg after it, and write
 * steady_result_size(o) values to `out`. `ckpt` (may be NULL) is the
 * task's checkpoint path: mid-shear checkpoints go there, and a protocol
 * loaded from a mid-shear checkpoint resumes from its samples. `task` gets progress as
 * t_before + (time since onset) of `t_total`. Returns 0 (also for a
 * failed protocol step: then steady_failed, with a note on stderr), or 1
 * with a message on stderr for other errors (`who` names the run). */
int steady_measure(vx_protocol *pr, vx_network *net, vx_box_mode mode, double rate,
                   const steady_options *o, fig_task *task, const char *ckpt,
                   double t_before, double t_total, const char *who, double *out)
{
  int n_max = steady_max_samples(o), k0 = 0;
  double next_ckpt = o->ckpt_every, *arr[7];
  steady_state cs;
  int m_win = (int)floor(o->window / o->sample_dt + 0.5), k, kp = -1, k_end = -1, rc = 1, i;
  double *buf = NULL, *t, *qxx, *qxy, *uxx, *uxy, *sxx, *sxy, t0, t_p = NAN, d_xx = NAN,
         d_xy = NAN, strain0, *cnt;
  vx_analyser *dual = NULL, *sub = NULL;
  vx_observables obs = {.struct_size = sizeof(vx_observables)};
  size_t t1_p = 0;
  if (m_win < 2 * STEADY_BLOCKS) {
    fprintf(stderr, "%s: plateau window %g tau holds fewer than %d samples of %g tau\n", who,
            o->window, 2 * STEADY_BLOCKS, o->sample_dt);
    return 1;
  }
  buf = malloc((size_t)n_max * 7 * sizeof *buf + (size_t)(o->n_series > 0 ? o->n_series : 1) *
                                                     sizeof *buf);
  if (!buf) {
    fprintf(stderr, "%s: out of memory for %d samples\n", who, n_max);
    return 1;
  }
  t = buf;
  qxx = t + n_max;
  qxy = qxx + n_max;
  uxx = qxy + n_max;
  uxy = uxx + n_max;
  sxx = uxy + n_max;
  sxy = sxx + n_max;
  cnt = sxy + n_max;
  arr[0] = t;
  arr[1] = qxx;
  arr[2] = qxy;
  arr[3] = uxx;
  arr[4] = uxy;
  arr[5] = sxx;
  arr[6] = sxy;
  if (vx_analyser_create(&dual, VX_TRIANGULATION_DUAL, net) != VX_OK ||
      vx_analyser_create(&sub, VX_TRIANGULATION_SUBCELLULAR, net) != VX_OK) {
    fprintf(stderr, "%s: vx_analyser_create: %s\n", who, vx_last_error());
    goto done;
  }
  if (vx_protocol_set_box(pr, mode, rate) != VX_OK ||
      vx_protocol_observables(pr, &obs) != VX_OK) {
    fprintf(stderr, "%s: starting the shear: %s\n", who, vx_last_error());
    goto done;
  }
  t0 = obs.time;
  strain0 = mode == VX_BOX_SIMPLE_SHEAR ? obs.gamma : obs.rho;
  if (ckpt && steady_read_sidecar(ckpt, obs.time, n_max, arr, &cs)) {
    /* resume a mid-shear checkpoint */
    k0 = cs.k;
    kp = cs.kp;
    t0 = cs.t0;
    strain0 = cs.strain0;
    t_p = cs.t_p;
    d_xx = cs.d_xx;
    d_xy = cs.d_xy;
    t1_p = cs.t1_p;
    while (next_ckpt > 0 && next_ckpt <= t[k0 - 1] + 0.5 * o->sample_dt) next_ckpt += o->ckpt_every;
  }
  for (k = k0; k < n_max; k++) {
    vx_nematic q, u;
    if (vx_protocol_advance(pr, o->sample_dt) != VX_OK) {
      fprintf(stderr, "%s: note: protocol failed at t = %g after the onset (recorded as a "
                      "failed run): %s\n",
              who, vx_protocol_time(pr) - t0, vx_last_error());
      steady_failed(out, steady_result_size(o), vx_protocol_time(pr) - t0);
      rc = 0;
      goto done;
    }
    if (vx_protocol_observables(pr, &obs) != VX_OK ||
        vx_analyser_mean_elongation(dual, net, &q) != VX_OK ||
        vx_analyser_mean_elongation(sub, net, &u) != VX_OK) {
      fprintf(stderr, "%s: t = %g: %s\n", who, vx_protocol_time(pr), vx_last_error());
      goto done;
    }
    t[k] = obs.time - t0;
    qxx[k] = q.xx;
    qxy[k] = q.xy;
    uxx[k] = u.xx;
    uxy[k] = u.xy;
    sxx[k] = obs.shear_stress.xx;
    sxy[k] = obs.shear_stress.xy;
    if (kp < 0 && k + 1 >= m_win) {
      double a = steady_drift(t, qxx, k + 1 - m_win, m_win, o->window);
      double b = steady_drift(t, qxy, k + 1 - m_win, m_win, o->window);
      if ((fabs(a) <= o->tol && fabs(b) <= o->tol) || t[k] >= o->t_max - 0.5 * o->sample_dt) {
        kp = k;
        t_p = t[k];
        d_xx = a;
        d_xy = b;
        t1_p = obs.counts.t1;
      }
    }
    if (kp >= 0 && t[k] >= t_p + o->t_avg - 0.5 * o->sample_dt) {
      k_end = k;
      break;
    }
    if (task) fig_task_progress(task, t_before + t[k], t_total);
    if (ckpt && o->ckpt_every > 0 && t[k] >= next_ckpt - 0.5 * o->sample_dt) {
      /* samples first, then the protocol (steady_checkpoint_state) */
      cs.k = k + 1;
      cs.kp = kp;
      cs.t0 = t0;
      cs.strain0 = strain0;
      cs.t_p = t_p;
      cs.d_xx = d_xx;
      cs.d_xy = d_xy;
      cs.t1_p = t1_p;
      if (steady_write_sidecar(ckpt, obs.time, n_max, arr, &cs, who) != 0 ||
          vx_protocol_save(pr, ckpt) != VX_OK)
        fprintf(stderr, "%s: note: mid-shear checkpoint not written (continuing): %s\n", who,
                vx_last_error());
      next_ckpt += o->ckpt_every;
    }
  }
  if (k_end < 0) {
    fprintf(stderr, "%s: internal error: sample buffer too short\n", who);
    goto done;
  }
  {
    int k0 = kp + 1, m = k_end - kp;
    double mx, my, ux, uy, s1, s2;
    out[SS_T_PLATEAU] = t_p;
    out[SS_REACHED] = t_p < o->t_max - 0.5 * o->sample_dt ? 1.0 : 0.0;
    out[SS_DRIFT_XX] = d_xx;
    out[SS_DRIFT_XY] = d_xy;
    steady_mean_se(qxx, k0, m, &mx, &out[SS_QXX_SE]);
    steady_mean_se(qxy, k0, m, &my, &out[SS_QXY_SE]);
    out[SS_QXX] = mx;
    out[SS_QXY] = my;
    out[SS_QNORM] = hypot(mx, my);
    out[SS_QPHI] = steady_angle(mx, my);
    steady_norm_se(qxx, qxy, k0, m, &out[SS_QNORM_SE], &out[SS_QPHI_SE]);
    steady_mean_se(uxx, k0, m, &ux, &s1);
    steady_mean_se(uxy, k0, m, &uy, &s2);
    out[SS_QSUB_XX] = ux;
    out[SS_QSUB_XY] = uy;
    steady_mean_se(sxx, k0, m, &mx, &out[SS_SXX_SE]);
    steady_mean_se(sxy, k0, m, &my, &out[SS_SXY_SE]);
    out[SS_SXX] = mx;
    out[SS_SXY] = my;
    out[SS_SNORM] = hypot(mx, my);
    steady_norm_se(sxx, sxy, k0, m, &out[SS_SNORM_SE], &s1);
    s1 = (mode == VX_BOX_SIMPLE_SHEAR ? obs.gamma : obs.rho) - strain0;
    out[SS_RATE_MEASURED] = mode == VX_BOX_SIMPLE_SHEAR ? s1 / (2 * t[k_end]) : s1 / t[k_end];
    out[SS_T1_RATE] = (double)(obs.counts.t1 - t1_p) / (double)vx_network_cell_count(net) /
                      (t[k_end] - t_p);
    out[SS_FAILED] = 0;
  }
  /* The binned series. */
  if (o->n_series > 0) {
    double bin = (o->t_max + o->t_avg) / o->n_series;
    double *sx = out + SS_NFIELD, *sy = sx + o->n_series;
    for (i = 0; i < o->n_series; i++) {
      sx[i] = sy[i] = 0;
      cnt[i] = 0;
    }
    for (k = 0; k <= k_end; k++) {
      int b = (int)floor((t[k] - 0.5 * o->sample_dt) / bin);
      if (b < 0) b = 0;
      if (b >= o->n_series) continue;
      sx[b] += qxx[k];
      sy[b] += qxy[k];
      cnt[b] += 1;
    }
    for (i = 0; i < o->n_series; i++) {
      sx[i] = cnt[i] > 0 ? sx[i] / cnt[i] : NAN;
      sy[i] = cnt[i] > 0 ? sy[i] / cnt[i] : NAN;
    }
  }
  rc = 0;
done:
  if (rc == 0) steady_remove_sidecar(ckpt);
  vx_analyser_destroy(dual);
  vx_analyser_destroy(sub);
  free(buf);
  return rc;
}

int steady_start(vx_protocol **pr, vx_network *net, fig_task *task, const char *who, double dt,
                 double delta_lambda, double t_prepare, double total, const steady_options *o)
{
  vx_protocol_options po;
  vx_protocol_options_init(&po);
  po.dt = dt;
  po.delta_lambda = delta_lambda;
  po.seed = task->seed;
  if (vx_protocol_create(pr, net, &po) != VX_OK ||
      vx_protocol_set_box(*pr, VX_BOX_FIXED, 0.0) != VX_OK) {
    fprintf(stderr, "%s: vx_protocol_create: %s\n", who, vx_last_error());
    return -1;
  }
  return steady_prepare(*pr, task, who, t_prepare, dt, total, o) ? 1 : 0;
}

void steady_put_series(FILE *f, const char *prefix, const double *row, const steady_options *o)
{
  double bin = (o->t_max + o->t_avg) / o->n_series;
  int b;
  for (b = 0; b < o->n_series; b++) {
    if (isnan(row[SS_NFIELD + b])) continue;
    fprintf(f, "%s\t%.4g", prefix, (b + 0.5) * bin);
    steady_put(f, row[SS_NFIELD + b], 0);
    steady_put(f, row[SS_NFIELD + o->n_series + b], 0);
    steady_put(f, row[SS_T_PLATEAU], 0);
    fputc('\n', f);
  }
  fprintf(f, "\n");
}
