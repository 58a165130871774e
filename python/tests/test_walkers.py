"""Walker bindings: fsolve on the stride map against the native Newton, one stride of the simplest walker
against an independent scipy solve_ivp implementation of Garcia et al. (1998), Jacobians by two routes,
closed forms, simulations and their drawing points, controllers, batches (parallel, GIL released), errors."""

from __future__ import annotations

import math
import threading
import time

import numpy as np
import pytest
import scipy.integrate
import scipy.optimize

import bipedyn as bd


@pytest.fixture(scope="module")
def slope() -> bd.Biped:
    return bd.Biped.paper_slope()


@pytest.fixture(scope="module")
def slope_gait(slope: bd.Biped) -> bd.Gait:
    return slope.fixed_point()


@pytest.mark.parametrize("walker", [bd.Biped.paper_slope(), bd.SimplestWalker(), bd.Biped.paper_flat_ground()],
                         ids=["paper_slope", "simplest", "flat_ground"])
def test_fsolve_finds_the_native_fixed_point(walker: bd.Walker) -> None:
    native = walker.fixed_point()
    assert native.residual < 1e-10
    # factor=1 bounds fsolve's first step to the size of the guess (scipy's default, 100, throws the powered
    # walker's first trial state far outside its basin, where the stride map is a fall, not a number).
    x = scipy.optimize.fsolve(lambda x: walker.stride(x) - x, walker.guess(), xtol=1e-10, factor=1.0)
    np.testing.assert_allclose(x, native.x, atol=1e-10, rtol=0)
    np.testing.assert_allclose(walker.stride(native.x), native.x, atol=1e-10)


def garcia_stride(gamma: float, x0: np.ndarray) -> np.ndarray:
    """The simplest walker written from Garcia, Chatterjee, Ruina & Coleman (1998), eq. 3–4 and the heel-strike
    transition (eq. 5): θ̈ = sin(θ − γ), φ̈ = sin φ (θ̇² − cos(θ − γ)) + sin(θ − γ); collision when
    φ − 2θ = 0 with the swing foot ahead (φ < 0); θ⁺ = −θ⁻, θ̇⁺ = cos 2θ⁻ θ̇⁻, φ⁺ = −2θ⁻,
    φ̇⁺ = cos 2θ⁻ (1 − cos 2θ⁻) θ̇⁻."""

    def rhs(_t: float, y: np.ndarray) -> list[float]:
        th, thd, ph, phd = y
        s, c = math.sin(th - gamma), math.cos(th - gamma)
        return [thd, s, phd, s + math.sin(ph) * (thd * thd - c)]

    def legs_cross(_t: float, y: np.ndarray) -> float:
        return float(y[2])

    def collision(_t: float, y: np.ndarray) -> float:
        return float(y[2] - 2.0 * y[0])

    legs_cross.terminal, legs_cross.direction = True, -1  # type: ignore[attr-defined]
    collision.terminal, collision.direction = True, 1  # type: ignore[attr-defined]
    opts = dict(method="DOP853", rtol=1e-12, atol=1e-12)
    a = scipy.integrate.solve_ivp(rhs, (0.0, 20.0), x0, events=legs_cross, **opts)
    assert a.status == 1
    b = scipy.integrate.solve_ivp(rhs, (a.t[-1], 20.0), a.y[:, -1], events=collision, **opts)
    assert b.status == 1
    th, thd, _, _ = b.y_events[0][0]
    c2 = math.cos(2 * th)
    return np.array([-th, c2 * thd, -2 * th, c2 * (1 - c2) * thd])


@pytest.mark.parametrize("gamma", [0.004, 0.009, 0.014])
def test_simplest_stride_matches_independent_solve_ivp(gamma: float) -> None:
    w = bd.SimplestWalker(gamma=gamma, options=bd.StrideOptions(rtol=1e-12, atol=1e-12))
    x0 = w.fixed_point().x + np.array([0.003, -0.002, 0.006, 0.001])
    x0[2] = 2 * x0[0]  # on the section: just after a heel strike
    np.testing.assert_allclose(w.stride(x0), garcia_stride(gamma, x0), atol=1e-8, rtol=0)


