/**
 * @file vertex/continuum_fit.h
 * @brief Least-squares fits of the continuum models (vertex/continuum.h)
 *        to vertex-model data: time series (paper Figs. 4, 6), steady
 *        states against rate (Fig. 5, Table II), the reduced anisotropic
 *        steady state (Fig. 7, Table III) and stress magnitudes (Fig. 9),
 *        with standard errors and reduced chi^2.
 *
 * Included by vertex/continuum.h (and so by vertex.h): a program that
 * includes either sees these declarations. Units and conventions are those
 * of vertex/continuum.h. Pure computation on plain values: no handles, no
 * global state, safe from several threads at once; GSL multifit_nlinear
 * is used internally and never called with arguments that would invoke its
 * error handler (docs/continuum.md).
 * @since 0.3 (the declarations themselves since 0.1, in vertex/continuum.h)
 */
#ifndef VERTEX_CONTINUUM_FIT_H
#define VERTEX_CONTINUUM_FIT_H

#include <stddef.h>
#include "vertex/common.h"
#include "vertex/continuum.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ------------------------------------------------------------------ */
/* Fits (GSL multifit_nlinear, trust region / Levenberg-Marquardt)     */
/* ------------------------------------------------------------------ */

/**
 * @brief Parameters a fit can vary (fields of ::vx_continuum_model, and
 *        the beta of ::vx_continuum_reduced).
 * @since 0.1
 */
typedef enum vx_continuum_param {
  VX_PARAM_MU_S = 0,    /**< vx_continuum_model.mu_s */
  VX_PARAM_K1 = 1,      /**< vx_continuum_model.k1 */
  VX_PARAM_K3 = 2,      /**< vx_continuum_model.k3 */
  VX_PARAM_PSI = 3,     /**< vx_continuum_model.psi */
  VX_PARAM_LAMBDA0 = 4, /**< vx_continuum_model.lambda0, or vx_continuum_reduced.lambda0 in vx_continuum_fit_reduced() */
  VX_PARAM_ZETA = 5,    /**< vx_continuum_model.zeta */
  VX_PARAM_K2 = 6,      /**< vx_continuum_model.k2 */
  VX_PARAM_GAMMA0 = 7,  /**< vx_continuum_model.gamma0 */
  VX_PARAM_GAMMA1 = 8,  /**< vx_continuum_model.gamma1 */
  VX_PARAM_DELTA0 = 9,  /**< vx_continuum_model.delta0 */
  VX_PARAM_LAMBDA1 = 10, /**< vx_continuum_model.lambda1 */
  VX_PARAM_LAMBDA2 = 11, /**< vx_continuum_model.lambda2 */
  VX_PARAM_LAMBDA3 = 12, /**< vx_continuum_model.lambda3 */
  VX_PARAM_LAMBDA5 = 13, /**< vx_continuum_model.lambda5 */
  VX_PARAM_XI0 = 14,    /**< vx_continuum_model.xi0 */
  VX_PARAM_XI1 = 15,    /**< vx_continuum_model.xi1 */
  VX_PARAM_CHI0 = 16,   /**< vx_continuum_model.chi0 */
  VX_PARAM_BETA1 = 17,  /**< vx_continuum_reduced.beta1 */
  VX_PARAM_BETA2 = 18,  /**< vx_continuum_reduced.beta2 */
  VX_PARAM_BETA3 = 19,  /**< vx_continuum_reduced.beta3 */
  VX_PARAM_BETA4 = 20   /**< vx_continuum_reduced.beta4 */
} vx_continuum_param;

/** @brief Number of ::vx_continuum_param values. @since 0.1 */
#define VX_PARAM_COUNT 21

/** @brief Bit of parameter @p p in vx_continuum_fit_options.free_params. @since 0.1 */
#define VX_PARAM_BIT(p) (1UL << (unsigned)(p))

/** @brief Most parameters one fit can vary. @since 0.1 */
#define VX_FIT_MAX_PARAMS 8

/**
 * @brief Name of a parameter as in the paper ("mu_s", "k1", "beta2", ...).
 * @param[in] param Any value.
 * @return A static string, never NULL ("unknown" for other values).
 * @since 0.1
 */
VX_API const char *vx_continuum_param_name(vx_continuum_param param);

/**
 * @brief Options of the fit entry points.
 * @since 0.1
 */
