"""Continuum models of tissue shear flow (vertex/continuum.h; paper Sec.
III C, IV, App. D; docs/continuum.md).

Units: time in tau_Lambda, rates in 1/tau_Lambda, stresses and mu_s in
K A0; the elongation q is dimensionless. A nematic q is given as a pair
(xx, xy) or a Nematic. Box modes: "pure_shear" (v~ = diag(v0, -v0)),
"simple_shear" (v~_xy = v0, omega = -v0), "fixed" (v0 = 0).
"""
import collections
import ctypes
import math
from ctypes import byref, c_double

import numpy as np

from . import _ffi
from ._base import Options, as_doubles, c_nematic, darray_ptr, document, nematic, tensor
from ._ffi import check, lib
from .enums import BoxMode, ContinuumKind, Param
from .errors import VertexError
from .topology import CallbackError

__all__ = ["ContinuumModel", "ReducedModel", "IntegrateOptions", "FitOptions", "Schedule",
           "Series", "SteadyData", "ReducedData", "StressData", "FitResult", "Root",
           "SteadyStates", "fit_series", "fit_steady", "fit_reduced", "fit_stress", "param_name"]


def _mode(m):
    return int(BoxMode.of(m))


def param_name(p):
    """vx_continuum_param_name(): "mu_s", "k1", "beta2", ..."""
    return lib.vx_continuum_param_name(int(Param.of(p))).decode()


Root = collections.namedtuple("Root", "q eigenvalues stable")
Root.__doc__ = ("A steady state: q (Nematic), the two eigenvalues of its stability matrix "
                "(complex, largest real part first) [1/tau], stable (bool).")


class SteadyStates(list):
    """Every isolated real steady state (a list of Root); ``selected`` is
    the index of the stable root steady_state() returns (None if none is
    stable), ``n_stable`` how many are stable."""

    selected = None
    n_stable = 0


