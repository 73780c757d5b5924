/**
 * @file vertex/continuum.h
 * @brief Continuum models of tissue shear flow (paper Sec. III C, IV and
 *        App. D): linear and nonlinear, isotropic and anisotropic;
 *        time integration, steady states with linear stability, yield
 *        stress; the least-squares fits with standard errors are in
 *        vertex/continuum_fit.h (included at the end of this header).
 *
 * Conventions (docs/continuum.md has the derivations and the equation
 * numbers; "Eq. D10a" means the paper's App. D, counted in its LaTeX
 * source):
 * - Units: time in tau_Lambda, rates in 1/tau_Lambda, stresses and the
 *   shear modulus in K A0. Elongation q is dimensionless.
 * - A nematic (symmetric traceless) tensor is a ::vx_nematic (xx, xy):
 *   [[xx, xy], [xy, -xx]]; its norm is |q| = sqrt(xx^2 + xy^2) and its
 *   angle phi = atan2(xy, xx) / 2.
 * - Shear decomposition v~ = Dq/Dt + r (paper Eq. D1) with the
 *   corotational derivative Dq/Dt = dq/dt + omega_ik q_kj + omega_jl q_il,
 *   omega_ij = -omega eps_ij, eps_xy = -1, eps_yx = 1 (Eqs. C1, C3).
 * - Pure shear at rate v0: v~ = diag(v0, -v0), omega = 0 (Eq. D2).
 *   Simple shear at rate v0: dv_x/dy = 2 v0, so v~_xy = v0 and
 *   omega = -v0 (Eq. D3). These are the box modes of the vertex model
 *   protocol (::vx_box_mode).
 * - Nonlinear isotropic rearrangements use the App. D form
 *   r = k1 q + k3 Tr[q.q] q = (k1 + 2 k3 |q|^2) q (Eq. D10a), not the
 *   main text's k3/2 (Eq. 8): the paper's steady states, stability
 *   conditions and Table II are in the App. D form.
 * - The polarity nematic is p = [[cos 2 psi, sin 2 psi], [sin 2 psi,
 *   -cos 2 psi]].
 *
 * Everything here is pure computation on plain values: no handles, no
 * global state; every function is safe to call from several threads at
 * once. The library never aborts or prints; GSL is used internally with
 * its default error handler left untouched and is never called with
 * arguments that would invoke it (see docs/continuum.md for the one
 * exception: allocation failure inside GSL itself).
 */
#ifndef VERTEX_CONTINUUM_H
#define VERTEX_CONTINUUM_H

#include <stddef.h>
#include "vertex/common.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ------------------------------------------------------------------ */
/* Models                                                              */
/* ------------------------------------------------------------------ */

/**
 * @brief Constitutive law of a continuum model.
 * @since 0.1
 */
typedef enum vx_continuum_kind {
  /** r = k1 q, sigma~ = mu_s q (paper Eqs. 6-7, D5). Uses mu_s, k1. */
  VX_MODEL_LINEAR = 0,
  /** r = (k1 + 2 k3 |q|^2) q, sigma~ = mu_s q (Eq. D10). Uses mu_s, k1, k3. */
  VX_MODEL_NONLINEAR = 1,
  /** r = k1 q + lambda0 p, sigma~ = mu_s q + zeta p (Eq. D23).
   *  Uses mu_s, k1, psi, lambda0, zeta. */
  VX_MODEL_ANISOTROPIC_LINEAR = 2,
  /** r of Eq. 13 (= Eq. D27, ten rate parameters k1, k2, gamma0, gamma1,
   *  delta0, lambda0, lambda1, lambda2, lambda3, lambda5) and
   *  sigma~ = mu_s q + (xi0 + (xi1/2) Tr[p.q]) p + chi0 p.q.p (Eq. D34,
   *  with the xi1/2 of Eq. D35; see docs/continuum.md). */
  VX_MODEL_ANISOTROPIC_NONLINEAR = 3
} vx_continuum_kind;

/**
 * @brief Parameters of a continuum model.
 *
 * Fill with vx_continuum_model_init(), then change fields. Every field
 * must be finite; a kind ignores the fields it does not use (listed at
 * ::vx_continuum_kind). Defaults are the paper's values where it gives
 * them (listed per field); fields a kind does not use are 0.
 * @since 0.1
 */
