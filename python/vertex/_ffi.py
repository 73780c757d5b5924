"""The C boundary: loading libvertex, the ctypes mirrors of the public
structs, and the prototypes of every public function.

Nothing here is public API; the modules of the package use ``lib`` (the
prototyped functions), the ``Vx*`` structures and ``check``. Layouts follow
include/vertex/*.h field by field; tests/python/abi.c prints the C sizes and
offsets and the test suite compares them with these mirrors.
"""
import ctypes
import ctypes.util
import os
from ctypes import (CFUNCTYPE, POINTER, Structure, c_char_p, c_double, c_int, c_long, c_size_t,
                    c_uint, c_ulong, c_void_p)

from . import errors

__all__ = ["lib", "check", "library_path"]


def _find_library():
    """Path of libvertex.so: $VERTEX_LIBRARY (the build tree sets it), the
    library installed next to this package (_paths.py, written by meson
    install; the relative location is tried first so that a DESTDIR or a
    moved prefix still works), then the dynamic loader's search."""
    env = os.environ.get("VERTEX_LIBRARY")
    if env:
        return env
    try:
        from . import _paths  # generated at install time
    except ImportError:
        _paths = None
    if _paths is not None:
        here = os.path.dirname(os.path.abspath(__file__))
        rel = os.path.relpath(_paths.LIBDIR, os.path.join(_paths.PYTHONDIR, "vertex"))
        for cand in (os.path.normpath(os.path.join(here, rel, _paths.SONAME)),
                     os.path.join(_paths.LIBDIR, _paths.SONAME)):
            if os.path.exists(cand):
                return cand
    return ctypes.util.find_library("vertex") or "libvertex.so.1"


library_path = _find_library()
try:
    _dll = ctypes.CDLL(library_path)
except OSError as exc:  # pragma: no cover - depends on the installation
    raise ImportError(
        "vertex: cannot load the libvertex shared library (%s): %s. Install libvertex "
        "(meson install) or set VERTEX_LIBRARY to the path of libvertex.so." %
        (library_path, exc)) from exc

# ----------------------------------------------------------------------------
# value types (vertex/common.h)

class VxNematic(Structure):
    _fields_ = [("xx", c_double), ("xy", c_double)]


class VxTensor(Structure):
    _fields_ = [("xx", c_double), ("xy", c_double), ("yx", c_double), ("yy", c_double)]


UNIFORM_FN = CFUNCTYPE(c_double, c_void_p)
GAUSSIAN_FN = CFUNCTYPE(c_double, c_void_p)


class VxRandom(Structure):
    _fields_ = [("uniform", UNIFORM_FN), ("gaussian", GAUSSIAN_FN), ("ctx", c_void_p)]

# ----------------------------------------------------------------------------
# vertex/network.h

class VxMechanics(Structure):
    _fields_ = [("struct_size", c_size_t), ("K", c_double), ("A0", c_double),
                ("Gamma", c_double), ("Lambda0", c_double), ("Sigma_a", c_double),
                ("psi", c_double)]


class VxPolygonOptions(Structure):
    _fields_ = [("struct_size", c_size_t), ("edge_shift", POINTER(c_int)),
                ("tension", POINTER(c_double)), ("cell_K", POINTER(c_double)),
                ("cell_A0", POINTER(c_double)), ("cell_Gamma", POINTER(c_double)),
                ("merge_tolerance", c_double)]

# ----------------------------------------------------------------------------
# vertex/solver.h

class VxSolverOptions(Structure):
    _fields_ = [("struct_size", c_size_t), ("method", c_int), ("force_tolerance", c_double),
                ("max_iterations", c_int), ("ordering", c_int), ("reuse_ordering", c_int),
                ("saddle_check", c_int), ("fire_dt", c_double), ("fire_dt_max", c_double),
                ("lagged_factor", c_int), ("max_pcg_iterations", c_int),
                ("stop_bond_length", c_double)]


class VxRelaxStats(Structure):
    _fields_ = [("struct_size", c_size_t), ("iterations", c_int), ("factorizations", c_int),
                ("pcg_iterations", c_int), ("analyses", c_int), ("fallbacks", c_int),
                ("max_force", c_double), ("energy", c_double), ("seconds", c_double),
                ("seconds_assembly", c_double), ("seconds_analysis", c_double),
                ("seconds_factorize", c_double), ("seconds_solve", c_double),
                ("short_bond", c_long)]

