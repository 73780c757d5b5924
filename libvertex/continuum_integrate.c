/* Time integration of the continuum models under a rate schedule
 * (GSL odeiv2, paper Sec. IV; docs/continuum.md). */
#include "continuum_internal.h"

#include <math.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

/* ---- time integration (GSL odeiv2) --------------------------------- */

vx_status vx_continuum_schedule_init(vx_continuum_schedule *schedule, vx_box_mode mode, double rate,
                                     double t_on, double t_off)
{
  /* the on/off protocol: no rate_fn, no user data */
  const vx_continuum_schedule s = {.mode = mode, .rate = rate, .t_on = t_on, .t_off = t_off};
  vx_status st;
  if (!schedule) return vx__fail(VX_ERR_INVALID_ARG, "vx_continuum_schedule_init: schedule is NULL");
  st = vx__continuum_check_schedule(&s, "vx_continuum_schedule_init");
  if (st != VX_OK) return st;
  *schedule = s;
  return VX_OK;
}

vx_status vx__continuum_check_schedule(const vx_continuum_schedule *s, const char *fn)
{
  vx_status st;
  if (!s) return vx__fail(VX_ERR_INVALID_ARG, "%s: schedule is NULL", fn);
  if ((st = vx__box_mode_check(s->mode, 1, fn, "schedule mode")) != VX_OK) return st;
  if (s->mode == VX_BOX_FIXED && s->rate_fn)
    return vx__fail(VX_ERR_INVALID_ARG, "%s: a rate_fn with VX_BOX_FIXED (no rate to impose)", fn);
  if (s->rate_fn) return VX_OK;
  if (!isfinite(s->rate))
    return vx__fail(VX_ERR_INVALID_ARG, "%s: schedule rate %g is not finite", fn, s->rate);
  if (s->mode == VX_BOX_FIXED && s->rate != 0.0)
    return vx__fail(VX_ERR_INVALID_ARG, "%s: schedule rate %g with VX_BOX_FIXED (must be 0)", fn,
                    s->rate);
  if (isnan(s->t_on) || isnan(s->t_off) || s->t_off < s->t_on)
    return vx__fail(VX_ERR_INVALID_ARG, "%s: schedule times t_on = %g, t_off = %g (need t_on <= t_off)",
                    fn, s->t_on, s->t_off);
  return VX_OK;
}

void vx_continuum_integrate_options_init(vx_continuum_integrate_options *opts)
{
  if (!opts) return;
  opts->struct_size = sizeof *opts;
  opts->abs_tolerance = 1e-12;
  opts->rel_tolerance = 1e-12;
  opts->initial_step = 1e-3;
  opts->max_steps = 10000000;
  opts->max_norm = 1e6;
}

vx_status vx__continuum_check_integrate_options(const vx_continuum_integrate_options *o, const char *fn)
{
  vx_status st = vx__struct_size_check(fn, "vx_continuum_integrate_options", o->struct_size,
                                       sizeof(vx_continuum_integrate_options), 0);
  if (st != VX_OK) return st;
  /* GSL's control and driver constructors call the error handler on
   * negative tolerances and a zero initial step: reject them here. */
  if (!isfinite(o->abs_tolerance) || !isfinite(o->rel_tolerance) || o->abs_tolerance < 0.0 ||
      o->rel_tolerance < 0.0 || !(o->abs_tolerance + o->rel_tolerance > 0.0))
    return vx__fail(VX_ERR_INVALID_ARG,
                    "%s: tolerances abs = %g, rel = %g must be finite, >= 0 and not both 0", fn,
                    o->abs_tolerance, o->rel_tolerance);
  if (!isfinite(o->initial_step) || !(o->initial_step > 0.0))
    return vx__fail(VX_ERR_INVALID_ARG, "%s: initial_step = %g must be finite and > 0", fn,
                    o->initial_step);
  if (o->max_steps < 1) return vx__fail(VX_ERR_INVALID_ARG, "%s: max_steps must be >= 1", fn);
  if (!isfinite(o->max_norm) || !(o->max_norm > 0.0))
    return vx__fail(VX_ERR_INVALID_ARG, "%s: max_norm = %g must be finite and > 0", fn, o->max_norm);
  return VX_OK;
}

