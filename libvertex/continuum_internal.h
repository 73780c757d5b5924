/* Private interface of the continuum module, shared by its files:
 *   continuum.c            models, parameter table, constitutive laws, dq/dt
 *   continuum_roots.c      real roots of polynomials up to degree 4
 *   continuum_steady.c     steady states, stability, yield stress, linear
 *                          solutions, the reduced anisotropic model
 *   continuum_integrate.c  time integration (GSL odeiv2)
 *   continuum_fit.c        the fits; continuum_fit_engine.c their engine
 * Not installed. */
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
/* The start of a public function on one model: its output out given (named
 * out_name in the message) and the model valid; then, if c is not NULL,
 * the model prepared in *c. fn names the caller. */
vx_status vx__continuum_enter(const void *out, const char *out_name,
                              const vx_continuum_model *model, vx__cmodel *c, const char *fn);

/* Model formulas on a prepared model (no validation). */
void vx__continuum_r(const vx__cmodel *c, double a, double b, double *ra, double *rb);
void vx__continuum_sigma(const vx__cmodel *c, double a, double b, double *sa, double *sb);
double vx__continuum_sigma_magnitude(const vx__cmodel *c, double q, double dphi);

/* Name of a model kind ("linear", ...). */
const char *vx__continuum_kind_name(vx_continuum_kind k);

/* Imposed shear rate (va, vb) and w = -omega of a box mode at rate v0
 * (paper Eqs. D2, D3). */
void vx__continuum_imposed(vx_box_mode mode, double v0, double *va, double *vb, double *w);
/* dq/dt (paper Eqs. D1, D4), the size of its terms (the scale of its
 * round-off), and the stability matrix S = d(dq/dt)/dq (Eq. D15). */
void vx__continuum_rhs(const vx__cmodel *c, vx_box_mode mode, double v0, double a, double b,
                       double *fa, double *fb);
double vx__continuum_rhs_scale(const vx__cmodel *c, vx_box_mode mode, double v0, double a,
                               double b);
void vx__continuum_stability_matrix(const vx__cmodel *c, vx_box_mode mode, double v0, double a,
                                    double b, double S[4]);
/* Eigenvalues of a real 2x2 matrix, larger real part first; a complex
 * pair has im[0] > 0. */
void vx__continuum_eig2(const double S[4], double re[2], double im[2]);

/* Validation of the common arguments: a finite nematic, a box mode with a
 * finite rate (0 for VX_BOX_FIXED, allowed only with allow_fixed), and
 * both with the model. fn names the caller. */
vx_status vx__continuum_check_q(vx_nematic q, const char *fn, const char *what);
vx_status vx__continuum_check_mode_rate(vx_box_mode mode, double v0, int allow_fixed,
                                        const char *fn);
vx_status vx__continuum_check_common(const vx_continuum_model *m, vx_box_mode mode, double v0,
                                     vx_nematic q, int allow_fixed, const char *fn);

/* Real roots of sum_{i<=n} c[i] x^i, n <= 4, ascending, each multiple root
 * once; the count, or -1 if the polynomial is identically zero. */
int vx__poly_roots(const double *c_in, int n, double *roots);
/* c = a * b for polynomials of degree na, nb (coefficients ascending). */
void vx__poly_mul(const double *a, int na, const double *b, int nb, double *c);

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

/* ---- the fit engine (continuum_fit_engine.c) ---------------------- */

/* Residuals (data - model) / sigma at the free parameters x into f. */
typedef vx_status (*vx__resid_fn)(void *ctx, const double *x, double *f);

/* One fit: the residual function, its sizes and the engine's scratch. */
typedef struct vx__fit {
  vx__resid_fn fn;
  void *ctx;
  size_t n, p;
  double penalty;
  double *x;  /* p: scratch parameter vector */
  double *fp; /* n: residuals at x + h e_j */
  double *fm; /* n: residuals at x - h e_j */
  double *f0; /* n: residuals at x */
  size_t evals;
} vx__fit;

/* Allocate the scratch of a fit of n residuals and p parameters (F->fn and
 * F->ctx are set by the caller); release it (also after a failure). */
vx_status vx__fit_alloc(vx__fit *F, size_t n, size_t p, const char *fn);
void vx__fit_release(vx__fit *F);
/* Run the trust region from x (in/out) and fill *res; absolute: the sigmas
 * are absolute errors (else the errors are scaled by the reduced chi2). */
vx_status vx__fit_run(vx_continuum_fit_result *res, vx__fit *F, double *x,
                      const vx_continuum_param *params, const vx_continuum_fit_options *o,
                      int absolute, const char *fn);

#endif