# ----------------------------------------------------------------------------
# vertex/topology.h

EVENT_RING_MAX = 32


class VxTopologyOptions(Structure):
    _fields_ = [("struct_size", c_size_t), ("l_t1", c_double), ("l_new", c_double),
                ("a_min", c_double), ("constant_cell_number", c_int), ("lambda0", c_double),
                ("delta_lambda", c_double)]


class VxEvent(Structure):
    _fields_ = [("type", c_int), ("time", c_double), ("cells_before", c_long * 2),
                ("cells_after", c_long * 2), ("vertices_before", c_long * 2),
                ("vertices_after", c_long * 2), ("position", c_double * 2),
                ("ring_size", c_size_t), ("ring_cut", c_size_t),
                ("ring", c_long * EVENT_RING_MAX)]


class VxEventCounts(Structure):
    _fields_ = [("t1", c_size_t), ("t1_reverted", c_size_t), ("extrusions", c_size_t),
                ("divisions", c_size_t), ("merges", c_size_t), ("splits", c_size_t)]


TOPOLOGY_CLASS_FN = CFUNCTYPE(c_int, c_void_p, c_void_p, c_int, c_size_t, c_size_t)

# ----------------------------------------------------------------------------
# vertex/protocol.h

class VxProtocolOptions(Structure):
    _fields_ = [("struct_size", c_size_t), ("dt", c_double), ("tau", c_double),
                ("delta_lambda", c_double), ("lambda0", c_double), ("seed", c_ulong),
                ("topology", c_int),
                # pointers since 0.3 (NULL: the defaults; read at vx_protocol_create)
                ("topo", POINTER(VxTopologyOptions)), ("solver", POINTER(VxSolverOptions)),
                ("record_interval", c_int), ("max_substep_depth", c_int),
                ("max_topology_rounds", c_int), ("dynamics", c_int), ("friction", c_double),
                ("integrator_dt", c_double),
                # since 0.3
                ("global_interval", c_int), ("local_bond_length", c_double),
                ("local_cell_area", c_double), ("stationary_tensions", c_int)]


class VxObservables(Structure):
    _fields_ = [("struct_size", c_size_t),
                ("time", c_double), ("step", c_long), ("lx", c_double), ("ly", c_double),
                ("skew", c_double), ("rho", c_double), ("gamma", c_double),
                ("energy", c_double), ("stress", VxTensor), ("shear_stress", VxNematic),
                ("counts", VxEventCounts), ("solver", VxRelaxStats), ("substeps", c_int),
                ("relaxations", c_int), ("mean_area", c_double), ("mean_perimeter", c_double),
                ("mean_shape_index", c_double), ("mean_cell_elongation", VxNematic),
                ("balanced", c_int)]


OBSERVER_FN = CFUNCTYPE(c_int, c_void_p, c_void_p, c_int, POINTER(VxObservables))
SCHEDULE_FN = CFUNCTYPE(c_int, c_void_p, c_double, POINTER(c_int), POINTER(c_double))

# ----------------------------------------------------------------------------
# vertex/triangulation.h

class VxAnalyserOptions(Structure):
    _fields_ = [("struct_size", c_size_t), ("integration", c_int), ("gauss_points", c_int),
                ("substeps", c_int), ("frame_substeps", c_int), ("fine_strain", c_double),
                ("max_fine_substeps", c_int)]


class VxShearDecomposition(Structure):
    _fields_ = [("struct_size", c_size_t), ("time", c_double), ("total", VxNematic), ("elongation", VxNematic),
                ("t1", VxNematic), ("division", VxNematic), ("extrusion", VxNematic),
                ("correlation", VxNematic), ("rotation_elongation", VxNematic),
                ("growth_elongation", VxNematic), ("corotation", VxNematic),
                ("mean_elongation", VxNematic), ("mean_area", c_double),
                ("rotation", c_double), ("residual", VxNematic), ("inverted_shear", VxNematic)]


class VxAnalyserStats(Structure):
    _fields_ = [(name, c_size_t) for name in (
        "struct_size", "continuous_updates", "t1_updates", "extrusion_updates", "division_updates",
        "mixed_updates", "rollbacks", "rebases", "inverted", "max_inverted", "triangles")]


class VxTriangle(Structure):
    _fields_ = [("corners", c_double * 6), ("area", c_double), ("q", VxNematic),
                ("theta", c_double), ("owner", c_long), ("corner_id", c_long * 3)]