typedef struct vx_continuum_model {
  size_t struct_size;     /**< sizeof(vx_continuum_model); set by vx_continuum_model_init(). */
  vx_continuum_kind kind; /**< Constitutive law. */
  double mu_s;    /**< Shear modulus mu_s [K A0]. Default 0.47 (isotropic, paper Figs. 4, 6), 0.44 (anisotropic, Table III). */
  double k1;      /**< Linear rearrangement rate k1 [1/tau]. Default 0.40 (LINEAR, Fig. 4), 0.32 (NONLINEAR, Fig. 6), 0.40 (ANISOTROPIC_LINEAR, illustrative), 0.03 (ANISOTROPIC_NONLINEAR, see docs). */
  double k3;      /**< Cubic rearrangement rate k3 [1/tau], App. D convention. NONLINEAR only. Default 4.72 (Fig. 6). */
  double psi;     /**< Polarity angle psi [rad] from +x. Anisotropic kinds. Default 0. */
  double lambda0; /**< Active rearrangement rate [1/tau]: lambda of Eq. D23, lambda0 of Eq. 13. Default -0.08 (Table III). */
  double zeta;    /**< Active shear stress zeta [K A0] (Eq. D23b). ANISOTROPIC_LINEAR only. Default -0.07 (Table III xi0). */
  double k2;      /**< Eq. 13 coefficient k2 [1/tau]. ANISOTROPIC_NONLINEAR. Default 1.505. */
  double gamma0;  /**< Eq. 13 coefficient gamma0 [1/tau]. Default -0.23. */
  double gamma1;  /**< Eq. 13 coefficient gamma1 [1/tau]. Default -0.095. */
  double delta0;  /**< Eq. 13 coefficient delta0 [1/tau]. Default 0. */
  double lambda1; /**< Eq. 13 coefficient lambda1 [1/tau]. Default 0. */
  double lambda2; /**< Eq. 13 coefficient lambda2 [1/tau]. Default 0. */
  double lambda3; /**< Eq. 13 coefficient lambda3 [1/tau]. Default 0. */
  double lambda5; /**< Eq. 13 coefficient lambda5 [1/tau]. Default 0. */
  double xi0;     /**< Stress law Eq. D34: xi0 [K A0]. ANISOTROPIC_NONLINEAR. Default -0.07 (Table III). */
  double xi1;     /**< Stress law Eq. D34: xi1 [K A0], multiplying (1/2) Tr[p.q]. Default -1.19 (Table III). */
  double chi0;    /**< Stress law Eq. D34: chi0 [K A0]. Default 1.17 (Table III). */
} vx_continuum_model;

/**
 * @brief Fill @p model with the defaults of @p kind (field documentation).
 *
 * The ANISOTROPIC_NONLINEAR defaults are one set of the ten Eq. 13
 * coefficients whose reduced combinations (Eq. D29) are exactly the
 * paper's Table III (beta1 = -0.20, beta2 = 2.82, beta3 = 0.26,
 * beta4 = 1.60, lambda0 = -0.08), with lambda1 = delta0 = lambda2 =
 * lambda3 = lambda5 = 0.
 *
 * @param[out] model Model to fill.
 * @param[in]  kind  Constitutive law.
 * @return VX_OK; VX_ERR_INVALID_ARG if @p model is NULL or @p kind is not a
 *         ::vx_continuum_kind (then @p model is unchanged).
 * @since 0.1
 */
VX_API vx_status vx_continuum_model_init(vx_continuum_model *model, vx_continuum_kind kind);

/**
 * @brief Rate of rearrangements r_ij(q) of the model's constitutive law
 *        (Eq. 7 / D5, D10a, D23a or Eq. 13).
 * @param[out] r     r [1/tau].
 * @param[in]  model Model (borrowed).
 * @param[in]  q     Elongation.
 * @return VX_OK; VX_ERR_INVALID_ARG for NULL pointers, a model not filled
 *         by vx_continuum_model_init() (struct_size), an unknown kind or a
 *         non-finite field or @p q (then @p r is unchanged).
 * @since 0.1
 */
VX_API vx_status vx_continuum_rearrangement(vx_nematic *r, const vx_continuum_model *model,
                                            vx_nematic q);