class ContinuumModel(Options):
    """A continuum model (vx_continuum_model): ``ContinuumModel("linear",
    k1=0.4)``. The kind is linear, nonlinear, anisotropic_linear or
    anisotropic_nonlinear; every parameter not given takes the kind's C
    default (vx_continuum_model_init(); the paper's values)."""

    _struct = _ffi.VxContinuumModel
    _fields = {
        "kind": "constitutive law (a ContinuumKind)",
        "mu_s": "shear modulus mu_s [K A0]",
        "k1": "linear rearrangement rate k1 [1/tau]",
        "k3": "cubic rearrangement rate k3 [1/tau] (App. D convention)",
        "psi": "polarity angle psi [rad]",
        "lambda0": "active rearrangement rate [1/tau]",
        "zeta": "active shear stress zeta [K A0]",
        "k2": "Eq. 13 k2 [1/tau]", "gamma0": "Eq. 13 gamma0 [1/tau]",
        "gamma1": "Eq. 13 gamma1 [1/tau]", "delta0": "Eq. 13 delta0 [1/tau]",
        "lambda1": "Eq. 13 lambda1 [1/tau]", "lambda2": "Eq. 13 lambda2 [1/tau]",
        "lambda3": "Eq. 13 lambda3 [1/tau]", "lambda5": "Eq. 13 lambda5 [1/tau]",
        "xi0": "stress law xi0 [K A0]", "xi1": "stress law xi1 [K A0]",
        "chi0": "stress law chi0 [K A0]",
    }
    _enums = {"kind": ContinuumKind}

    def __init__(self, kind="linear", **params):
        c = self._struct()
        check(lib.vx_continuum_model_init(byref(c), int(ContinuumKind.of(kind))))
        object.__setattr__(self, "_c", c)
        if "kind" in params:
            raise TypeError("give the kind as the first argument")
        self.update(**params)

    def copy(self):
        """An independent copy."""
        new = ContinuumModel.__new__(ContinuumModel)
        c = self._struct()
        ctypes.memmove(ctypes.addressof(c), ctypes.addressof(self._c), ctypes.sizeof(c))
        object.__setattr__(new, "_c", c)
        return new

    @classmethod
    def defaults(cls, kind="linear"):
        """The C defaults of a kind (vx_continuum_model_init()) as a dict."""
        return cls(kind).as_dict()

    # --------------------------------------------------------------- laws
    def rearrangement(self, q):
        """Rate of rearrangements r(q) [1/tau] (a Nematic)."""
        r = _ffi.VxNematic()
        check(lib.vx_continuum_rearrangement(byref(r), byref(self._c), c_nematic(q)))
        return nematic(r)

    def stress(self, q):
        """Shear stress sigma~(q) [K A0] (a Nematic)."""
        s = _ffi.VxNematic()
        check(lib.vx_continuum_stress(byref(s), byref(self._c), c_nematic(q)))
        return nematic(s)

    def stress_magnitude(self, q, dphi=0.0):
        """|sigma~| [K A0] of an elongation of norm q at angle psi + dphi."""
        m = c_double()
        check(lib.vx_continuum_stress_magnitude(byref(m), byref(self._c), float(q), float(dphi)))
        return m.value

    def rate(self, mode, v0, q):
        """dq/dt = v~ - r(q) - corotation at rate v0 (a Nematic) [1/tau]."""
        d = _ffi.VxNematic()
        check(lib.vx_continuum_rate(byref(d), byref(self._c), _mode(mode), float(v0),
                                    c_nematic(q)))
        return nematic(d)

    def stability(self, mode, v0, q):
        """(S, eigenvalues): the stability matrix d(dq/dt)/dq (2x2, on
        (dq_xx, dq_xy)) and its eigenvalues (complex, largest real first)."""
        S = _ffi.VxTensor()
        re, im = (c_double * 2)(), (c_double * 2)()
        check(lib.vx_continuum_stability(byref(S), re, im, byref(self._c), _mode(mode),
                                         float(v0), c_nematic(q)))
        return tensor(S), np.array([complex(re[0], im[0]), complex(re[1], im[1])])

    def steady_states(self, mode, v0):
        """Every real steady state at rate v0 (a SteadyStates list of Root)."""
        r = _ffi.VxContinuumRoots()
        check(lib.vx_continuum_steady_states(byref(r), byref(self._c), _mode(mode), float(v0)))
        out = SteadyStates(
            Root(nematic(x.q), np.array([complex(x.eig_re[0], x.eig_im[0]),
                                         complex(x.eig_re[1], x.eig_im[1])]), bool(x.stable))
            for x in r.root[:r.count])
        out.n_stable = r.n_stable
        out.selected = r.selected if r.selected < r.count else None
        return out

    def steady_state(self, mode, v0):
        """The stable steady state q^ss at rate v0 (a Nematic); raises
        NoStableStateError when none is stable."""
        q = _ffi.VxNematic()
        check(lib.vx_continuum_steady_state(byref(q), byref(self._c), _mode(mode), float(v0)))
        return nematic(q)

    def yield_stress(self, mode):
        """Yield stress (v0 -> 0+) of the nonlinear isotropic model [K A0]."""
        s = _ffi.VxNematic()
        check(lib.vx_continuum_yield_stress(byref(s), byref(self._c), _mode(mode)))
        return nematic(s)

    def linear_solution(self, mode, v0, q0, t):
        """Closed-form q(t) of a linear model at constant rate from q(0) =
        q0: a Nematic for a scalar t, an (n, 2) array for an array of t."""
        qc = _ffi.VxNematic()
        q0c = c_nematic(q0)
        if np.ndim(t) == 0:
            check(lib.vx_continuum_linear_solution(byref(qc), byref(self._c), _mode(mode),
                                                   float(v0), q0c, float(t)))
            return nematic(qc)
        ts = np.asarray(t, dtype=float).reshape(-1)
        out = np.empty((ts.size, 2))
        for i, ti in enumerate(ts):
            check(lib.vx_continuum_linear_solution(byref(qc), byref(self._c), _mode(mode),
                                                   float(v0), q0c, float(ti)))
            out[i] = (qc.xx, qc.xy)
        return out

    def integrate(self, schedule, times, q0=(0.0, 0.0), t0=0.0, **options):
        """Integrate dq/dt from q(t0) = q0 under ``schedule`` (a Schedule)
        and return q at ``times`` as an (n, 2) array. ``options``:
        IntegrateOptions fields (abs_tolerance, rel_tolerance, ...)."""
        ts = as_doubles(np.atleast_1d(times))
        out = (_ffi.VxNematic * ts.size)()
        opts = IntegrateOptions(**options)
        sch = Schedule.coerce(schedule)
        c = sch._to_c()
        st = lib.vx_continuum_integrate(out, byref(self._c), byref(c), c_nematic(q0),
                                        float(t0), darray_ptr(ts), ts.size, byref(opts._c))
        sch._error.reraise()
        check(st)
        return np.array([(q.xx, q.xy) for q in out])

    def reduce(self):
        """The ReducedModel (Eq. D29) of an anisotropic model."""
        r = ReducedModel()
        check(lib.vx_continuum_reduce(byref(r._c), byref(self._c)))
        return r

    def __repr__(self):
        return "ContinuumModel(%r, %s)" % (self.kind.name.lower(), ", ".join(
            "%s=%r" % (k, v) for k, v in self.as_dict().items() if k != "kind"))