typedef struct vx__ode_ctx {
  const vx__cmodel *c;
  vx_box_mode mode;
  double rate; /* rate of the current segment of an on/off schedule */
  vx_continuum_rate_fn fn;
  void *user;
  double max_norm;
  int failure; /* 1: rate_fn not finite, 2: q not finite or too large */
  double fail_t, fail_value;
} vx__ode_ctx;

/* Right-hand side for odeiv2. A non-finite user rate cannot be cured by a
 * smaller step: GSL_EBADFUNC makes odeiv2 return at once. A stage state out
 * of range (|q| > max_norm, or overflow) may be an over-long trial step of
 * a stiff or fast problem: GSL_EDOM makes odeiv2 retry with half the step,
 * and return GSL_EDOM only once the step reaches machine precision (a
 * genuine divergence). */
static int vx__ode_rhs(double t, const double y[], double dydt[], void *params)
{
  vx__ode_ctx *ctx = (vx__ode_ctx *)params;
  double v = ctx->fn ? ctx->fn(t, ctx->user) : ctx->rate, n;
  if (!isfinite(v)) {
    ctx->failure = 1;
    ctx->fail_t = t;
    ctx->fail_value = v;
    return GSL_EBADFUNC;
  }
  n = hypot(y[0], y[1]);
  if (!(n <= ctx->max_norm)) {
    ctx->failure = 2;
    ctx->fail_t = t;
    ctx->fail_value = n;
    return GSL_EDOM;
  }
  vx__continuum_rhs(ctx->c, ctx->mode, ctx->mode == VX_BOX_FIXED ? 0.0 : v, y[0], y[1], &dydt[0], &dydt[1]);
  if (!isfinite(dydt[0]) || !isfinite(dydt[1])) {
    ctx->failure = 2;
    ctx->fail_t = t;
    ctx->fail_value = n;
    return GSL_EDOM;
  }
  return GSL_SUCCESS;
}

/* Rate of the on/off schedule on the segment starting at t. */
static double vx__segment_rate(const vx_continuum_schedule *s, double t)
{
  return (t >= s->t_on && t < s->t_off) ? s->rate : 0.0;
}

/* First breakpoint of the on/off schedule strictly after t (or HUGE_VAL). */
static double vx__next_breakpoint(const vx_continuum_schedule *s, double t)
{
  if (s->rate_fn) return HUGE_VAL;
  if (isfinite(s->t_on) && s->t_on > t) return s->t_on;
  if (isfinite(s->t_off) && s->t_off > t) return s->t_off;
  return HUGE_VAL;
}