/**
 * @brief Shear stress sigma~_ij(q) of the model (Eq. 6, D23b or D34).
 * @param[out] sigma sigma~ [K A0].
 * @param[in]  model Model (borrowed).
 * @param[in]  q     Elongation.
 * @return VX_OK; VX_ERR_INVALID_ARG as for vx_continuum_rearrangement().
 * @since 0.1
 */
VX_API vx_status vx_continuum_stress(vx_nematic *sigma, const vx_continuum_model *model,
                                     vx_nematic q);

/**
 * @brief Magnitude |sigma~| of the stress of an elongation of norm @p q at
 *        angle psi + @p dphi (Eq. D35; Eq. D33 for ANISOTROPIC_LINEAR with
 *        xi0 = zeta; mu_s q for the isotropic kinds, which ignore @p dphi).
 *
 * Equals the norm of vx_continuum_stress() of that elongation exactly.
 *
 * @param[out] magnitude |sigma~| [K A0].
 * @param[in]  model     Model (borrowed).
 * @param[in]  q         Norm of the elongation, >= 0.
 * @param[in]  dphi      Angle of the elongation relative to psi [rad].
 * @return VX_OK; VX_ERR_INVALID_ARG as for vx_continuum_rearrangement(),
 *         or for a negative or non-finite @p q or a non-finite @p dphi.
 * @since 0.1
 */
VX_API vx_status vx_continuum_stress_magnitude(double *magnitude, const vx_continuum_model *model,
                                               double q, double dphi);

/**
 * @brief Right-hand side of the shear decomposition: dq/dt = v~ - r(q)
 *        - (omega_ik q_kj + omega_jl q_il) (Eqs. D1-D4) at rate @p v0.
 * @param[out] dqdt  dq/dt [1/tau].
 * @param[in]  model Model (borrowed).
 * @param[in]  mode  VX_BOX_PURE_SHEAR, VX_BOX_SIMPLE_SHEAR, or
 *                   VX_BOX_FIXED (then @p v0 must be 0).
 * @param[in]  v0    Imposed shear rate [1/tau].
 * @param[in]  q     Elongation.
 * @return VX_OK; VX_ERR_INVALID_ARG for NULL pointers, a bad model, an
 *         unknown mode, a non-finite @p v0 or @p q, or v0 != 0 with
 *         VX_BOX_FIXED (then @p dqdt is unchanged).
 * @since 0.1
 */
VX_API vx_status vx_continuum_rate(vx_nematic *dqdt, const vx_continuum_model *model,
                                   vx_box_mode mode, double v0, vx_nematic q);

/**
 * @brief Stability matrix S = d(dq/dt)/dq at @p q, acting on
 *        (delta q_xx, delta q_xy), and its eigenvalues (Eq. D15 for the
 *        nonlinear model under pure shear; the same linearisation for
 *        every kind and mode).
 * @param[out] S       Row-major 2x2 matrix [1/tau]: S.xx = d(dq_xx/dt)/dq_xx,
 *                     S.xy = d(dq_xx/dt)/dq_xy, S.yx = d(dq_xy/dt)/dq_xx,
 *                     S.yy = d(dq_xy/dt)/dq_xy.
 * @param[out] eig_re  Real parts of the two eigenvalues [1/tau], largest first.
 * @param[out] eig_im  Imaginary parts (a complex pair has eig_im[0] >= 0).
 * @param[in]  model   Model (borrowed).
 * @param[in]  mode    As for vx_continuum_rate().
 * @param[in]  v0      Imposed shear rate [1/tau].
 * @param[in]  q       Elongation at which S is evaluated.
 * @return VX_OK; VX_ERR_INVALID_ARG as for vx_continuum_rate() (outputs
 *         unchanged).
 * @since 0.1
 */
VX_API vx_status vx_continuum_stability(vx_tensor *S, double eig_re[2], double eig_im[2],
                                        const vx_continuum_model *model, vx_box_mode mode,
                                        double v0, vx_nematic q);

/* ------------------------------------------------------------------ */
/* Steady states                                                       */
/* ------------------------------------------------------------------ */