class ReducedModel(Options):
    _struct = _ffi.VxContinuumReduced
    _init = "vx_continuum_reduced_init"
    _fields = {
        "beta1": "beta1 = k1 + gamma0 + lambda1 [1/tau]",
        "beta2": "beta2 [1/tau]",
        "beta3": "beta3 = k1 - gamma0 [1/tau]",
        "beta4": "beta4 [1/tau]",
        "lambda0": "lambda0 [1/tau]",
    }

    def steady_state(self, psi, v0):
        """(|q^ss|, phi^ss - psi [rad]) under pure shear (Eq. D30)."""
        q, d = c_double(), c_double()
        check(lib.vx_continuum_reduced_steady_state(byref(q), byref(d), byref(self._c),
                                                    float(psi), float(v0)))
        return q.value, d.value

    def susceptibility(self, psi, v0):
        """d|q^ss|/dv0 [tau] (Eq. D31)."""
        x = c_double()
        check(lib.vx_continuum_reduced_susceptibility(byref(x), byref(self._c), float(psi),
                                                      float(v0)))
        return x.value


document(ReducedModel, """The reduced anisotropic model (vx_continuum_reduced, Eqs. D28-D31);
    defaults: the paper's Table III.""")


class IntegrateOptions(Options):
    _struct = _ffi.VxContinuumIntegrateOptions
    _init = "vx_continuum_integrate_options_init"
    _fields = {
        "abs_tolerance": "absolute local error per step",
        "rel_tolerance": "relative local error per step",
        "initial_step": "first trial step [tau]",
        "max_steps": "step budget of one call",
        "max_norm": "|q| above this is divergence",
    }


document(IntegrateOptions, """Options of ContinuumModel.integrate() (GSL odeiv2, RK 8(9)).""")


class FitOptions(Options):
    _struct = _ffi.VxContinuumFitOptions
    _init = "vx_continuum_fit_options_init"
    _fields = {
        "max_iterations": "trust-region iterations",
        "xtol": "step test |dx_i| <= xtol (|x_i| + xtol)",
        "gtol": "gradient test",
        "step_tol": "converged when the Gauss-Newton step is below this many standard errors",
    }


document(FitOptions, """Options of the fits (vx_continuum_fit_options); keyword arguments of
    fit_series() and the other fits. ``free`` (the parameters to vary) and
    ``integrate`` (IntegrateOptions fields, fit_series only) are separate
    keywords.""")


class Schedule:
    """An imposed rate protocol: ``Schedule("pure_shear", 0.05, t_on=0,
    t_off=6)`` (shear on for t_on <= t < t_off [tau], rate [1/tau]) or
    ``Schedule("pure_shear", rate_fn=f)`` with v0 = f(t)."""

    def __init__(self, mode="pure_shear", rate=0.0, t_on=-math.inf, t_off=math.inf,
                 rate_fn=None):
        self.mode, self.rate, self.t_on, self.t_off = BoxMode.of(mode), rate, t_on, t_off
        self.rate_fn = rate_fn
        self._error = CallbackError()
        self._cfn = None

    @classmethod
    def coerce(cls, value):
        """A Schedule from a Schedule, a tuple of its arguments or a dict."""
        if isinstance(value, Schedule):
            return value
        if isinstance(value, (tuple, list)):
            return cls(*value)
        if isinstance(value, dict):
            return cls(**value)
        raise TypeError("expected a Schedule, got %r" % (value,))

    def _to_c(self):
        c = _ffi.VxContinuumSchedule()
        if self.rate_fn is None:
            check(lib.vx_continuum_schedule_init(byref(c), int(self.mode), float(self.rate),
                                                 float(self.t_on), float(self.t_off)))
            return c
        self._cfn = _ffi.RATE_FN(self._error.guard(self.rate_fn, 1))
        check(lib.vx_continuum_schedule_init(byref(c), int(self.mode), 0.0, -math.inf,
                                             math.inf))
        c.rate_fn = self._cfn
        return c

    def __repr__(self):
        if self.rate_fn is not None:
            return "Schedule(%r, rate_fn=%r)" % (self.mode.name.lower(), self.rate_fn)
        return "Schedule(%r, %g, t_on=%g, t_off=%g)" % (self.mode.name.lower(), self.rate,
                                                        self.t_on, self.t_off)


