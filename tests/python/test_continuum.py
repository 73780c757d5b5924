"""Continuum models: constitutive laws, rates, stability, steady states,
closed-form and integrated solutions, the reduced model, and the four
fits on synthetic data with known parameters."""
import math

import numpy as np
import pytest

import vertex
from vertex import ContinuumModel


def test_defaults_per_kind():
    lin = ContinuumModel("linear")
    assert (lin.kind, lin.mu_s, lin.k1) == (vertex.ContinuumKind.LINEAR, 0.47, 0.40)
    nl = ContinuumModel(vertex.ContinuumKind.NONLINEAR)
    assert (nl.k1, nl.k3) == (0.32, 4.72)
    an = ContinuumModel("anisotropic_nonlinear")
    assert (an.mu_s, an.xi0, an.xi1, an.chi0) == (0.44, -0.07, -1.19, 1.17)
    assert ContinuumModel.defaults("nonlinear")["k3"] == 4.72
    m = ContinuumModel("linear", k1=0.3)
    assert m.k1 == 0.3 and "k1=0.3" in repr(m) and m.copy() == m
    with pytest.raises(TypeError):
        ContinuumModel("linear", kind="nonlinear")
    with pytest.raises(TypeError):
        ContinuumModel("linear", k9=1.0)
    with pytest.raises(ValueError):
        ContinuumModel("quadratic")


def test_linear_laws():
    m = ContinuumModel("linear", mu_s=0.5, k1=0.4)
    q = (0.1, -0.05)
    assert m.rearrangement(q) == vertex.Nematic(0.4 * 0.1, 0.4 * -0.05)
    assert m.stress(vertex.Nematic(*q)) == (0.5 * 0.1, 0.5 * -0.05)
    assert math.isclose(m.stress_magnitude(0.2), 0.1)
    v0 = 0.1
    r = m.rate("pure_shear", v0, q)
    assert math.isclose(r.xx, v0 - 0.4 * 0.1) and math.isclose(r.xy, 0.4 * 0.05)
    S, eig = m.stability("pure_shear", v0, q)
    assert np.allclose(S, -0.4 * np.eye(2)) and np.allclose(eig, [-0.4, -0.4])
    assert m.steady_state("pure_shear", v0) == (pytest.approx(v0 / 0.4), pytest.approx(0.0))
    roots = m.steady_states("pure_shear", v0)
    assert isinstance(roots, vertex.SteadyStates) and len(roots) == 1
    assert roots.selected == 0 and roots.n_stable == 1 and roots[0].stable
    assert isinstance(roots[0], vertex.Root) and roots[0].eigenvalues.dtype == complex
    # closed form q(t) = v0/k1 (1 - e^{-k1 t}) from q0 = 0 under pure shear
    t = np.array([0.0, 1.0, 3.0])
    q_t = m.linear_solution("pure_shear", v0, (0, 0), t)
    assert np.allclose(q_t[:, 0], v0 / 0.4 * (1 - np.exp(-0.4 * t)), atol=1e-14)
    one = m.linear_solution("pure_shear", v0, None, 3.0)
    assert math.isclose(one.xx, q_t[2, 0], rel_tol=1e-14)
    with pytest.raises(vertex.InvalidArgumentError):
        m.rate("fixed", 0.1, q)  # v0 must be 0 in a fixed box
    with pytest.raises(vertex.InvalidArgumentError):
        m.linear_solution("pure_shear", v0, q, -1.0)


def test_nonlinear_yield_and_states():
    m = ContinuumModel("nonlinear", mu_s=0.5, k1=-0.1, k3=1.0)
    y = m.yield_stress("pure_shear")
    assert math.isclose(y.xx, 0.5 * math.sqrt(0.1 / 2), rel_tol=1e-12) and y.xy == 0
    roots = m.steady_states("simple_shear", 0.05)
    assert roots.n_stable >= 1 and roots[roots.selected].stable
    q = m.steady_state("simple_shear", 0.05)
    assert q == roots[roots.selected].q
    with pytest.raises(vertex.InvalidArgumentError):
        ContinuumModel("anisotropic_linear").yield_stress("pure_shear")