/** @brief Capacity of ::vx_continuum_roots: dq/dt = 0 is a pair of
 *         polynomial equations of degree <= 3 in one unknown (isotropic) or
 *         two conics (Eq. 13), so there are at most 4 isolated real roots
 *         (Bezout). @since 0.1 */
#define VX_CONTINUUM_MAX_ROOTS 4

/**
 * @brief One real steady state and its linear stability.
 * @since 0.1
 */
typedef struct vx_continuum_root {
  vx_nematic q;     /**< Steady elongation q^ss. */
  double eig_re[2]; /**< Real parts of the stability-matrix eigenvalues [1/tau], largest first. */
  double eig_im[2]; /**< Imaginary parts. */
  int stable;       /**< 1 if linearly stable: both real parts < 0 (beyond round-off); at v0 = 0 the
                         zero eigenvalue of the rotation mode of the isotropic nonlinear model is
                         neutral and not counted. 0 otherwise. */
} vx_continuum_root;

/**
 * @brief Every isolated real steady state of a model at one rate.
 * @since 0.1
 */
typedef struct vx_continuum_roots {
  size_t struct_size; /**< sizeof(vx_continuum_roots); set by vx_continuum_steady_states(). */
  size_t count;       /**< Number of roots found (0 .. VX_CONTINUUM_MAX_ROOTS). */
  vx_continuum_root root[VX_CONTINUUM_MAX_ROOTS]; /**< The roots, in no particular order. */
  size_t n_stable;    /**< How many of them are stable. */
  size_t selected;    /**< Index of the stable root vx_continuum_steady_state() returns: the stable
                           root of smallest |q| (ties: larger q_xx, then larger q_xy); == count when
                           none is stable. */
} vx_continuum_roots;

/**
 * @brief All real steady states of @p model at constant rate @p v0, each
 *        with the eigenvalues of its stability matrix.
 *
 * Closed forms where the paper has them: the linear kinds (Eqs. D7, D9,
 * D25, D26; D9 and D26 as re-derived, see docs), the nonlinear model under
 * pure shear (the cubic Eq. D11) and simple shear (a cubic in |q|^2,
 * equivalent to Eq. D19 but valid on every branch); Eq. 13 reduces to a
 * quartic. Roots are refined by Newton's method on dq/dt = 0.
 *
 * v0 = 0 is the fixed box in both modes. There the nonlinear model with
 * k1 < 0 < k3 has a circle |q| = sqrt(-k1 / 2 k3) of steady states (the
 * spontaneous elongation); the roots reported are its two points on the
 * q_xy = 0 axis and q = 0.
 *
 * @param[out] states Roots; on error unchanged.
 * @param[in]  model  Model (borrowed).
 * @param[in]  mode   VX_BOX_PURE_SHEAR or VX_BOX_SIMPLE_SHEAR.
 * @param[in]  v0     Imposed shear rate [1/tau], finite.
 * @return VX_OK (also when no root is stable: check n_stable);
 *         VX_ERR_INVALID_ARG for NULL pointers, a bad model, mode or v0;
 *         VX_ERR_NO_STABLE_STATE when the steady states are not isolated
 *         (a continuum, e.g. k1 = k3 = 0 at v0 = 0); VX_ERR_NUMERIC on
 *         overflow.
 * @since 0.1
 */
VX_API vx_status vx_continuum_steady_states(vx_continuum_roots *states,
                                            const vx_continuum_model *model, vx_box_mode mode,
                                            double v0);

/**
 * @brief The stable steady state of @p model at rate @p v0 (the root
 *        vx_continuum_roots.selected of vx_continuum_steady_states()).
 * @param[out] q     Stable q^ss; unchanged on error.
 * @param[in]  model Model (borrowed).
 * @param[in]  mode  VX_BOX_PURE_SHEAR or VX_BOX_SIMPLE_SHEAR.
 * @param[in]  v0    Imposed shear rate [1/tau].
 * @return VX_OK; VX_ERR_NO_STABLE_STATE when no steady state is linearly
 *         stable (e.g. nonlinear simple shear with k1 < 0, k3 < -2 k1 at
 *         small v0; any linear model with k1 <= 0) — never a made-up
 *         number; VX_ERR_INVALID_ARG, VX_ERR_NUMERIC as for
 *         vx_continuum_steady_states().
 * @since 0.1
 */