def _arr(x, n, name):
    if x is None:
        return None
    a = as_doubles(x).reshape(-1)
    if a.size != n:
        raise ValueError("%s has %d values, expected %d" % (name, a.size, n))
    return a


class _Data:
    """Base of the fit data classes: arrays kept alive while C reads them."""

    _arrays = ()

    def _fill(self, c, count):
        keep = []
        c.count = count
        for name in self._arrays:
            a = getattr(self, name)
            if a is not None:
                keep.append(a)
                setattr(c, name, darray_ptr(a))
        return keep


class Series(_Data):
    """One time series of a run for fit_series(): sample times t [tau]
    (non-decreasing, >= t0), measured q_xx, q_xy (each optional), stress_xx,
    stress_xy [K A0] (optional), their uncertainties (*_sigma, > 0, or None
    for unit weights), the rate ``schedule`` and the start q0 at t0."""

    _arrays = ("t", "q_xx", "q_xy", "q_xx_sigma", "q_xy_sigma", "stress_xx", "stress_xy",
               "stress_xx_sigma", "stress_xy_sigma")

    def __init__(self, t, q_xx=None, q_xy=None, q_xx_sigma=None, q_xy_sigma=None,
                 stress_xx=None, stress_xy=None, stress_xx_sigma=None, stress_xy_sigma=None,
                 schedule=None, q0=(0.0, 0.0), t0=0.0):
        self.t = as_doubles(t).reshape(-1)
        n = self.t.size
        for name in self._arrays[1:]:
            setattr(self, name, _arr(locals()[name], n, name))
        self.schedule = Schedule() if schedule is None else Schedule.coerce(schedule)
        self.q0 = q0
        self.t0 = t0

    def _to_c(self):
        c = _ffi.VxContinuumSeries()
        lib.vx_continuum_series_init(byref(c))
        keep = self._fill(c, self.t.size)
        sc = self.schedule._to_c()
        keep.append(sc)
        c.schedule = sc
        c.q0 = c_nematic(self.q0)
        c.t0 = float(self.t0)
        return c, keep


class SteadyData(_Data):
    """Steady-state elongations against rate for fit_steady(): rates v0
    [1/tau], q_xx, q_xy (either may be None), uncertainties, the box
    ``mode`` (default simple_shear) and optional per-point psi [rad]."""

    _arrays = ("v0", "psi", "q_xx", "q_xy", "q_xx_sigma", "q_xy_sigma")

    def __init__(self, v0, q_xx=None, q_xy=None, q_xx_sigma=None, q_xy_sigma=None,
                 mode="simple_shear", psi=None):
        self.v0 = as_doubles(v0).reshape(-1)
        n = self.v0.size
        for name in self._arrays[1:]:
            setattr(self, name, _arr(locals()[name], n, name))
        self.mode = BoxMode.of(mode)

    def _to_c(self):
        c = _ffi.VxContinuumSteadyData()
        lib.vx_continuum_steady_data_init(byref(c))
        keep = self._fill(c, self.v0.size)
        c.mode = int(self.mode)
        return c, keep


class ReducedData(_Data):
    """Anisotropic steady states for fit_reduced(): pure-shear rates v0
    [1/tau], polarity angles psi [rad], measured |Q^ss| (q) and
    Phi^ss - psi (dphi) [rad] (either may be None), uncertainties."""

    _arrays = ("v0", "psi", "q", "dphi", "q_sigma", "dphi_sigma")

    def __init__(self, v0, psi, q=None, dphi=None, q_sigma=None, dphi_sigma=None):
        self.v0 = as_doubles(v0).reshape(-1)
        n = self.v0.size
        for name in self._arrays[1:]:
            setattr(self, name, _arr(locals()[name], n, name))

    def _to_c(self):
        c = _ffi.VxContinuumReducedData()
        lib.vx_continuum_reduced_data_init(byref(c))
        return c, self._fill(c, self.v0.size)


class StressData(_Data):
    """Stress magnitudes for fit_stress(): |Q^ss| (q), |Sigma~^ss| (stress)
    [K A0], optional angle dphi [rad] and uncertainties stress_sigma."""

    _arrays = ("q", "dphi", "stress", "stress_sigma")

    def __init__(self, q, stress, dphi=None, stress_sigma=None):
        self.q = as_doubles(q).reshape(-1)
        n = self.q.size
        self.stress = _arr(stress, n, "stress")
        self.dphi = _arr(dphi, n, "dphi")
        self.stress_sigma = _arr(stress_sigma, n, "stress_sigma")

    def _to_c(self):
        c = _ffi.VxContinuumStressData()
        lib.vx_continuum_stress_data_init(byref(c))
        return c, self._fill(c, self.q.size)