typedef struct vx_continuum_fit_options {
  size_t struct_size;        /**< sizeof(vx_continuum_fit_options); set by vx_continuum_fit_options_init(). */
  unsigned long free_params; /**< OR of VX_PARAM_BIT(); 0 (default) means the entry point's default set
                                  (documented per entry point). Other parameters stay at their input values. */
  size_t max_iterations;     /**< Trust-region iterations. Default 200. >= 1. */
  double xtol;               /**< Step test |dx_i| <= xtol (|x_i| + xtol). Default 1e-10. > 0. */
  double gtol;               /**< Gradient test (GSL's scaled max |J^T f|). Default 1e-10. >= 0. */
  double step_tol;           /**< Also converged when the remaining Gauss-Newton step is shorter than
                                  step_tol standard errors (sqrt(g^T (J^T J)^-1 g), g = J^T f; scaled
                                  like std_error); this also decides whether a stall of the trust
                                  region (no cost decrease possible at round-off) is a minimum.
                                  Default 1e-3. >= 0. */
  const vx_continuum_integrate_options *integrate; /**< Integrator of vx_continuum_fit_series(); NULL = defaults with
                                              abs/rel tolerance 1e-11. Borrowed. */
} vx_continuum_fit_options;

/**
 * @brief Fill @p opts with the documented defaults.
 * @param[out] opts Options to initialise; NULL is ignored.
 * @since 0.1
 */
VX_API void vx_continuum_fit_options_init(vx_continuum_fit_options *opts);

/**
 * @brief Result of a fit.
 *
 * Residuals are (data - model) / uncertainty. When every residual has a
 * caller-given uncertainty the standard errors are sqrt(C_ii) with
 * C = (J^T J)^-1 (absolute uncertainties); otherwise (unit weights) they
 * are scaled by sqrt(reduced_chi2).
 * @since 0.1
 */
typedef struct vx_continuum_fit_result {
  size_t struct_size; /**< sizeof(vx_continuum_fit_result); set by the fit. */
  size_t n_params;    /**< Number of fitted parameters p. */
  vx_continuum_param param[VX_FIT_MAX_PARAMS]; /**< Which parameter each entry is (ascending enum order). */
  double value[VX_FIT_MAX_PARAMS];     /**< Fitted values. */
  double std_error[VX_FIT_MAX_PARAMS]; /**< Standard errors. */
  double covariance[VX_FIT_MAX_PARAMS][VX_FIT_MAX_PARAMS]; /**< Covariance of the values (same scaling as std_error). */
  size_t n_residuals; /**< Number of residuals n. */
  size_t dof;         /**< Degrees of freedom n - p. */
  double chi2;        /**< Sum of squared residuals. */
  double reduced_chi2; /**< chi2 / dof. */
  int errors_scaled;  /**< 1 if std_error was scaled by sqrt(reduced_chi2) (unit weights). */
  size_t iterations;  /**< Trust-region iterations taken. */
  size_t evaluations; /**< Model evaluations (residual vectors), including finite differences. */
} vx_continuum_fit_result;

/**
 * @brief One time series of a run (for vx_continuum_fit_series()).
 *
 * Any of the measured arrays may be NULL (that component is not fitted);
 * at least one must be given overall. Uncertainty arrays may be NULL
 * (unit weights). All arrays have @p count entries (borrowed).
 * @since 0.1
 */
typedef struct vx_continuum_series {
  size_t struct_size;          /**< sizeof(vx_continuum_series); set by vx_continuum_series_init(). */
  vx_continuum_schedule schedule;   /**< Rate protocol of the run. Default: pure shear, rate 0, always on. */
  vx_nematic q0;               /**< Elongation at t0. Default 0. */
  double t0;                   /**< Start time [tau]. Default 0. */
  size_t count;                /**< Number of samples. */
  const double *t;             /**< Sample times, non-decreasing, >= t0. */
  const double *q_xx;          /**< Measured Q_xx, or NULL. */
  const double *q_xy;          /**< Measured Q_xy, or NULL. */
  const double *q_xx_sigma;    /**< Uncertainty of q_xx (> 0), or NULL. */
  const double *q_xy_sigma;    /**< Uncertainty of q_xy (> 0), or NULL. */
  const double *stress_xx;     /**< Measured Sigma~_xx [K A0], or NULL. */
  const double *stress_xy;     /**< Measured Sigma~_xy [K A0], or NULL. */
  const double *stress_xx_sigma; /**< Uncertainty of stress_xx (> 0), or NULL. */
  const double *stress_xy_sigma; /**< Uncertainty of stress_xy (> 0), or NULL. */
} vx_continuum_series;

/**
 * @brief Fill @p series with the defaults (no data).
 * @param[out] series Struct to fill; NULL is ignored.
 * @since 0.1
 */
VX_API void vx_continuum_series_init(vx_continuum_series *series);