def test_simplest_walker_matches_garcia_1998_published_gait() -> None:
    # Garcia et al. 1998, section 4: at γ = 0.009 the stable gait is θ* = 0.2003, θ̇* = −0.1998, with
    # eigenvalues −0.19 ± 0.58i (their Table/Fig. 4 values, 4 digits).
    g = bd.SimplestWalker(gamma=0.009).fixed_point()
    np.testing.assert_allclose(g.x[:2], [0.2003, -0.1998], atol=1e-4)
    assert g.stable
    lead = g.eigenvalues[0]
    assert abs(lead.real + 0.19) < 0.01 and abs(abs(lead.imag) - 0.58) < 0.05


def test_jacobian_routes_and_eigenvalues(slope: bd.Biped, slope_gait: bd.Gait) -> None:
    x = slope_gait.x
    Jc = slope.stride_jacobian(x)
    Jv = slope.stride_jacobian(x, method="variational")
    assert Jc.shape == (4, 4)
    np.testing.assert_allclose(Jc, Jv, atol=2e-5)
    # Our own central differences of the stride map (h = 1e-5) equal the native ones.
    h = 1e-5
    fd = np.column_stack([(slope.stride(x + h * e) - slope.stride(x - h * e)) / (2 * h) for e in np.eye(4)])
    np.testing.assert_allclose(Jc, fd, atol=1e-12)
    ev = slope.eigenvalues(x, method="variational")
    np.testing.assert_allclose(np.sort_complex(ev), np.sort_complex(np.linalg.eigvals(Jv)), atol=1e-9)
    np.testing.assert_allclose(np.abs(slope_gait.eigenvalues), np.abs(np.linalg.eigvals(slope_gait.jacobian)), atol=1e-9)
    assert slope_gait.spectral_radius == pytest.approx(np.abs(slope_gait.eigenvalues).max())


def test_stride_n_and_step(slope: bd.Biped, slope_gait: bd.Gait) -> None:
    x = slope_gait.x + 1e-3
    np.testing.assert_allclose(slope.stride_n(x, 2), slope.stride(slope.stride(x)), atol=1e-12)
    s = slope.step(x)
    assert not s.fell and s.fall_kind is None and s.step_time > 0 and s.step_length > 0
    np.testing.assert_array_equal(s.x, slope.stride(x))
    assert s.x_strike is not None and s.rhs_evals > 0


def test_rimless_wheel_closed_form() -> None:
    w = bd.RimlessWheel(spokes=8, l=1.0, g=1.0, gamma=0.1)
    x_exact, eig = w.fixed_point_closed_form()
    g = w.fixed_point()
    np.testing.assert_allclose(g.x, x_exact, atol=1e-9)
    alpha = math.pi / 8
    assert eig == pytest.approx(math.cos(2 * alpha) ** 2, rel=1e-12)
    assert np.abs(g.eigenvalues).max() == pytest.approx(eig, abs=1e-6)


def test_compass_gait_walks() -> None:
    w = bd.CompassGait()
    g = w.fixed_point()
    assert g.period_time > 0 and g.period_length > 0 and g.stability in ("stable", "unstable", "marginal")


