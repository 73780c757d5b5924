/* Private interface between continuum.c (models, steady states,
 * integration) and continuum_fit.c (least-squares fits). Not installed. */
#ifndef VX_CONTINUUM_INTERNAL_H
#define VX_CONTINUUM_INTERNAL_H

#include "internal.h"
#include "vertex/continuum.h"

/* Bits of the model kinds, for the parameter table. */
#define VX__KIND_BIT(k) (1u << (unsigned)(k))
#define VX__KINDS_ALL 0xFu

/* One fittable parameter: where it lives and which kinds use it. */
typedef struct vx__param_info {
  const char *name;
  size_t offset;      /* offsetof in vx_continuum_model, or in vx_continuum_reduced */
  int in_reduced;     /* 1: field of vx_continuum_reduced (beta); 0: of the model */
  unsigned kinds;     /* VX__KIND_BIT of the kinds whose r or sigma read it */
  int stress_param;   /* 1: enters only the stress law */
} vx__param_info;

extern const vx__param_info vx__continuum_params[VX_PARAM_COUNT];

/* A validated model with the constants derived from it: the polarity
 * nematic p and the combinations of Eq. 13 in the frame of p. */
typedef struct vx__cmodel {
  vx_continuum_model m;
  double pc, ps;          /* p_xx = cos 2psi, p_xy = sin 2psi */
  double beta1, beta2, beta3, beta4, beta5; /* Eq. D29, and beta5 = lambda2 - lambda3 - delta0 */
} vx__cmodel;

/* Validate a model (struct_size, kind, finite fields); fn names the caller. */
vx_status vx__continuum_check_model(const vx_continuum_model *m, const char *fn);
/* Derived constants of an already validated model. */
void vx__continuum_prepare(vx__cmodel *c, const vx_continuum_model *m);

/* Model formulas on a prepared model (no validation). */
void vx__continuum_r(const vx__cmodel *c, double a, double b, double *ra, double *rb);
void vx__continuum_sigma(const vx__cmodel *c, double a, double b, double *sa, double *sb);
double vx__continuum_sigma_magnitude(const vx__cmodel *c, double q, double dphi);

/* Stable steady state on a prepared model; the mode and v0 are valid. */
vx_status vx__continuum_steady_state(const vx__cmodel *c, vx_box_mode mode, double v0, double *a,
                                     double *b);

/* Integration on a prepared model with validated schedule, times, opts. */
vx_status vx__continuum_integrate(vx_nematic *q_out, const vx__cmodel *c,
                                  const vx_continuum_schedule *s, vx_nematic q0, double t0,
                                  const double *times, size_t count,
                                  const vx_continuum_integrate_options *o);

/* Validation helpers shared with the fits. */
vx_status vx__continuum_check_schedule(const vx_continuum_schedule *s, const char *fn);
vx_status vx__continuum_check_integrate_options(const vx_continuum_integrate_options *o, const char *fn);
vx_status vx__continuum_check_reduced(const vx_continuum_reduced *r, const char *fn);

/* Reduced model on validated input: q^ss, delta phi^ss (Eq. D30). */
vx_status vx__continuum_reduced_ss(const vx_continuum_reduced *r, double psi, double v0, double *q,
                                   double *dphi, double *sqrt_disc);

#endif