# ----------------------------------------------------------------------------
# vertex/vtk.h

class VxVtkSeriesOptions(Structure):
    _fields_ = [("struct_size", c_size_t), ("interval", c_long), ("fields", c_uint),
                ("write_start", c_int)]

# ----------------------------------------------------------------------------
# vertex/continuum.h

CONTINUUM_MAX_ROOTS = 4
FIT_MAX_PARAMS = 8
PARAM_COUNT = 21

_MODEL_PARAMS = ("mu_s", "k1", "k3", "psi", "lambda0", "zeta", "k2", "gamma0", "gamma1",
                 "delta0", "lambda1", "lambda2", "lambda3", "lambda5", "xi0", "xi1", "chi0")


class VxContinuumModel(Structure):
    _fields_ = [("struct_size", c_size_t), ("kind", c_int)] + [(n, c_double)
                                                                 for n in _MODEL_PARAMS]


class VxContinuumRoot(Structure):
    _fields_ = [("q", VxNematic), ("eig_re", c_double * 2), ("eig_im", c_double * 2),
                ("stable", c_int)]


class VxContinuumRoots(Structure):
    _fields_ = [("struct_size", c_size_t), ("count", c_size_t),
                ("root", VxContinuumRoot * CONTINUUM_MAX_ROOTS), ("n_stable", c_size_t),
                ("selected", c_size_t)]


class VxContinuumReduced(Structure):
    _fields_ = [("struct_size", c_size_t), ("beta1", c_double), ("beta2", c_double),
                ("beta3", c_double), ("beta4", c_double), ("lambda0", c_double)]


RATE_FN = CFUNCTYPE(c_double, c_double, c_void_p)


class VxContinuumSchedule(Structure):
    _fields_ = [("mode", c_int), ("rate", c_double), ("t_on", c_double), ("t_off", c_double),
                ("rate_fn", RATE_FN), ("user", c_void_p)]


class VxContinuumIntegrateOptions(Structure):
    _fields_ = [("struct_size", c_size_t), ("abs_tolerance", c_double),
                ("rel_tolerance", c_double), ("initial_step", c_double),
                ("max_steps", c_size_t), ("max_norm", c_double)]


class VxContinuumFitOptions(Structure):
    _fields_ = [("struct_size", c_size_t), ("free_params", c_ulong),
                ("max_iterations", c_size_t), ("xtol", c_double), ("gtol", c_double),
                ("step_tol", c_double), ("integrate", POINTER(VxContinuumIntegrateOptions))]


class VxContinuumFitResult(Structure):
    _fields_ = [("struct_size", c_size_t), ("n_params", c_size_t),
                ("param", c_int * FIT_MAX_PARAMS), ("value", c_double * FIT_MAX_PARAMS),
                ("std_error", c_double * FIT_MAX_PARAMS),
                ("covariance", (c_double * FIT_MAX_PARAMS) * FIT_MAX_PARAMS),
                ("n_residuals", c_size_t), ("dof", c_size_t), ("chi2", c_double),
                ("reduced_chi2", c_double), ("errors_scaled", c_int),
                ("iterations", c_size_t), ("evaluations", c_size_t)]


_PD = POINTER(c_double)


class VxContinuumSeries(Structure):
    _fields_ = [("struct_size", c_size_t), ("schedule", VxContinuumSchedule),
                ("q0", VxNematic), ("t0", c_double), ("count", c_size_t), ("t", _PD),
                ("q_xx", _PD), ("q_xy", _PD), ("q_xx_sigma", _PD), ("q_xy_sigma", _PD),
                ("stress_xx", _PD), ("stress_xy", _PD), ("stress_xx_sigma", _PD),
                ("stress_xy_sigma", _PD)]


class VxContinuumSteadyData(Structure):
    _fields_ = [("struct_size", c_size_t), ("mode", c_int), ("count", c_size_t), ("v0", _PD),
                ("psi", _PD), ("q_xx", _PD), ("q_xy", _PD), ("q_xx_sigma", _PD),
                ("q_xy_sigma", _PD)]


class VxContinuumReducedData(Structure):
    _fields_ = [("struct_size", c_size_t), ("count", c_size_t), ("v0", _PD), ("psi", _PD),
                ("q", _PD), ("dphi", _PD), ("q_sigma", _PD), ("dphi_sigma", _PD)]