def test_simulation_arrays_and_points(slope: bd.Biped, slope_gait: bd.Gait) -> None:
    sim = slope.simulate(slope_gait.x, 3, dt=0.05)
    n = len(sim.t)
    assert sim.x.shape == (n, 4) and sim.q.shape == (n, 2) and sim.u.shape == (n, 2)
    np.testing.assert_array_equal(sim.q, sim.x[:, [0, 2]])
    np.testing.assert_array_equal(sim.u, sim.x[:, [1, 3]])
    assert sim.points.shape == (n, len(slope.point_names), 2)
    assert sim.contact.shape == sim.phase.shape == sim.step_index.shape == (n,)
    assert len(sim.step_t) == 3 and sim.stop == "steps_done" and sim.fall is None
    np.testing.assert_allclose(sim.step_x[0], slope.stride(slope_gait.x), atol=1e-9)
    np.testing.assert_allclose(sim.step_length, slope_gait.period_length, atol=1e-8)
    assert np.all(np.diff(sim.t) >= 0)
    assert len(sim.event_t) == len(sim.event_name) == len(sim.event_action) == sim.event_x.shape[0]
    assert "jumped" in sim.event_action
    # Geometry (independent route): point feet, unit legs, slope γ: the hip is at cos(q1) above the slope
    # along its normal; the stance contacts lie on the ground line through the origin.
    gam = slope.gamma
    normal = np.array([math.sin(gam), math.cos(gam)])
    hip_h = (sim.points[:, 3] - sim.points[:, 0]) @ normal
    np.testing.assert_allclose(hip_h, np.cos(sim.q[:, 0]), atol=1e-12)
    contacts = sim.points[:, 0]
    np.testing.assert_allclose(contacts @ normal, 0.0, atol=1e-12)
    # At each heel strike (pre-impact sample) the swing foot touches the ground one step length ahead.
    for k, ts in enumerate(sim.step_t):
        i = int(np.flatnonzero(sim.t == ts)[0])
        foot = sim.points[i, 6]
        assert abs(foot @ normal) < 1e-9
        along = (foot - sim.points[i, 0]) @ np.array([math.cos(gam), -math.sin(gam)])
        assert along == pytest.approx(sim.step_length[k], abs=1e-9)


def test_round_feet_contact_rolls(slope_gait: bd.Gait) -> None:
    w = bd.Biped.paper_flat_ground()
    g = w.fixed_point()
    sim = w.simulate(g.x, 2, dt=0.05)
    r = w.foot_radius
    assert r == 0.2
    # The foot centre is r above the contact; the contact moves by r (q1_start − q1) within a step.
    np.testing.assert_allclose(sim.points[:, 1, 1] - sim.points[:, 0, 1], r, atol=1e-12)
    first = sim.step_index == 0
    np.testing.assert_allclose(sim.points[first, 0, 0], r * (g.x[0] - sim.q[first, 0]), atol=1e-12)


def test_simulate_until_fall() -> None:
    w = bd.SimplestWalker(gamma=0.009)
    sim = w.simulate([0.05, -0.9, 0.1, 0.0], 5)
    assert sim.stop == "fell" and sim.fall is not None and isinstance(sim.fall["kind"], str)


def test_fell_error_and_fall_result() -> None:
    w = bd.SimplestWalker()
    bad = [0.05, -0.9, 0.1, 0.0]
    with pytest.raises(bd.Fell) as e:
        w.stride(bad)
    assert e.value.kind in ("stance_leg_horizontal", "swing_foot_below_ground", "no_heel_strike")
    s = w.step(bad)
    assert s.fell and s.fall_kind == e.value.kind and math.isnan(s.step_length)
    with pytest.raises(bd.Fell):
        w.fixed_point(bad)


def test_parameter_validation_and_repr() -> None:
    with pytest.raises(bd.InvalidParameter, match="BipedParams.l") as e:
        bd.Biped(l=-1.0)
    assert isinstance(e.value, ValueError) and e.value.value == -1.0
    with pytest.raises(bd.InvalidParameter, match="gamma"):
        bd.SimplestWalker(gamma=2.0)
    with pytest.raises(bd.InvalidParameter):
        bd.RimlessWheel(spokes=2)
    with pytest.raises(bd.InvalidParameter, match="rtol"):
        bd.StrideOptions(rtol=0.0)
    with pytest.raises(bd.InvalidParameter, match="h"):
        bd.StrideOptions(method="rk4")
    with pytest.raises(bd.InvalidParameter, match="method"):
        bd.StrideOptions(method="euler")  # type: ignore[arg-type]
    with pytest.raises(bd.InvalidParameter, match="HipPd.p"):
        bd.HipPD(p=math.nan)
    with pytest.raises(TypeError):
        bd.Biped(controller=3)
    env = {k: getattr(bd, k) for k in ("Biped", "SimplestWalker", "CompassGait", "RimlessWheel", "HipPD")}
    for w in (bd.Biped.paper_flat_ground(), bd.SimplestWalker(gamma=0.01), bd.CompassGait(), bd.RimlessWheel()):
        again = eval(repr(w), env)
        assert type(again) is type(w) and again.params == w.params and repr(again) == repr(w)
    assert bd.Biped.paper_slope().params["M"] == 1000.0