VX_API vx_status vx_continuum_steady_state(vx_nematic *q, const vx_continuum_model *model,
                                           vx_box_mode mode, double v0);

/**
 * @brief Yield stress of the nonlinear isotropic model: the shear stress of
 *        the stable steady state in the limit v0 -> 0+.
 *
 * Pure shear: (mu_s sqrt(-k1 / 2 k3), 0) (Eq. D17). Simple shear:
 * mu_s (-k1 / k3, sqrt(-k1 (2 k1 + k3)) / (sqrt(2) k3)) (Eq. D21 at
 * v0 = 0; its xy part is the main text's sigma^y_xy after Eq. 9). Zero
 * for k1 >= 0 (no yield stress).
 *
 * @param[out] sigma_y Yield stress tensor [K A0]; unchanged on error.
 * @param[in]  model   VX_MODEL_NONLINEAR or VX_MODEL_LINEAR (borrowed).
 * @param[in]  mode    VX_BOX_PURE_SHEAR or VX_BOX_SIMPLE_SHEAR.
 * @return VX_OK; VX_ERR_NO_STABLE_STATE when the branch is unstable
 *         (k1 < 0 with k3 <= 0; simple shear with k1 < 0 and k3 < -2 k1;
 *         LINEAR with k1 <= 0); VX_ERR_INVALID_ARG for NULL pointers, a
 *         bad model, an anisotropic kind or a bad mode.
 * @since 0.1
 */
VX_API vx_status vx_continuum_yield_stress(vx_nematic *sigma_y, const vx_continuum_model *model,
                                           vx_box_mode mode);

/**
 * @brief Closed-form solution q(t) of a linear model (LINEAR or
 *        ANISOTROPIC_LINEAR) at constant rate from q(0) = @p q0
 *        (Eqs. D6, D8, D24 for q0 = 0; D8a as re-derived, see docs).
 * @param[out] q     q(t); unchanged on error.
 * @param[in]  model Linear model (borrowed).
 * @param[in]  mode  VX_BOX_PURE_SHEAR, VX_BOX_SIMPLE_SHEAR or VX_BOX_FIXED (v0 = 0).
 * @param[in]  v0    Constant rate [1/tau].
 * @param[in]  q0    Elongation at t = 0.
 * @param[in]  t     Time [tau], >= 0 and finite.
 * @return VX_OK; VX_ERR_INVALID_ARG for NULL pointers, a bad or nonlinear
 *         model, a bad mode, non-finite inputs or t < 0; VX_ERR_NUMERIC on
 *         overflow (k1 < 0 and large t).
 * @since 0.1
 */
VX_API vx_status vx_continuum_linear_solution(vx_nematic *q, const vx_continuum_model *model,
                                              vx_box_mode mode, double v0, vx_nematic q0,
                                              double t);

/* ------------------------------------------------------------------ */
/* Reduced anisotropic model (delta-phi expansion, Eqs. D28-D31)        */
/* ------------------------------------------------------------------ */

/**
 * @brief The five effective parameters of the nonlinear anisotropic model
 *        to first order in delta phi = phi - psi (Eqs. D28, D29):
 *        g(q) = beta2 q^2 / 2 + beta1 q + lambda0, h(q) = beta4 q^2 + beta3 q.
 *
 * (The paper also writes "+ lambda0" in h; that term is not in the
 * expansion and not in its steady state Eq. D30b, see docs.) Defaults:
 * the paper's Table III.
 * @since 0.1
 */
typedef struct vx_continuum_reduced {
  size_t struct_size; /**< sizeof(vx_continuum_reduced); set by vx_continuum_reduced_init(). */
  double beta1;   /**< beta1 = k1 + gamma0 + lambda1 [1/tau]. Default -0.20. */
  double beta2;   /**< beta2 = 2 (k2 + gamma1 + delta0 + lambda2 + lambda3 + lambda5) [1/tau]. Default 2.82. */
  double beta3;   /**< beta3 = k1 - gamma0 [1/tau]. Default 0.26. */
  double beta4;   /**< beta4 = k2 - gamma1 - 2 delta0 [1/tau]. Default 1.60. */
  double lambda0; /**< lambda0 [1/tau]. Default -0.08. */
} vx_continuum_reduced;