class FitResult:
    """Result of a fit: ``params`` (the fitted Param members), ``values``
    and ``std_errors`` (dicts by parameter name), ``covariance`` (p x p),
    ``chi2``, ``reduced_chi2``, ``dof``, ``n_residuals``, ``errors_scaled``
    (standard errors scaled by sqrt(reduced_chi2), unit weights),
    ``iterations``, ``evaluations``, and ``model``: a fitted copy of the
    model (the input model is not changed)."""

    def __init__(self, c, model):
        n = c.n_params
        self.params = [Param.of(c.param[i]) for i in range(n)]
        names = [param_name(p) for p in self.params]
        self.values = dict(zip(names, c.value[:n]))
        self.std_errors = dict(zip(names, c.std_error[:n]))
        self.covariance = np.array([[c.covariance[i][j] for j in range(n)] for i in range(n)])
        for f in ("n_residuals", "dof", "chi2", "reduced_chi2", "iterations", "evaluations"):
            setattr(self, f, getattr(c, f))
        self.errors_scaled = bool(c.errors_scaled)
        self.model = model

    def __repr__(self):
        return "FitResult(%s, reduced_chi2=%.4g)" % (", ".join(
            "%s=%.6g+-%.2g" % (k, v, self.std_errors[k]) for k, v in self.values.items()),
            self.reduced_chi2)


def _free_mask(free):
    if free is None:
        return 0
    mask = 0
    for p in free:
        mask |= 1 << int(Param.of(p))
    return mask


def _fit_options(free, kw, integrate=None):
    fo = FitOptions(**kw)
    fo._c.free_params = _free_mask(free)
    keep = []
    if integrate is not None:
        io = IntegrateOptions.coerce(integrate)
        keep.append(io)
        fo._c.integrate = ctypes.pointer(io._c)
    return fo, keep


def _run_fit(call, model_copy):
    res = _ffi.VxContinuumFitResult()
    st = call(byref(res))
    if st != 0:
        try:
            check(st)
        except VertexError as exc:
            if res.struct_size:
                exc.result = FitResult(res, model_copy)
            raise
    return FitResult(res, model_copy)


def fit_series(model, series, free=None, integrate=None, **options):
    """Fit ``model`` to time series (a Series or a list of them) by
    integrating it (paper Figs. 4, 6). ``free``: parameters to vary (Param
    names or members; None: the C default set, e.g. LINEAR k1, plus mu_s
    with stress data). ``integrate``: IntegrateOptions or dict.
    ``options``: FitOptions fields. Returns a FitResult (``.model`` is the
    fitted copy). NotConvergedError carries the last iterate in ``.result``."""
    if isinstance(series, Series):
        series = [series]
    built = [s._to_c() for s in series]
    arr = (ctypes.POINTER(_ffi.VxContinuumSeries) * len(built))(
        *(ctypes.pointer(c) for c, _k in built))
    fo, keep = _fit_options(free, options, integrate)
    m = model.copy()
    out = _run_fit(lambda r: lib.vx_continuum_fit_series(r, byref(m._c), arr, len(built),
                                                         byref(fo._c)), m)
    for s in series:
        s.schedule._error.reraise()
    del keep
    return out


def _fit_data(cfn, model, data, free, options):
    c, _keep = data._to_c()
    fo, _k = _fit_options(free, options)
    m = model.copy()
    return _run_fit(lambda r: cfn(r, byref(m._c), byref(c), byref(fo._c)), m)


def fit_steady(model, data, free=None, **options):
    """Fit the stable steady state to SteadyData (paper Figs. 5, 8, Table II)."""
    return _fit_data(lib.vx_continuum_fit_steady, model, data, free, options)


def fit_reduced(reduced, data, free=None, **options):
    """Fit a ReducedModel to ReducedData (paper Fig. 7, Table III)."""
    return _fit_data(lib.vx_continuum_fit_reduced, reduced, data, free, options)


def fit_stress(model, data, free=None, **options):
    """Fit the stress-magnitude law to StressData (paper Figs. 9, 5B)."""
    return _fit_data(lib.vx_continuum_fit_stress, model, data, free, options)