def test_size_and_finiteness_errors(slope: bd.Biped) -> None:
    with pytest.raises(bd.SizeMismatch, match="length 4"):
        slope.stride([0.1, 0.2])
    with pytest.raises(bd.NonFinite):
        slope.stride([0.1, math.nan, 0.2, 0.0])
    with pytest.raises(bd.SizeMismatch, match=r"\(N, 4\)"):
        slope.stride_batch(np.zeros((3, 2)))
    with pytest.raises(bd.InvalidParameter, match="threads"):
        slope.stride_batch(np.zeros((3, 4)), threads=0)


def test_with_slope_and_options(slope: bd.Biped) -> None:
    s2 = slope.with_slope(0.012)
    assert isinstance(s2, bd.Biped) and s2.gamma == 0.012 and s2.params["M"] == 1000.0
    assert "gamma=0.012" in repr(s2)
    rk = slope.with_options(bd.StrideOptions(method="rk4", h=0.01))
    assert rk.options.method == "rk4"
    g = slope.fixed_point()
    assert np.abs(rk.stride(g.x) - g.x).max() < 1e-5  # RK4 at h = 0.01 agrees with DOP853 to its order


def test_paper_gains_with_the_paper_sign_walk_the_flat_ground() -> None:
    # Issue 10 item 2: positive gains stabilise (with the old sign this walker fell at t ≈ 2.11).
    w = bd.Biped.paper_flat_ground(controller=bd.HipPD(p=0.1, d=0.5, q3_ref=0.0))
    g = w.fixed_point()
    assert g.x[0] == pytest.approx(0.165057141585, abs=1e-8)
    assert max(abs(z) for z in g.eigenvalues) < 1.0
    # These are the defaults (from the Rust HipPd::default), and the default flat-ground walker walks with them.
    assert (bd.HipPD().p, bd.HipPD().d, bd.HipPD().q3_ref) == (0.1, 0.5, 0.0)
    assert bd.Biped.paper_flat_ground().fixed_point().x[0] == pytest.approx(0.165057141585, abs=1e-8)


def test_hip_pd_and_python_callable_controller_agree() -> None:
    p, d, ref = 0.2, 0.4, -10.0  # the reference is never crossed: the machine stays in HipSwing
    pd = bd.Biped.paper_flat_ground(controller=bd.HipPD(p=p, d=d, q3_ref=ref))
    calls = []

    def law(t: float, x: np.ndarray) -> float:
        calls.append(t)
        # The generalised force of q3: −T_h, T_h = −p (q3 − q3_ref) − d u1 the paper's law and sign.
        return p * (x[2] - ref) + d * x[1]

    py = bd.Biped.paper_flat_ground(controller=law)
    x0 = np.array([0.19, -0.23, 0.38, -0.1])
    assert bd.HipPD(p=p, d=d, q3_ref=ref).torque(0, x0) == pytest.approx(law(0.0, x0))
    s1, s2 = pd.step(x0), py.step(x0)
    assert s1.fell == s2.fell
    np.testing.assert_allclose(s2.x, s1.x, atol=1e-12)
    assert calls and all(isinstance(t, float) for t in calls)