/**
 * @brief Fill @p reduced with the paper's Table III values.
 * @param[out] reduced Struct to fill; NULL is ignored.
 * @since 0.1
 */
VX_API void vx_continuum_reduced_init(vx_continuum_reduced *reduced);

/**
 * @brief Reduced parameters (Eq. D29) of an anisotropic model
 *        (ANISOTROPIC_LINEAR gives beta1 = beta3 = k1, beta2 = beta4 = 0).
 * @param[out] reduced Result; unchanged on error.
 * @param[in]  model   Anisotropic model (borrowed).
 * @return VX_OK; VX_ERR_INVALID_ARG for NULL pointers, a bad model or an
 *         isotropic kind.
 * @since 0.1
 */
VX_API vx_status vx_continuum_reduce(vx_continuum_reduced *reduced,
                                     const vx_continuum_model *model);

/**
 * @brief Steady state of the reduced model under pure shear (Eq. D30):
 *        q^ss = (-beta1 + sqrt(beta1^2 + 2 beta2 (v0 cos 2psi - lambda0))) / beta2,
 *        delta phi^ss = -v0 sin 2psi / (2 q^ss (beta3 + beta4 q^ss)).
 *
 * The sign of delta phi is the one that solves v~ = r^(1) (Eq. D28) with
 * the paper's eps and p; the paper prints the opposite sign (docs).
 * beta2 -> 0 is handled without cancellation.
 *
 * @param[out] q     |q^ss|; unchanged on error.
 * @param[out] dphi  phi^ss - psi [rad]; unchanged on error.
 * @param[in]  reduced Parameters (borrowed).
 * @param[in]  psi   Polarity angle [rad].
 * @param[in]  v0    Pure shear rate [1/tau].
 * @return VX_OK; VX_ERR_NO_STABLE_STATE if the stable root q^ss > 0 of
 *         g(q) = v0 cos 2psi does not exist (negative discriminant,
 *         g'(q^ss) <= 0) or its angle mode is unstable
 *         (beta3 + beta4 q^ss <= 0); VX_ERR_INVALID_ARG for NULL pointers,
 *         a bad struct_size or non-finite inputs.
 * @since 0.1
 */
VX_API vx_status vx_continuum_reduced_steady_state(double *q, double *dphi,
                                                   const vx_continuum_reduced *reduced,
                                                   double psi, double v0);

/**
 * @brief Susceptibility d q^ss / d v0 of the reduced model (Eq. D31):
 *        cos 2psi / sqrt(beta1^2 + 2 beta2 (v0 cos 2psi - lambda0)).
 * @param[out] dq_dv  d|q^ss|/dv0 [tau]; unchanged on error.
 * @param[in]  reduced Parameters (borrowed).
 * @param[in]  psi    Polarity angle [rad].
 * @param[in]  v0     Pure shear rate [1/tau].
 * @return VX_OK; VX_ERR_NO_STABLE_STATE and VX_ERR_INVALID_ARG as for
 *         vx_continuum_reduced_steady_state().
 * @since 0.1
 */
VX_API vx_status vx_continuum_reduced_susceptibility(double *dq_dv,
                                                     const vx_continuum_reduced *reduced,
                                                     double psi, double v0);

/* ------------------------------------------------------------------ */
/* Time integration                                                    */
/* ------------------------------------------------------------------ */

/**
 * @brief User rate function: the imposed shear rate v0(t) [1/tau].
 *        Must return a finite value; it is called from the thread that
 *        called the integrator, many times, at increasing and repeated t.
 * @since 0.1
 */
typedef double (*vx_continuum_rate_fn)(double t, void *user);

/**
 * @brief Imposed rate protocol (a value type, fixed layout).
 *
 * Without @p rate_fn: v0(t) = rate for t_on <= t < t_off and 0 otherwise
 * ("shear on, then off"); the integrator restarts exactly at t_on and
 * t_off. With @p rate_fn: v0(t) = rate_fn(t, user) (rate, t_on, t_off
 * ignored); it should be smooth, or the adaptive steps become small at its
 * jumps.
 * @since 0.1
 */