/**
 * @brief Fit a model to time series of elongation (and stress) by
 *        integrating it (vx_continuum_integrate()) for every series
 *        (paper Figs. 4 and 6: pure-shear runs, shear on then off).
 *
 * Default free set (free_params = 0): LINEAR k1; NONLINEAR k1, k3;
 * ANISOTROPIC_LINEAR k1, lambda0; plus mu_s when stress data are given
 * (and zeta for ANISOTROPIC_LINEAR). ANISOTROPIC_NONLINEAR has no default
 * set (its ten coefficients enter only through six combinations).
 *
 * @param[out]    result   Fit result; written on VX_OK and on
 *                         VX_ERR_NOT_CONVERGED (then value holds the last
 *                         iterate, with chi2 and counts; std_error and
 *                         covariance are 0); unchanged on other errors.
 * @param[in,out] model    Initial guess in; fitted values out on VX_OK only.
 * @param[in]     series   @p n_series pointers to series (borrowed).
 * @param[in]     n_series Number of series, >= 1.
 * @param[in]     opts     Options; NULL means defaults.
 * @return VX_OK; VX_ERR_INVALID_ARG for NULL pointers, bad model, series,
 *         data (non-finite, sigma <= 0, times), options, a free parameter
 *         the model kind does not have or the data cannot determine
 *         (mu_s without stress data), too many free parameters, or no more
 *         residuals than parameters (nothing changed); VX_ERR_NOT_CONVERGED
 *         if the trust region does not meet xtol/gtol within
 *         max_iterations, or stalls away from a minimum (the message says
 *         which); VX_ERR_NUMERIC if the initial guess cannot be integrated,
 *         a free parameter does not change the residuals at the initial
 *         guess, or the Jacobian at the solution is rank deficient (the
 *         message names the parameter the data do not determine);
 *         VX_ERR_NOMEM.
 * @since 0.1
 */
VX_API vx_status vx_continuum_fit_series(vx_continuum_fit_result *result, vx_continuum_model *model,
                                         const vx_continuum_series *const *series, size_t n_series,
                                         const vx_continuum_fit_options *opts);

/**
 * @brief Steady-state data: elongation at several rates (for
 *        vx_continuum_fit_steady()). Arrays have @p count entries
 *        (borrowed); q_xx or q_xy may be NULL (not fitted), not both.
 * @since 0.1
 */
typedef struct vx_continuum_steady_data {
  size_t struct_size;       /**< sizeof(vx_continuum_steady_data); set by vx_continuum_steady_data_init(). */
  vx_box_mode mode;         /**< VX_BOX_PURE_SHEAR or VX_BOX_SIMPLE_SHEAR. Default VX_BOX_SIMPLE_SHEAR. */
  size_t count;             /**< Number of points. */
  const double *v0;         /**< Imposed rates [1/tau]. */
  const double *psi;        /**< Polarity angle per point [rad], or NULL (the model's psi). */
  const double *q_xx;       /**< Measured Q_xx^ss, or NULL. */
  const double *q_xy;       /**< Measured Q_xy^ss, or NULL. */
  const double *q_xx_sigma; /**< Uncertainties (> 0), or NULL. */
  const double *q_xy_sigma; /**< Uncertainties (> 0), or NULL. */
} vx_continuum_steady_data;

/**
 * @brief Fill @p data with the defaults (no data, simple shear).
 * @param[out] data Struct to fill; NULL is ignored.
 * @since 0.1
 */
VX_API void vx_continuum_steady_data_init(vx_continuum_steady_data *data);

/**
 * @brief Fit a model's stable steady state (vx_continuum_steady_state())
 *        to steady-state elongations against rate (paper Fig. 5 / 8 and
 *        Table II: Q_xy^ss, Q_xx^ss under simple shear).
 *
 * Default free set: LINEAR k1; NONLINEAR k1, k3; ANISOTROPIC_LINEAR k1,
 * lambda0; ANISOTROPIC_NONLINEAR none (give free_params). Trial parameters
 * without a stable state are rejected by the trust region.
 *
 * @param[out]    result Fit result (as for vx_continuum_fit_series()).
 * @param[in,out] model  Initial guess in (must have a stable state at every
 *                       rate); fitted values out on VX_OK only.
 * @param[in]     data   Data (borrowed).
 * @param[in]     opts   Options; NULL means defaults.
 * @return VX_OK; VX_ERR_INVALID_ARG (as for vx_continuum_fit_series(); a
 *         stress parameter is never determined here);
 *         VX_ERR_NO_STABLE_STATE if the initial guess has no stable state
 *         at some rate; VX_ERR_NOT_CONVERGED; VX_ERR_NUMERIC; VX_ERR_NOMEM.
 * @since 0.1
 */
VX_API vx_status vx_continuum_fit_steady(vx_continuum_fit_result *result, vx_continuum_model *model,
                                         const vx_continuum_steady_data *data,
                                         const vx_continuum_fit_options *opts);

/**
 * @brief Anisotropic steady-state data (paper Fig. 7): norm and angle of
 *        Q^ss at pure-shear rates v0 and polarity angles psi. Arrays have
 *        @p count entries (borrowed); q or dphi may be NULL, not both.
 * @since 0.1
 */