def test_integrate_and_schedules():
    m = ContinuumModel("linear", k1=0.4)
    times = np.linspace(0, 10, 41)
    on_off = vertex.Schedule("pure_shear", 0.1, t_on=0.0, t_off=5.0)
    q = m.integrate(on_off, times)
    assert q.shape == (41, 2)
    exact = m.linear_solution("pure_shear", 0.1, (0, 0), times[times <= 5])
    # 1e-10: the integrator's local tolerance is 1e-12 per step
    assert np.allclose(q[times <= 5], exact, atol=1e-10)
    q5 = exact[-1]
    after = m.linear_solution("pure_shear", 0.0, q5, times[times >= 5] - 5.0)
    assert np.allclose(q[times >= 5], after, atol=1e-10)
    # the same rate as a Python function of t (tolerances loosened: a jump)
    smooth = vertex.Schedule("pure_shear", rate_fn=lambda t: 0.1)
    q2 = m.integrate(smooth, times, q0=(0.01, 0.0), t0=0.0, abs_tolerance=1e-10)
    assert np.allclose(q2, m.linear_solution("pure_shear", 0.1, (0.01, 0), times), atol=1e-8)
    assert "rate_fn" in repr(smooth) and "t_on=0" in repr(on_off)
    assert np.allclose(m.integrate(("pure_shear", 0.1, 0.0, 5.0), times), q)

    def broken(t):
        if t > 2:
            raise LookupError("no rate after t = 2")
        return 0.1

    with pytest.raises(LookupError):
        m.integrate(vertex.Schedule("pure_shear", rate_fn=broken), times)
    with pytest.raises(vertex.InvalidArgumentError):
        m.integrate(on_off, [3.0, 1.0])
    with pytest.raises(TypeError):
        m.integrate(42, times)
    with pytest.raises(vertex.InvalidArgumentError):
        vertex.Schedule("fixed", 0.5)._to_c()
    assert vertex.IntegrateOptions.defaults()["rel_tolerance"] == 1e-12


def test_reduced_model():
    aniso = ContinuumModel("anisotropic_linear", k1=0.3)
    r = aniso.reduce()
    assert (r.beta1, r.beta2, r.beta3, r.beta4) == (0.3, 0.0, 0.3, 0.0)
    t3 = vertex.ReducedModel()
    assert (t3.beta1, t3.beta2, t3.beta3, t3.beta4, t3.lambda0) == (-0.20, 2.82, 0.26, 1.60,
                                                                     -0.08)
    q, dphi = t3.steady_state(0.3, 0.05)
    b1, b2, lam, v0, psi = -0.20, 2.82, -0.08, 0.05, 0.3
    q_exact = (-b1 + math.sqrt(b1 ** 2 + 2 * b2 * (v0 * math.cos(2 * psi) - lam))) / b2
    assert math.isclose(q, q_exact, rel_tol=1e-12)
    chi = t3.susceptibility(0.3, 0.05)
    assert math.isclose(chi, math.cos(2 * psi) / math.sqrt(
        b1 ** 2 + 2 * b2 * (v0 * math.cos(2 * psi) - lam)), rel_tol=1e-12)
    with pytest.raises(vertex.InvalidArgumentError):
        ContinuumModel("linear").reduce()


def test_fit_series_recovers_parameters():
    truth = ContinuumModel("linear", mu_s=0.5, k1=0.3)
    sch = vertex.Schedule("pure_shear", 0.05, t_on=0.0, t_off=6.0)
    t = np.linspace(0.1, 12, 120)
    q = truth.integrate(sch, t)
    rng = np.random.default_rng(3)
    sig = 1e-4
    series = vertex.Series(t, q_xx=q[:, 0] + sig * rng.standard_normal(t.size),
                           q_xx_sigma=np.full(t.size, sig),
                           stress_xx=0.5 * q[:, 0] + sig * rng.standard_normal(t.size),
                           stress_xx_sigma=np.full(t.size, sig), schedule=sch)
    start = ContinuumModel("linear", mu_s=0.47, k1=0.4)
    fit = vertex.fit_series(start, series)
    assert isinstance(fit, vertex.FitResult)
    assert fit.params == [vertex.Param.MU_S, vertex.Param.K1]
    for name, value in (("mu_s", 0.5), ("k1", 0.3)):
        # within 5 standard errors of the truth (noise sigma 1e-4)
        assert abs(fit.values[name] - value) < 5 * fit.std_errors[name]
    assert fit.model.k1 == fit.values["k1"] and start.k1 == 0.4  # input unchanged
    assert fit.covariance.shape == (2, 2) and fit.dof == 2 * t.size - 2
    assert not fit.errors_scaled and fit.iterations >= 1 and "k1=" in repr(fit)
    # k1 only, Q only, through a list of series and a rate function
    s2 = vertex.Series(t, q_xx=q[:, 0], schedule=vertex.Schedule(
        "pure_shear", rate_fn=lambda x: 0.05 if 0 <= x < 6 else 0.0))
    fit2 = vertex.fit_series(start, [s2], free=["k1"], integrate={"abs_tolerance": 1e-10},
                             max_iterations=100)
    assert abs(fit2.values["k1"] - 0.3) < 1e-3 and fit2.errors_scaled
    with pytest.raises(vertex.NotConvergedError) as info:
        vertex.fit_series(start, series, max_iterations=1)
    assert isinstance(info.value.result, vertex.FitResult)
    with pytest.raises(vertex.InvalidArgumentError):
        vertex.fit_series(start, vertex.Series(t, q_xx=q[:, 0]), free=["mu_s"])
    with pytest.raises(ValueError):
        vertex.Series(t, q_xx=q[:10, 0])


