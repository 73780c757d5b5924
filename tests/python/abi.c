/* abi.c: the layout of every public struct, the value of every enumerator
 * and of the numeric macros the Python bindings mirror, printed for the
 * Python test suite (tests/python/test_abi.py compares them with the ctypes
 * structures of python/vertex/_ffi.py and the enums of vertex/enums.py).
 *
 * Lines: "struct NAME SIZE", "field NAME.FIELD OFFSET SIZE",
 * "enum NAME VALUE", "const NAME VALUE" (doubles as %a). */
#include <stddef.h>
#include <stdio.h>

#include <vertex.h>

#define S(T) printf("struct %s %zu\n", #T, sizeof(T))
#define F(T, f) printf("field %s.%s %zu %zu\n", #T, #f, offsetof(T, f), sizeof(((T *)0)->f))
#define E(v) printf("enum %s %ld\n", #v, (long)(v))
#define C(v) printf("const %s %a\n", #v, (double)(v))

int main(void)
{
  S(vx_nematic);
  F(vx_nematic, xx); F(vx_nematic, xy);
  S(vx_tensor);
  F(vx_tensor, xx); F(vx_tensor, xy); F(vx_tensor, yx); F(vx_tensor, yy);
  S(vx_random);
  F(vx_random, uniform); F(vx_random, gaussian); F(vx_random, ctx);
  S(vx_mechanics);
  F(vx_mechanics, struct_size); F(vx_mechanics, K); F(vx_mechanics, A0); F(vx_mechanics, Gamma);
  F(vx_mechanics, Lambda0); F(vx_mechanics, Sigma_a); F(vx_mechanics, psi);
  S(vx_polygon_options);
  F(vx_polygon_options, struct_size); F(vx_polygon_options, edge_shift);
  F(vx_polygon_options, tension); F(vx_polygon_options, cell_K); F(vx_polygon_options, cell_A0);
  F(vx_polygon_options, cell_Gamma); F(vx_polygon_options, merge_tolerance);
  S(vx_solver_options);
  F(vx_solver_options, struct_size); F(vx_solver_options, method);
  F(vx_solver_options, force_tolerance); F(vx_solver_options, max_iterations);
  F(vx_solver_options, ordering); F(vx_solver_options, reuse_ordering);
  F(vx_solver_options, saddle_check); F(vx_solver_options, fire_dt);
  F(vx_solver_options, fire_dt_max); F(vx_solver_options, lagged_factor);
  F(vx_solver_options, max_pcg_iterations); F(vx_solver_options, stop_bond_length);
  S(vx_relax_stats);
  F(vx_relax_stats, struct_size); F(vx_relax_stats, iterations);
  F(vx_relax_stats, factorizations); F(vx_relax_stats, pcg_iterations);
  F(vx_relax_stats, analyses); F(vx_relax_stats, fallbacks); F(vx_relax_stats, max_force);
  F(vx_relax_stats, energy); F(vx_relax_stats, seconds); F(vx_relax_stats, seconds_assembly);
  F(vx_relax_stats, seconds_analysis); F(vx_relax_stats, seconds_factorize);
  F(vx_relax_stats, seconds_solve); F(vx_relax_stats, short_bond);
  S(vx_topology_options);
  F(vx_topology_options, struct_size); F(vx_topology_options, l_t1);
  F(vx_topology_options, l_new); F(vx_topology_options, a_min);
  F(vx_topology_options, constant_cell_number); F(vx_topology_options, lambda0);
  F(vx_topology_options, delta_lambda);
  S(vx_event);
  F(vx_event, type); F(vx_event, time); F(vx_event, cells_before); F(vx_event, cells_after);
  F(vx_event, vertices_before); F(vx_event, vertices_after); F(vx_event, position);
  F(vx_event, ring_size); F(vx_event, ring_cut); F(vx_event, ring);
  S(vx_event_counts);
  F(vx_event_counts, t1); F(vx_event_counts, t1_reverted); F(vx_event_counts, extrusions);
  F(vx_event_counts, divisions); F(vx_event_counts, merges); F(vx_event_counts, splits);
  S(vx_protocol_options);
  F(vx_protocol_options, struct_size); F(vx_protocol_options, dt); F(vx_protocol_options, tau);
  F(vx_protocol_options, delta_lambda); F(vx_protocol_options, lambda0);
  F(vx_protocol_options, seed); F(vx_protocol_options, topology); F(vx_protocol_options, topo);
  F(vx_protocol_options, solver); F(vx_protocol_options, record_interval);
  F(vx_protocol_options, max_substep_depth); F(vx_protocol_options, max_topology_rounds);
  F(vx_protocol_options, dynamics); F(vx_protocol_options, friction);
  F(vx_protocol_options, integrator_dt);
  F(vx_protocol_options, global_interval);
  F(vx_protocol_options, local_bond_length);
  F(vx_protocol_options, local_cell_area);
  F(vx_protocol_options, stationary_tensions);
  S(vx_observables);
  F(vx_observables, struct_size);
  F(vx_observables, time); F(vx_observables, step); F(vx_observables, lx); F(vx_observables, ly);
  F(vx_observables, skew); F(vx_observables, rho); F(vx_observables, gamma);
  F(vx_observables, energy); F(vx_observables, stress); F(vx_observables, shear_stress);
  F(vx_observables, counts); F(vx_observables, solver); F(vx_observables, substeps);
  F(vx_observables, relaxations); F(vx_observables, mean_area);
  F(vx_observables, mean_perimeter); F(vx_observables, mean_shape_index);
  F(vx_observables, mean_cell_elongation);
  F(vx_observables, balanced);
  S(vx_analyser_options);
  F(vx_analyser_options, struct_size); F(vx_analyser_options, integration);
  F(vx_analyser_options, gauss_points); F(vx_analyser_options, substeps);
  F(vx_analyser_options, frame_substeps); F(vx_analyser_options, fine_strain);
  F(vx_analyser_options, max_fine_substeps);
  S(vx_shear_decomposition);
  F(vx_shear_decomposition, struct_size);
  F(vx_shear_decomposition, time); F(vx_shear_decomposition, total);
  F(vx_shear_decomposition, elongation); F(vx_shear_decomposition, t1);
  F(vx_shear_decomposition, division); F(vx_shear_decomposition, extrusion);
  F(vx_shear_decomposition, correlation); F(vx_shear_decomposition, rotation_elongation);
  F(vx_shear_decomposition, growth_elongation); F(vx_shear_decomposition, corotation);
  F(vx_shear_decomposition, mean_elongation); F(vx_shear_decomposition, mean_area);
  F(vx_shear_decomposition, rotation); F(vx_shear_decomposition, residual);
  F(vx_shear_decomposition, inverted_shear);
  S(vx_analyser_stats);
  F(vx_analyser_stats, struct_size);
  F(vx_analyser_stats, continuous_updates); F(vx_analyser_stats, t1_updates);
  F(vx_analyser_stats, extrusion_updates); F(vx_analyser_stats, division_updates);
  F(vx_analyser_stats, mixed_updates); F(vx_analyser_stats, rollbacks);
  F(vx_analyser_stats, rebases); F(vx_analyser_stats, inverted);
  F(vx_analyser_stats, max_inverted); F(vx_analyser_stats, triangles);
  S(vx_triangle);
  F(vx_triangle, corners); F(vx_triangle, area); F(vx_triangle, q); F(vx_triangle, theta);
  F(vx_triangle, owner); F(vx_triangle, corner_id);
  S(vx_vtk_series_options);
  F(vx_vtk_series_options, struct_size); F(vx_vtk_series_options, interval);
  F(vx_vtk_series_options, fields); F(vx_vtk_series_options, write_start);
  S(vx_continuum_model);
  F(vx_continuum_model, struct_size); F(vx_continuum_model, kind); F(vx_continuum_model, mu_s);
  F(vx_continuum_model, k1); F(vx_continuum_model, k3); F(vx_continuum_model, psi);
  F(vx_continuum_model, lambda0); F(vx_continuum_model, zeta); F(vx_continuum_model, k2);
  F(vx_continuum_model, gamma0); F(vx_continuum_model, gamma1); F(vx_continuum_model, delta0);
  F(vx_continuum_model, lambda1); F(vx_continuum_model, lambda2); F(vx_continuum_model, lambda3);
  F(vx_continuum_model, lambda5); F(vx_continuum_model, xi0); F(vx_continuum_model, xi1);
  F(vx_continuum_model, chi0);
  S(vx_continuum_root);
  F(vx_continuum_root, q); F(vx_continuum_root, eig_re); F(vx_continuum_root, eig_im);
  F(vx_continuum_root, stable);
  S(vx_continuum_roots);
  F(vx_continuum_roots, struct_size); F(vx_continuum_roots, count); F(vx_continuum_roots, root);
  F(vx_continuum_roots, n_stable); F(vx_continuum_roots, selected);
  S(vx_continuum_reduced);
  F(vx_continuum_reduced, struct_size); F(vx_continuum_reduced, beta1);
  F(vx_continuum_reduced, beta2); F(vx_continuum_reduced, beta3); F(vx_continuum_reduced, beta4);
  F(vx_continuum_reduced, lambda0);
  S(vx_continuum_schedule);
  F(vx_continuum_schedule, mode); F(vx_continuum_schedule, rate); F(vx_continuum_schedule, t_on);
  F(vx_continuum_schedule, t_off); F(vx_continuum_schedule, rate_fn);
  F(vx_continuum_schedule, user);
  S(vx_continuum_integrate_options);
  F(vx_continuum_integrate_options, struct_size);
  F(vx_continuum_integrate_options, abs_tolerance);
  F(vx_continuum_integrate_options, rel_tolerance);
  F(vx_continuum_integrate_options, initial_step); F(vx_continuum_integrate_options, max_steps);
  F(vx_continuum_integrate_options, max_norm);
  S(vx_continuum_fit_options);
  F(vx_continuum_fit_options, struct_size); F(vx_continuum_fit_options, free_params);
  F(vx_continuum_fit_options, max_iterations); F(vx_continuum_fit_options, xtol);
  F(vx_continuum_fit_options, gtol); F(vx_continuum_fit_options, step_tol);
  F(vx_continuum_fit_options, integrate);
  S(vx_continuum_fit_result);
  F(vx_continuum_fit_result, struct_size); F(vx_continuum_fit_result, n_params);
  F(vx_continuum_fit_result, param); F(vx_continuum_fit_result, value);
  F(vx_continuum_fit_result, std_error); F(vx_continuum_fit_result, covariance);
  F(vx_continuum_fit_result, n_residuals); F(vx_continuum_fit_result, dof);
  F(vx_continuum_fit_result, chi2); F(vx_continuum_fit_result, reduced_chi2);
  F(vx_continuum_fit_result, errors_scaled); F(vx_continuum_fit_result, iterations);
  F(vx_continuum_fit_result, evaluations);
  S(vx_continuum_series);
  F(vx_continuum_series, struct_size); F(vx_continuum_series, schedule);
  F(vx_continuum_series, q0); F(vx_continuum_series, t0); F(vx_continuum_series, count);
  F(vx_continuum_series, t); F(vx_continuum_series, q_xx); F(vx_continuum_series, q_xy);
  F(vx_continuum_series, q_xx_sigma); F(vx_continuum_series, q_xy_sigma);
  F(vx_continuum_series, stress_xx); F(vx_continuum_series, stress_xy);
  F(vx_continuum_series, stress_xx_sigma); F(vx_continuum_series, stress_xy_sigma);
  S(vx_continuum_steady_data);
  F(vx_continuum_steady_data, struct_size); F(vx_continuum_steady_data, mode);
  F(vx_continuum_steady_data, count); F(vx_continuum_steady_data, v0);
  F(vx_continuum_steady_data, psi); F(vx_continuum_steady_data, q_xx);
  F(vx_continuum_steady_data, q_xy); F(vx_continuum_steady_data, q_xx_sigma);
  F(vx_continuum_steady_data, q_xy_sigma);
  S(vx_continuum_reduced_data);
  F(vx_continuum_reduced_data, struct_size); F(vx_continuum_reduced_data, count);
  F(vx_continuum_reduced_data, v0); F(vx_continuum_reduced_data, psi);
  F(vx_continuum_reduced_data, q); F(vx_continuum_reduced_data, dphi);
  F(vx_continuum_reduced_data, q_sigma); F(vx_continuum_reduced_data, dphi_sigma);
  S(vx_continuum_stress_data);
  F(vx_continuum_stress_data, struct_size); F(vx_continuum_stress_data, count);
  F(vx_continuum_stress_data, q); F(vx_continuum_stress_data, dphi);
  F(vx_continuum_stress_data, stress); F(vx_continuum_stress_data, stress_sigma);

  E(VX_OK); E(VX_ERR_NOMEM); E(VX_ERR_INVALID_ARG); E(VX_ERR_TOPOLOGY);
  E(VX_ERR_NOT_CONVERGED); E(VX_ERR_NUMERIC); E(VX_ERR_IO); E(VX_ERR_FORMAT);
  E(VX_ERR_VERSION); E(VX_ERR_NO_STABLE_STATE); E(VX_ERR_UNSUPPORTED);
  E(VX_BOX_FIXED); E(VX_BOX_PURE_SHEAR); E(VX_BOX_SIMPLE_SHEAR);
  E(VX_METHOD_NEWTON); E(VX_METHOD_FIRE); E(VX_METHOD_BFGS); E(VX_METHOD_CG);
  E(VX_METHOD_FIRE2);
  E(VX_ORDERING_AUTO); E(VX_ORDERING_AMD); E(VX_ORDERING_METIS); E(VX_ORDERING_NATURAL);
  E(VX_FALLBACK_SHIFT); E(VX_FALLBACK_FIRE); E(VX_FALLBACK_SADDLE); E(VX_FALLBACK_ROUNDOFF);
  E(VX_FALLBACK_GAUSS_NEWTON);
  E(VX_DYNAMICS_QUASISTATIC); E(VX_DYNAMICS_OVERDAMPED);
  E(VX_PHASE_START); E(VX_PHASE_RELAXED); E(VX_PHASE_TOPOLOGY); E(VX_PHASE_STEP_END);
  E(VX_PHASE_RETRY);
  E(VX_EVENT_T1); E(VX_EVENT_T1_REVERTED); E(VX_EVENT_EXTRUSION); E(VX_EVENT_DIVISION);
  E(VX_EVENT_MERGE); E(VX_EVENT_SPLIT);
  E(VX_EVENT_CLASS_EXTRUSION); E(VX_EVENT_CLASS_T1); E(VX_EVENT_CLASS_DIVISION);
  E(VX_TRIANGULATION_DUAL); E(VX_TRIANGULATION_SUBCELLULAR);
  E(VX_INTEGRATION_GAUSS); E(VX_INTEGRATION_FIRST_ORDER);
  E(VX_REARRANGEMENT_T1); E(VX_REARRANGEMENT_EXTRUSION); E(VX_REARRANGEMENT_DIVISION);
  E(VX_VTK_AREA); E(VX_VTK_PERIMETER); E(VX_VTK_SHAPE_INDEX); E(VX_VTK_ELONGATION);
  E(VX_VTK_SIDES); E(VX_VTK_CELL_ID); E(VX_VTK_BONDS); E(VX_VTK_ALL);
  E(VX_MODEL_LINEAR); E(VX_MODEL_NONLINEAR); E(VX_MODEL_ANISOTROPIC_LINEAR);
  E(VX_MODEL_ANISOTROPIC_NONLINEAR);
  E(VX_PARAM_MU_S); E(VX_PARAM_K1); E(VX_PARAM_K3); E(VX_PARAM_PSI); E(VX_PARAM_LAMBDA0);
  E(VX_PARAM_ZETA); E(VX_PARAM_K2); E(VX_PARAM_GAMMA0); E(VX_PARAM_GAMMA1); E(VX_PARAM_DELTA0);
  E(VX_PARAM_LAMBDA1); E(VX_PARAM_LAMBDA2); E(VX_PARAM_LAMBDA3); E(VX_PARAM_LAMBDA5);
  E(VX_PARAM_XI0); E(VX_PARAM_XI1); E(VX_PARAM_CHI0); E(VX_PARAM_BETA1); E(VX_PARAM_BETA2);
  E(VX_PARAM_BETA3); E(VX_PARAM_BETA4);

  C(VX_TABLE1_K); C(VX_TABLE1_A0); C(VX_TABLE1_GAMMA); C(VX_TABLE1_LAMBDA0);
  C(VX_TABLE1_DELTA_LAMBDA); C(VX_TABLE1_SIGMA_A); C(VX_TABLE1_DT); C(VX_TABLE1_TAU);
  C(VX_EVENT_RING_MAX); C(VX_CONTINUUM_MAX_ROOTS); C(VX_FIT_MAX_PARAMS); C(VX_PARAM_COUNT);
  C(VX_VERSION_MAJOR); C(VX_VERSION_MINOR); C(VX_VERSION_PATCH);
  return 0;
}