vx_status vx__continuum_integrate(vx_nematic *q_out, const vx__cmodel *c,
                                  const vx_continuum_schedule *s, vx_nematic q0, double t0,
                                  const double *times, size_t count,
                                  const vx_continuum_integrate_options *o)
{
  gsl_odeiv2_system sys;
  gsl_odeiv2_step *step = NULL;
  gsl_odeiv2_control *ctl = NULL;
  gsl_odeiv2_evolve *ev = NULL;
  vx__ode_ctx ctx;
  double y[2], t = t0, h = o->initial_step;
  size_t i, steps = 0;
  vx_status st = VX_OK;

  ctx.c = c;
  ctx.mode = s->mode;
  ctx.rate = 0.0;
  ctx.fn = s->rate_fn;
  ctx.user = s->user;
  ctx.max_norm = o->max_norm;
  ctx.failure = 0;
  ctx.fail_t = ctx.fail_value = 0.0;
  sys.function = vx__ode_rhs;
  sys.jacobian = NULL; /* explicit stepper */
  sys.dimension = 2;
  sys.params = &ctx;

  step = gsl_odeiv2_step_alloc(gsl_odeiv2_step_rk8pd, 2);
  ctl = gsl_odeiv2_control_y_new(o->abs_tolerance, o->rel_tolerance);
  ev = gsl_odeiv2_evolve_alloc(2);
  if (!step || !ctl || !ev) {
    st = vx__fail(VX_ERR_NOMEM, "vx_continuum_integrate: GSL odeiv2 allocation failed");
    goto done;
  }
  y[0] = q0.xx;
  y[1] = q0.xy;
  for (i = 0; i < count; i++) {
    double target = times[i];
    while (t < target) {
      double bp = vx__next_breakpoint(s, t);
      double seg_end = bp < target ? bp : target;
      ctx.rate = vx__segment_rate(s, t);
      while (t < seg_end) {
        int gs;
        if (steps >= o->max_steps) {
          st = vx__fail(VX_ERR_NOT_CONVERGED,
                        "vx_continuum_integrate: max_steps = %zu exhausted at t = %.9g of %.9g "
                        "(step %.3g; stiff model?)",
                        o->max_steps, t, times[count - 1], h);
          goto done;
        }
        /* t < seg_end and h > 0: the directions agree, as odeiv2 requires */
        ctx.failure = 0;
        gs = gsl_odeiv2_evolve_apply(ev, ctl, step, &sys, &t, seg_end, &h, y);
        steps++;
        if (gs == GSL_SUCCESS && !(hypot(y[0], y[1]) <= o->max_norm)) {
          ctx.failure = 2;
          ctx.fail_t = t;
          ctx.fail_value = hypot(y[0], y[1]);
          gs = GSL_EDOM;
        }
        if (gs != GSL_SUCCESS) {
          if (ctx.failure == 1)
            st = vx__fail(VX_ERR_NUMERIC,
                          "vx_continuum_integrate: rate_fn returned %g at t = %.9g", ctx.fail_value,
                          ctx.fail_t);
          else if (ctx.failure == 2)
            st = vx__fail(VX_ERR_NUMERIC,
                          "vx_continuum_integrate: q diverged (|q| = %g, max_norm %g) at t = %.9g",
                          ctx.fail_value, o->max_norm, ctx.fail_t);
          else
            st = vx__fail(VX_ERR_NUMERIC, "vx_continuum_integrate: GSL odeiv2 failed at t = %.9g: %s",
                          t, gsl_strerror(gs));
          goto done;
        }
      }
      if (seg_end == bp) {
        /* the rate jumps: restart the stepper so no derivative from the
         * previous segment is reused */
        gsl_odeiv2_evolve_reset(ev);
        gsl_odeiv2_step_reset(step);
      }
    }
    q_out[i].xx = y[0];
    q_out[i].xy = y[1];
  }
done:
  if (ev) gsl_odeiv2_evolve_free(ev);
  if (ctl) gsl_odeiv2_control_free(ctl);
  if (step) gsl_odeiv2_step_free(step);
  return st;
}

vx_status vx_continuum_integrate(vx_nematic *q_out, const vx_continuum_model *model,
                                 const vx_continuum_schedule *schedule, vx_nematic q0, double t0,
                                 const double *times, size_t count,
                                 const vx_continuum_integrate_options *opts)
{
  static const char fn[] = "vx_continuum_integrate";
  vx_continuum_integrate_options o;
  vx__cmodel c;
  vx_status st;
  size_t i;
  if (!q_out || !times) return vx__fail(VX_ERR_INVALID_ARG, "%s: q_out and times must not be NULL", fn);
  if (count < 1) return vx__fail(VX_ERR_INVALID_ARG, "%s: count must be >= 1", fn);
  st = vx__continuum_check_model(model, fn);
  if (st == VX_OK) st = vx__continuum_check_schedule(schedule, fn);
  if (st == VX_OK) st = vx__continuum_check_q(q0, fn, "q0");
  if (st != VX_OK) return st;
  if (!isfinite(t0)) return vx__fail(VX_ERR_INVALID_ARG, "%s: t0 = %g is not finite", fn, t0);
  for (i = 0; i < count; i++) {
    double prev = i ? times[i - 1] : t0;
    if (!isfinite(times[i]) || times[i] < prev)
      return vx__fail(VX_ERR_INVALID_ARG,
                      "%s: times[%zu] = %g must be finite and >= %g (non-decreasing, >= t0)", fn, i,
                      times[i], prev);
  }
  if (opts) {
    if (opts->struct_size < sizeof(vx_continuum_integrate_options))
      return vx__continuum_check_integrate_options(opts, fn);
    o = *opts;
  } else {
    vx_continuum_integrate_options_init(&o);
  }
  st = vx__continuum_check_integrate_options(&o, fn);
  if (st != VX_OK) return st;
  vx__continuum_prepare(&c, model);
  return vx__continuum_integrate(q_out, &c, schedule, q0, t0, times, count, &o);
}