def test_fit_steady_reduced_stress():
    rng = np.random.default_rng(7)
    truth = ContinuumModel("nonlinear", k1=-0.06, k3=0.72)
    v0 = np.array([0.002, 0.004, 0.007, 0.01, 0.015, 0.02, 0.03, 0.045, 0.06, 0.08, 0.11, 0.15])
    qs = np.array([tuple(truth.steady_state("simple_shear", v)) for v in v0])
    sig = np.full(v0.size, 1e-3)
    data = vertex.SteadyData(v0, q_xx=qs[:, 0] + sig * rng.standard_normal(v0.size),
                             q_xy=qs[:, 1] + sig * rng.standard_normal(v0.size),
                             q_xx_sigma=sig, q_xy_sigma=sig)
    fit = vertex.fit_steady(ContinuumModel("nonlinear", k1=-0.03, k3=1.0), data)
    assert abs(fit.values["k1"] + 0.06) < 5 * fit.std_errors["k1"]
    assert abs(fit.values["k3"] - 0.72) < 5 * fit.std_errors["k3"]

    red = vertex.ReducedModel()
    psi = np.tile(np.pi * np.arange(9) / 9, 3)
    vv = np.repeat([0.0125, 0.025, 0.05], 9)
    qd = np.array([red.steady_state(p, v) for p, v in zip(psi, vv)])
    rdata = vertex.ReducedData(vv, psi, q=qd[:, 0] + 1e-3 * rng.standard_normal(27),
                               dphi=qd[:, 1] + 3e-3 * rng.standard_normal(27),
                               q_sigma=np.full(27, 1e-3), dphi_sigma=np.full(27, 3e-3))
    start = vertex.ReducedModel(beta1=-0.1, beta2=2.0, beta3=0.4, beta4=1.0, lambda0=-0.05)
    rfit = vertex.fit_reduced(start, rdata)
    assert [vertex.param_name(p) for p in rfit.params] == ["lambda0", "beta1", "beta2",
                                                           "beta3", "beta4"]
    for name in ("beta1", "beta2", "beta3", "beta4", "lambda0"):
        assert abs(rfit.values[name] - getattr(red, name)) < 5 * rfit.std_errors[name]
    assert rfit.model.beta2 == rfit.values["beta2"]

    qq = 0.01 + 0.3 * np.arange(27) / 27
    sdata = vertex.StressData(qq, 0.44 * qq + 2e-3 * rng.standard_normal(27),
                              stress_sigma=np.full(27, 2e-3))
    sfit = vertex.fit_stress(ContinuumModel("linear", mu_s=1.0), sdata)
    assert abs(sfit.values["mu_s"] - 0.44) < 5 * sfit.std_errors["mu_s"]
    aniso = ContinuumModel("anisotropic_nonlinear")
    mags = [aniso.stress_magnitude(q, d) for q, d in qd]
    afit = vertex.fit_stress(ContinuumModel("anisotropic_nonlinear", xi0=-0.03, xi1=-0.8,
                                            chi0=0.8),
                             vertex.StressData(qd[:, 0], mags, dphi=qd[:, 1]),
                             free=["xi0", "xi1", "chi0"])
    assert np.allclose([afit.values[k] for k in ("xi0", "xi1", "chi0")], [-0.07, -1.19, 1.17],
                       atol=1e-6)
    assert vertex.FitOptions.defaults()["max_iterations"] == 200