typedef struct vx_continuum_schedule {
  vx_box_mode mode; /**< VX_BOX_PURE_SHEAR, VX_BOX_SIMPLE_SHEAR, or VX_BOX_FIXED (rate 0, no rate_fn). */
  double rate;      /**< Rate while on [1/tau]. */
  double t_on;      /**< Switch-on time [tau]; may be -HUGE_VAL. */
  double t_off;     /**< Switch-off time [tau], >= t_on; may be HUGE_VAL (never off). */
  vx_continuum_rate_fn rate_fn; /**< Optional v0(t); NULL for the on/off protocol. */
  void *user;       /**< Passed to rate_fn (borrowed). */
} vx_continuum_schedule;

/**
 * @brief Fill @p schedule with an on/off protocol (rate_fn = NULL).
 * @param[out] schedule Schedule to fill.
 * @param[in]  mode     Box mode.
 * @param[in]  rate     Rate while on [1/tau] (0 for VX_BOX_FIXED).
 * @param[in]  t_on     Switch-on time [tau].
 * @param[in]  t_off    Switch-off time [tau].
 * @return VX_OK; VX_ERR_INVALID_ARG for NULL, an unknown mode, NaN times,
 *         t_off < t_on, a non-finite rate, or rate != 0 with VX_BOX_FIXED
 *         (then @p schedule is unchanged).
 * @since 0.1
 */
VX_API vx_status vx_continuum_schedule_init(vx_continuum_schedule *schedule, vx_box_mode mode, double rate,
                                       double t_on, double t_off);

/**
 * @brief Options of vx_continuum_integrate() (GSL odeiv2, explicit
 *        embedded Runge-Kutta Prince-Dormand 8(9), adaptive).
 * @since 0.1
 */
typedef struct vx_continuum_integrate_options {
  size_t struct_size;   /**< sizeof(vx_continuum_integrate_options); set by vx_continuum_integrate_options_init(). */
  double abs_tolerance; /**< Absolute local error per step. Default 1e-12. >= 0. */
  double rel_tolerance; /**< Relative local error per step. Default 1e-12. >= 0; abs + rel > 0. */
  double initial_step;  /**< First trial step [tau]. Default 1e-3. > 0. */
  size_t max_steps;     /**< Step budget for one call (accepted steps). Default 10000000. >= 1. */
  double max_norm;      /**< |q| above this is reported as divergence. Default 1e6. > 0. */
} vx_continuum_integrate_options;

/**
 * @brief Fill @p opts with the documented defaults.
 * @param[out] opts Options to initialise; NULL is ignored.
 * @since 0.1
 */
VX_API void vx_continuum_integrate_options_init(vx_continuum_integrate_options *opts);

/**
 * @brief Integrate the shear decomposition dq/dt = v~(t) - r(q) - corot.
 *        from q(t0) = @p q0 and report q at the requested times.
 *
 * @param[out] q_out    @p count elongations, q_out[i] = q(times[i]) (caller's
 *                      array). On error its contents are unspecified.
 * @param[in]  model    Model (borrowed).
 * @param[in]  schedule Rate protocol (borrowed).
 * @param[in]  q0       Initial elongation.
 * @param[in]  t0       Initial time [tau].
 * @param[in]  times    @p count output times, non-decreasing, >= t0, finite.
 * @param[in]  count    Number of output times, >= 1.
 * @param[in]  opts     Options; NULL means defaults.
 * @return VX_OK; VX_ERR_INVALID_ARG for NULL pointers, a bad model,
 *         schedule, options (struct_size or out of range), non-finite q0
 *         or t0, or bad times (nothing written); VX_ERR_NUMERIC if q
 *         diverges (|q| > max_norm), rate_fn returns a non-finite value,
 *         or GSL reports a failure; VX_ERR_NOT_CONVERGED when max_steps is
 *         exhausted (the message gives the time reached).
 * @since 0.1
 */
VX_API vx_status vx_continuum_integrate(vx_nematic *q_out, const vx_continuum_model *model,
                                        const vx_continuum_schedule *schedule, vx_nematic q0, double t0,
                                        const double *times, size_t count,
                                        const vx_continuum_integrate_options *opts);

#ifdef __cplusplus
}
#endif

/* The fits of these models (declared since 0.1 in this header) */
#include "vertex/continuum_fit.h"

#endif