class VxContinuumStressData(Structure):
    _fields_ = [("struct_size", c_size_t), ("count", c_size_t), ("q", _PD), ("dphi", _PD),
                ("stress", _PD), ("stress_sigma", _PD)]


# Every struct mirrored here, by its C name (the ABI test walks this table).
STRUCTS = {
    "vx_nematic": VxNematic, "vx_tensor": VxTensor, "vx_random": VxRandom,
    "vx_mechanics": VxMechanics, "vx_polygon_options": VxPolygonOptions,
    "vx_solver_options": VxSolverOptions, "vx_relax_stats": VxRelaxStats,
    "vx_topology_options": VxTopologyOptions, "vx_event": VxEvent,
    "vx_event_counts": VxEventCounts, "vx_protocol_options": VxProtocolOptions,
    "vx_observables": VxObservables, "vx_analyser_options": VxAnalyserOptions,
    "vx_shear_decomposition": VxShearDecomposition, "vx_analyser_stats": VxAnalyserStats,
    "vx_triangle": VxTriangle, "vx_vtk_series_options": VxVtkSeriesOptions,
    "vx_continuum_model": VxContinuumModel, "vx_continuum_root": VxContinuumRoot,
    "vx_continuum_roots": VxContinuumRoots, "vx_continuum_reduced": VxContinuumReduced,
    "vx_continuum_schedule": VxContinuumSchedule,
    "vx_continuum_integrate_options": VxContinuumIntegrateOptions,
    "vx_continuum_fit_options": VxContinuumFitOptions,
    "vx_continuum_fit_result": VxContinuumFitResult, "vx_continuum_series": VxContinuumSeries,
    "vx_continuum_steady_data": VxContinuumSteadyData,
    "vx_continuum_reduced_data": VxContinuumReducedData,
    "vx_continuum_stress_data": VxContinuumStressData,
}

# ----------------------------------------------------------------------------
# prototypes: name -> (restype, argtypes). Handles are void pointers.

_P = c_void_p        # any opaque handle
_PP = POINTER(c_void_p)  # handle out-parameter
_S = c_int           # vx_status
_PS = POINTER(c_size_t)
_PI = POINTER(c_int)
_PL = POINTER(c_long)
_NEM = VxNematic
_PNEM = POINTER(VxNematic)
_PTEN = POINTER(VxTensor)
_PMODEL = POINTER(VxContinuumModel)
_PFITR = POINTER(VxContinuumFitResult)
_PFITO = POINTER(VxContinuumFitOptions)