typedef struct vx_continuum_reduced_data {
  size_t struct_size;       /**< sizeof(vx_continuum_reduced_data); set by vx_continuum_reduced_data_init(). */
  size_t count;             /**< Number of points. */
  const double *v0;         /**< Pure shear rates [1/tau]. */
  const double *psi;        /**< Polarity angles [rad]. */
  const double *q;          /**< Measured |Q^ss|, or NULL. */
  const double *dphi;       /**< Measured Phi^ss - psi [rad], or NULL. */
  const double *q_sigma;    /**< Uncertainties (> 0), or NULL. */
  const double *dphi_sigma; /**< Uncertainties (> 0) [rad], or NULL. */
} vx_continuum_reduced_data;

/**
 * @brief Fill @p data with the defaults (no data).
 * @param[out] data Struct to fill; NULL is ignored.
 * @since 0.1
 */
VX_API void vx_continuum_reduced_data_init(vx_continuum_reduced_data *data);

/**
 * @brief Fit the reduced anisotropic model (Eq. D30) to steady-state
 *        norms and angles (paper Fig. 7, Table III).
 *
 * Default free set: beta1, beta2, beta3, beta4, lambda0 (VX_PARAM_BETA1..4,
 * VX_PARAM_LAMBDA0); only these may be free.
 *
 * @param[out]    result  Fit result (as for vx_continuum_fit_series()).
 * @param[in,out] reduced Initial guess in; fitted values out on VX_OK only.
 * @param[in]     data    Data (borrowed).
 * @param[in]     opts    Options (integrate is ignored); NULL means defaults.
 * @return VX_OK; VX_ERR_INVALID_ARG; VX_ERR_NO_STABLE_STATE if the initial
 *         guess has no stable state at some point; VX_ERR_NOT_CONVERGED;
 *         VX_ERR_NUMERIC; VX_ERR_NOMEM (as for vx_continuum_fit_steady()).
 * @since 0.1
 */
VX_API vx_status vx_continuum_fit_reduced(vx_continuum_fit_result *result, vx_continuum_reduced *reduced,
                                          const vx_continuum_reduced_data *data,
                                          const vx_continuum_fit_options *opts);

/**
 * @brief Stress-magnitude data (paper Fig. 9, and Fig. 5B): |Sigma~^ss|
 *        with the norm |Q^ss| and angle Phi^ss - psi of the elongation it
 *        belongs to. Arrays have @p count entries (borrowed).
 * @since 0.1
 */
typedef struct vx_continuum_stress_data {
  size_t struct_size;         /**< sizeof(vx_continuum_stress_data); set by vx_continuum_stress_data_init(). */
  size_t count;               /**< Number of points. */
  const double *q;            /**< |Q^ss| (>= 0). */
  const double *dphi;         /**< Phi^ss - psi [rad], or NULL (all 0). */
  const double *stress;       /**< Measured |Sigma~^ss| [K A0]. */
  const double *stress_sigma; /**< Uncertainties (> 0), or NULL. */
} vx_continuum_stress_data;

/**
 * @brief Fill @p data with the defaults (no data).
 * @param[out] data Struct to fill; NULL is ignored.
 * @since 0.1
 */
VX_API void vx_continuum_stress_data_init(vx_continuum_stress_data *data);

/**
 * @brief Fit the stress-magnitude law vx_continuum_stress_magnitude()
 *        (Eq. D35) to stress data (paper Fig. 9: xi0, xi1, chi0 at the
 *        isotropic mu_s; with an isotropic model and dphi = NULL, the
 *        slope mu_s of |Sigma~| against |Q| through the origin, Fig. 5B).
 *
 * Default free set: ANISOTROPIC_NONLINEAR xi0, xi1, chi0 (mu_s fixed, as in
 * Table III); ANISOTROPIC_LINEAR mu_s, zeta; isotropic kinds mu_s. Only
 * mu_s, zeta, xi0, xi1, chi0 may be free.
 *
 * @param[out]    result Fit result (as for vx_continuum_fit_series()).
 * @param[in,out] model  Initial guess in; fitted values out on VX_OK only.
 * @param[in]     data   Data (borrowed).
 * @param[in]     opts   Options (integrate is ignored); NULL means defaults.
 * @return VX_OK; VX_ERR_INVALID_ARG; VX_ERR_NOT_CONVERGED; VX_ERR_NUMERIC;
 *         VX_ERR_NOMEM (as for vx_continuum_fit_series()).
 * @since 0.1
 */
VX_API vx_status vx_continuum_fit_stress(vx_continuum_fit_result *result, vx_continuum_model *model,
                                         const vx_continuum_stress_data *data,
                                         const vx_continuum_fit_options *opts);

#ifdef __cplusplus
}
#endif
#endif