def test_python_controller_exception_propagates() -> None:
    def broken(t: float, x: np.ndarray) -> float:
        raise ValueError("controller failed on purpose")

    w = bd.Biped.paper_flat_ground(controller=broken)
    with pytest.raises(ValueError, match="on purpose"):
        w.stride(w.guess())
    with pytest.raises(ValueError, match="on purpose"):  # and the walker is usable (the error was consumed)
        w.stride(w.guess())


def test_stride_batch_equals_one_by_one(slope: bd.Biped, slope_gait: bd.Gait, rng: np.random.Generator) -> None:
    X = slope_gait.x + 0.01 * rng.normal(size=(12, 4))
    X[3] = [0.05, -0.9, 0.1, 0.0]  # falls
    for threads in (1, 2):
        b = slope.stride_batch(X, threads=threads)
        assert b.x.shape == (12, 4) and b.fell.shape == (12,)
        for i, x in enumerate(X):
            s = slope.step(x)
            assert b.fell[i] == s.fell and b.fall_kind[i] == s.fall_kind
            if s.fell:
                assert np.isnan(b.x[i]).all()
            else:
                np.testing.assert_array_equal(b.x[i], s.x)
                assert b.time[i] == s.step_time and b.length[i] == s.step_length
    X[:6] = slope_gait.x + 1e-4 * rng.normal(size=(6, 4))
    X[3] = [0.05, -0.9, 0.1, 0.0]
    b2 = slope.stride_batch(X[:6], n=2)
    for i in range(6):
        if b2.fell[i]:
            with pytest.raises(bd.Fell):
                slope.stride_n(X[i], 2)
        else:
            np.testing.assert_array_equal(b2.x[i], slope.stride_n(X[i], 2))
    assert b2.fell[3] and not b2.fell.all()


def test_simulate_batch_equals_one_by_one(slope: bd.Biped, slope_gait: bd.Gait) -> None:
    X = np.stack([slope_gait.x, slope_gait.x * 1.01, slope_gait.x * 0.99])
    sims = slope.simulate_batch(X, 2, dt=0.1, threads=2, progress=True)
    assert len(sims) == 3
    for x, s in zip(X, sims):
        one = slope.simulate(x, 2, dt=0.1)
        np.testing.assert_array_equal(s.t, one.t)
        np.testing.assert_array_equal(s.x, one.x)
        np.testing.assert_array_equal(s.points, one.points)


def test_batch_releases_the_gil(slope: bd.Biped, slope_gait: bd.Gait) -> None:
    X = np.tile(slope_gait.x, (4000, 1))
    ticks = []
    stop = threading.Event()

    def ticker() -> None:
        while not stop.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    th = threading.Thread(target=ticker)
    th.start()
    try:
        t0 = time.perf_counter()
        slope.stride_batch(X, threads=1)
        t1 = time.perf_counter()
    finally:
        stop.set()
        th.join()
    during = [t for t in ticks if t0 < t < t1]
    assert t1 - t0 > 0.05 and len(during) >= 5, (t1 - t0, len(during))


def test_continuation_and_diagram() -> None:
    w = bd.SimplestWalker(gamma=0.009)
    b = w.continuation(w.fixed_point().x, 0.0165, 16)
    assert b.x.shape == (len(b.gamma), 4) and b.eigenvalues.shape == (len(b.gamma), 4)
    assert b.gamma[0] == 0.009 and b.lost is None
    kinds = [k for _, k in b.bifurcations]
    assert "period_doubling" in kinds
    gpd = [g for g, k in b.bifurcations if k == "period_doubling"][0]
    assert 0.0145 < gpd < 0.0155  # Garcia et al. 1998: period doubling near γ = 0.0151
    d = w.bifurcation_diagram([0.012, 0.0165, 0.017], transient=400, record=8)
    assert d.stance_angles.shape == (3, 8) and list(d.period) == [1, 2, 2] and d.fell == [None] * 3


def test_native_timing_hook(slope: bd.Biped, slope_gait: bd.Gait) -> None:
    assert 0 < slope._native_stride_seconds(slope_gait.x, 3) < 1.0