PROTOTYPES = {
    # common.h, version.h
    "vx_status_string": (c_char_p, [c_int]),
    "vx_last_error": (c_char_p, []),
    "vx_box_mode_name": (c_char_p, [c_int]),
    "vx_version": (c_char_p, []),
    # network.h
    "vx_mechanics_init": (None, [POINTER(VxMechanics)]),
    "vx_network_create_hexagonal": (_S, [_PP, c_int, c_int, POINTER(VxMechanics)]),
    "vx_network_clone": (_S, [_PP, _P]),
    "vx_network_destroy": (None, [_P]),
    "vx_network_vertex_count": (c_size_t, [_P]),
    "vx_network_cell_count": (c_size_t, [_P]),
    "vx_network_bond_count": (c_size_t, [_P]),
    "vx_network_box": (None, [_P, _PD, _PD, _PD]),
    "vx_network_box_matrix": (None, [_P, _PTEN]),
    "vx_network_mechanics": (None, [_P, POINTER(VxMechanics)]),
    "vx_network_energy": (c_double, [_P]),
    "vx_network_max_force": (c_double, [_P]),
    "vx_network_gradient": (_S, [_P, _PD]),
    "vx_network_stress": (_S, [_P, _PTEN]),
    "vx_network_shear_stress": (_S, [_P, _PNEM]),
    "vx_network_deform": (_S, [_P, _PTEN]),
    "vx_network_tension": (c_double, [_P, c_size_t]),
    "vx_network_set_tension": (_S, [_P, c_size_t, c_double]),
    "vx_network_set_cell_mechanics": (_S, [_P, c_size_t, c_double, c_double, c_double]),
    "vx_network_cell_mechanics": (_S, [_P, c_size_t, _PD, _PD, _PD]),
    "vx_network_get_positions": (None, [_P, _PD]),
    "vx_network_set_positions": (_S, [_P, _PD]),
    "vx_network_cell_area": (c_double, [_P, c_size_t]),
    "vx_network_cell_perimeter": (c_double, [_P, c_size_t]),
    "vx_network_cell_sides": (c_size_t, [_P, c_size_t]),
    "vx_network_cell_id": (c_long, [_P, c_size_t]),
    "vx_network_vertex_id": (c_long, [_P, c_size_t]),
    "vx_network_cell_polygon": (c_size_t, [_P, c_size_t, c_size_t, _PS, _PD]),
    "vx_network_bond": (c_double, [_P, c_size_t, _PS, _PS, _PI]),
    "vx_network_check": (_S, [_P]),
    "vx_network_write": (_S, [_P, c_char_p]),
    "vx_network_read": (_S, [_PP, c_char_p]),
    "vx_network_read_buffer": (_S, [_PP, c_char_p, c_size_t]),
    "vx_polygon_options_init": (None, [POINTER(VxPolygonOptions)]),
    "vx_network_create_polygons": (_S, [_PP, c_size_t, _PD, c_size_t, _PS, _PS, _PTEN,
                                        POINTER(VxMechanics)]),
    "vx_network_create_polygons_with_options": (
        _S, [_PP, c_size_t, _PD, c_size_t, _PS, _PS, _PTEN, POINTER(VxMechanics),
             POINTER(VxPolygonOptions)]),
    "vx_network_create_voronoi": (_S, [_PP, c_size_t, c_double, c_ulong, c_int,
                                       POINTER(VxMechanics)]),
    "vx_network_write_vtk": (_S, [_P, c_char_p]),
    "vx_network_cell_shape_index": (c_double, [_P, c_size_t]),
    "vx_network_cell_centroid": (_S, [_P, c_size_t, _PD]),
    "vx_network_cell_elongation": (_S, [_P, c_size_t, _PNEM]),
    "vx_network_mean_shape": (_S, [_P, _PD, _PD, _PD, _PNEM]),
    # solver.h
    "vx_solver_options_init": (None, [POINTER(VxSolverOptions)]),
    "vx_solver_create": (_S, [_PP, POINTER(VxSolverOptions)]),
    "vx_solver_destroy": (None, [_P]),
    "vx_solver_get_options": (None, [_P, POINTER(VxSolverOptions)]),
    "vx_solver_set_tolerance": (_S, [_P, c_double]),
    "vx_solver_relax": (_S, [_P, _P, POINTER(VxRelaxStats)]),
    "vx_method_name": (c_char_p, [c_int]),
    # topology.h
    "vx_topology_options_init": (None, [POINTER(VxTopologyOptions)]),
    "vx_topology_apply": (_S, [_P, POINTER(VxTopologyOptions), UNIFORM_FN, c_void_p, c_double,
                               POINTER(VxEventCounts), _PI]),
    "vx_event_type_class": (c_int, [c_int]),
    "vx_topology_pass": (_S, [_P, POINTER(VxTopologyOptions), POINTER(VxRandom), c_double,
                              TOPOLOGY_CLASS_FN, c_void_p, POINTER(VxEventCounts), _PI]),
    "vx_network_t1": (_S, [_P, c_size_t, c_int, c_double, c_double]),
    "vx_network_set_bond_length": (_S, [_P, c_size_t, c_double]),
    "vx_network_divide": (_S, [_P, c_size_t, c_double, c_double, c_double]),
    "vx_network_extrude": (_S, [_P, c_size_t, c_double, _PS]),
    "vx_network_vertex_degree": (c_size_t, [_P, c_size_t]),
    "vx_network_event_count": (c_size_t, [_P]),
    "vx_network_event": (_S, [_P, c_size_t, POINTER(VxEvent)]),
    "vx_network_clear_events": (None, [_P]),
    "vx_event_type_name": (c_char_p, [c_int]),
    # protocol.h
    "vx_protocol_options_init": (None, [POINTER(VxProtocolOptions)]),
    "vx_protocol_options_init_paper": (None, [POINTER(VxProtocolOptions)]),
    "vx_protocol_create": (_S, [_PP, _P, POINTER(VxProtocolOptions)]),
    "vx_protocol_destroy": (None, [_P]),
    "vx_protocol_set_box": (_S, [_P, c_int, c_double]),
    "vx_protocol_set_schedule": (_S, [_P, SCHEDULE_FN, c_void_p]),
    "vx_protocol_set_delta_lambda": (_S, [_P, c_double]),
    "vx_protocol_set_observer": (_S, [_P, OBSERVER_FN, c_void_p]),
    "vx_protocol_add_observer": (_S, [_P, OBSERVER_FN, c_void_p, _PI]),
    "vx_protocol_remove_observer": (_S, [_P, c_int]),
    "vx_protocol_get_options": (_S, [_P, POINTER(VxProtocolOptions)]),
    "vx_protocol_set_dynamics": (_S, [_P, c_int]),
    "vx_protocol_set_friction": (_S, [_P, c_double]),
    "vx_protocol_set_integrator_dt": (_S, [_P, c_double]),
    "vx_protocol_set_tolerance": (_S, [_P, c_double]),
    "vx_network_ou_step": (_S, [_P, c_double, c_double, c_double, c_double, POINTER(VxRandom)]),
    "vx_protocol_step": (_S, [_P]),
    "vx_protocol_advance": (_S, [_P, c_double]),
    "vx_protocol_time": (c_double, [_P]),
    "vx_protocol_network": (c_void_p, [_P]),
    "vx_protocol_counts": (None, [_P, POINTER(VxEventCounts)]),
    "vx_protocol_observables": (_S, [_P, POINTER(VxObservables)]),
    "vx_protocol_timing": (None, [_P, _PD, _PD, _PD, _PD, _PD]),
    "vx_protocol_save": (_S, [_P, c_char_p]),
    "vx_protocol_load": (_S, [_PP, _PP, c_char_p]),
    # triangulation.h
    "vx_analyser_options_init": (None, [POINTER(VxAnalyserOptions)]),
    "vx_analyser_create": (_S, [_PP, c_int, _P]),
    "vx_analyser_create_with_options": (_S, [_PP, c_int, _P, POINTER(VxAnalyserOptions)]),
    "vx_analyser_destroy": (None, [_P]),
    "vx_analyser_kind": (c_int, [_P]),
    "vx_analyser_advance": (_S, [_P, _P, c_double]),
    "vx_analyser_rearrange": (_S, [_P, _P, c_int]),
    "vx_analyser_feed_frame": (_S, [_P, _P, c_double, _PL, c_size_t]),
    "vx_protocol_attach": (_S, [_P, _P]),
    "vx_analyser_cumulative": (_S, [_P, POINTER(VxShearDecomposition)]),
    "vx_analyser_mean_elongation": (_S, [_P, _P, _PNEM]),
    "vx_analyser_statistics": (_S, [_P, POINTER(VxAnalyserStats)]),
    "vx_analyser_triangle_count": (c_size_t, [_P]),
    "vx_analyser_triangle": (_S, [_P, c_size_t, POINTER(VxTriangle)]),
    "vx_triangle_shape": (_S, [_PD, _PD, _PNEM, _PD]),
    # vtk.h
    "vx_network_write_vtk_fields": (_S, [_P, c_char_p, c_uint]),
    "vx_vtk_series_options_init": (None, [POINTER(VxVtkSeriesOptions)]),
    "vx_vtk_series_create": (_S, [_PP, c_char_p, POINTER(VxVtkSeriesOptions)]),
    "vx_vtk_series_write": (_S, [_P, _P, c_double]),
    "vx_vtk_series_observer": (_S, [c_void_p, _P, c_int, POINTER(VxObservables)]),
    "vx_vtk_series_frame_count": (c_size_t, [_P]),
    "vx_vtk_series_destroy": (None, [_P]),
    # continuum.h
    "vx_continuum_model_init": (_S, [_PMODEL, c_int]),
    "vx_continuum_rearrangement": (_S, [_PNEM, _PMODEL, _NEM]),
    "vx_continuum_stress": (_S, [_PNEM, _PMODEL, _NEM]),
    "vx_continuum_stress_magnitude": (_S, [_PD, _PMODEL, c_double, c_double]),
    "vx_continuum_rate": (_S, [_PNEM, _PMODEL, c_int, c_double, _NEM]),
    "vx_continuum_stability": (_S, [_PTEN, _PD, _PD, _PMODEL, c_int, c_double, _NEM]),
    "vx_continuum_steady_states": (_S, [POINTER(VxContinuumRoots), _PMODEL, c_int, c_double]),
    "vx_continuum_steady_state": (_S, [_PNEM, _PMODEL, c_int, c_double]),
    "vx_continuum_yield_stress": (_S, [_PNEM, _PMODEL, c_int]),
    "vx_continuum_linear_solution": (_S, [_PNEM, _PMODEL, c_int, c_double, _NEM, c_double]),
    "vx_continuum_reduced_init": (None, [POINTER(VxContinuumReduced)]),
    "vx_continuum_reduce": (_S, [POINTER(VxContinuumReduced), _PMODEL]),
    "vx_continuum_reduced_steady_state": (_S, [_PD, _PD, POINTER(VxContinuumReduced), c_double,
                                               c_double]),
    "vx_continuum_reduced_susceptibility": (_S, [_PD, POINTER(VxContinuumReduced), c_double,
                                                 c_double]),
    "vx_continuum_schedule_init": (_S, [POINTER(VxContinuumSchedule), c_int, c_double, c_double,
                                        c_double]),
    "vx_continuum_integrate_options_init": (None, [POINTER(VxContinuumIntegrateOptions)]),
    "vx_continuum_integrate": (_S, [_PNEM, _PMODEL, POINTER(VxContinuumSchedule), _NEM,
                                    c_double, _PD, c_size_t,
                                    POINTER(VxContinuumIntegrateOptions)]),
    "vx_continuum_param_name": (c_char_p, [c_int]),
    "vx_continuum_fit_options_init": (None, [_PFITO]),
    "vx_continuum_series_init": (None, [POINTER(VxContinuumSeries)]),
    "vx_continuum_fit_series": (_S, [_PFITR, _PMODEL, POINTER(POINTER(VxContinuumSeries)),
                                     c_size_t, _PFITO]),
    "vx_continuum_steady_data_init": (None, [POINTER(VxContinuumSteadyData)]),
    "vx_continuum_fit_steady": (_S, [_PFITR, _PMODEL, POINTER(VxContinuumSteadyData), _PFITO]),
    "vx_continuum_reduced_data_init": (None, [POINTER(VxContinuumReducedData)]),
    "vx_continuum_fit_reduced": (_S, [_PFITR, POINTER(VxContinuumReduced),
                                      POINTER(VxContinuumReducedData), _PFITO]),
    "vx_continuum_stress_data_init": (None, [POINTER(VxContinuumStressData)]),
    "vx_continuum_fit_stress": (_S, [_PFITR, _PMODEL, POINTER(VxContinuumStressData), _PFITO]),
}

# Exported functions deliberately not bound: the fault-injection hooks of
# vertex/fault.h exist only in -Dfault_injection=true builds and are not part
# of the installed API (the test suite reaches them through ``optional``).
NOT_BOUND = {"vx_fault_inject_alloc", "vx_fault_alloc_count"}


class _Missing:
    """Stand-in for a function this libvertex does not export (an older
    library than the package): calling it raises UnsupportedError."""

    def __init__(self, name):
        self.name = name

    def __call__(self, *args):
        raise errors.UnsupportedError(
            "%s is not exported by %s (a libvertex older than this Python package?)" %
            (self.name, library_path))


class _Lib:
    """The prototyped functions as attributes (lib.vx_network_energy, ...)."""


lib = _Lib()
for _name, (_res, _args) in PROTOTYPES.items():
    try:
        _fn = getattr(_dll, _name)
    except AttributeError:
        setattr(lib, _name, _Missing(_name))
        continue
    _fn.restype = _res
    _fn.argtypes = _args
    setattr(lib, _name, _fn)


def optional(name, restype, argtypes):
    """A function that may be absent (fault injection hooks): None if it is."""
    try:
        fn = getattr(_dll, name)
    except AttributeError:
        return None
    fn.restype = restype
    fn.argtypes = argtypes
    return fn


def raw_function(name, proto):
    """The exported C function ``name`` as a C function pointer of type
    ``proto`` (to hand a library function to another as a callback, e.g.
    vx_vtk_series_observer as an observer, with no Python in between)."""
    return proto(ctypes.cast(getattr(_dll, name), c_void_p).value)


def last_error():
    """vx_last_error() as str."""
    return lib.vx_last_error().decode("utf-8", "replace")


def check(status, what=None):
    """Raise the exception of a failed vx_status, with vx_last_error()."""
    if status != 0:
        raise errors.from_status(status, last_error(), what)
    return status


def cstr(path):
    """A path or str as a NUL-terminated byte string."""
    return os.fsencode(path)
