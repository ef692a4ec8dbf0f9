"""Batched lockstep integrator: closed-form solutions, SciPy's RK45, diffrax through simulate.

Every call here uses the same lane count and model, so each static configuration (per-lane,
shared, ground stop, control jumps, chunked) compiles once.
"""

from __future__ import annotations

import equinox as eqx
import jax.numpy as jnp
import numpy as np
import pytest
from scipy.integrate import solve_ivp

from jaxflight.batch import (
    BATCH_STATUSES,
    GROUND_CONTACT,
    SUCCESS,
    integrate_batch,
)
from jaxflight.controls import Constant, Offset, Pulse
from jaxflight.dynamics import PointMassLongitudinal
from jaxflight.errors import OutOfRangeError
from jaxflight.simulate import GroundContact, simulate

PM = PointMassLongitudinal()
N_LANES = 6
G = 9.8  # PaperPlane gravity, m/s^2 (Stengel's PaperPlane.m)


def _lanes(V0, gamma0, h0=2.0):
    V0 = np.broadcast_to(np.asarray(V0, dtype=float), (N_LANES,))
    gamma0 = np.broadcast_to(np.asarray(gamma0, dtype=float), (N_LANES,))
    return np.stack([V0, gamma0, np.full(N_LANES, h0), np.zeros(N_LANES)], axis=1)


@pytest.fixture(scope="module")
def vacuum(paperplane):
    """The PaperPlane with its aerodynamics off (no lift, no drag)."""
    zero = jnp.asarray(0.0)
    return eqx.tree_at(
        lambda a: (a.aero.CD0, a.aero.CLalpha, a.aero.epsilon, a.aero.CL0),
        paperplane,
        (zero, zero, zero, zero),
    )


@pytest.fixture(scope="module")
def glide_point(paperplane):
    """(alpha, V*, gamma*) of the equilibrium glide at (L/D)max for the parabolic polar:
    CL* = sqrt(CD0/eps), CD* = 2 CD0, tan(gamma*) = -CD*/CL*, V* = sqrt(2 m g cos(gamma*) /
    (rho S CL*)) (Stengel, Flight Dynamics, sec. 2.3)."""
    a = paperplane.aero
    CL = np.sqrt(float(a.CD0) / float(a.epsilon))
    CD = 2.0 * float(a.CD0)
    gamma = -np.arctan(CD / CL)
    m, S, rho = float(paperplane.mass.mass), float(paperplane.geometry.S), 1.225
    V = np.sqrt(2.0 * m * G * np.cos(gamma) / (rho * S * CL))
    return CL / float(a.CLalpha), V, gamma


def _numpy_point_mass(aircraft, alpha):
    a = aircraft.aero
    CL = float(a.CL0) + float(a.CLalpha) * alpha
    CD = float(a.CD0) + float(a.epsilon) * CL**2
    m, S, rho = float(aircraft.mass.mass), float(aircraft.geometry.S), 1.225

    def rhs(t, x):
        V, gamma = x[0], x[1]
        qS = 0.5 * rho * V * V * S
        return np.array(
            [
                -CD * qS / m - G * np.sin(gamma),
                (CL * qS - m * G * np.cos(gamma)) / (m * V),
                V * np.sin(gamma),
                V * np.cos(gamma),
            ]
        )

    return rhs


@pytest.mark.parametrize("step_size", ["per_lane", "shared"])
def test_vacuum_trajectory_closed_form(vacuum, step_size):
    """Aero off: a projectile, vx = V0 cos(g0), vz = V0 sin(g0) - g t, h = h0 + V0 sin(g0) t -
    g t^2 / 2, r = V0 cos(g0) t."""
    V0 = np.linspace(3.0, 12.0, N_LANES)
    g0 = np.linspace(-0.3, 0.6, N_LANES)
    t1 = 0.8
    sol = integrate_batch(
        PM,
        vacuum,
        _lanes(V0, g0),
        Constant(jnp.array([0.1, 0.0])),
        t1,
        rtol=1e-11,
        atol=1e-12,
        step_size=step_size,
    )
    vx, vz = V0 * np.cos(g0), V0 * np.sin(g0) - G * t1
    expected = np.stack(
        [
            np.hypot(vx, vz),
            np.arctan2(vz, vx),
            2.0 + V0 * np.sin(g0) * t1 - 0.5 * G * t1**2,
            vx * t1,
        ],
        axis=1,
    )
    np.testing.assert_allclose(np.asarray(sol.x), expected, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(np.asarray(sol.t), t1)
    assert np.all(np.asarray(sol.status) == SUCCESS)
    if step_size == "shared":
        assert len(set(np.asarray(sol.n_accepted).tolist())) == 1


def test_equilibrium_glide_stays_put(paperplane, glide_point):
    alpha, V, gamma = glide_point
    t1 = 3.0
    sol = integrate_batch(
        PM,
        paperplane,
        _lanes(V, gamma, h0=10.0),
        Constant(jnp.array([alpha, 0.0])),
        t1,
        rtol=1e-10,
        atol=1e-12,
    )
    x = np.asarray(sol.x)
    np.testing.assert_allclose(x[:, 0], V, rtol=1e-9)
    np.testing.assert_allclose(x[:, 1], gamma, rtol=1e-9)
    np.testing.assert_allclose(x[:, 2], 10.0 + V * np.sin(gamma) * t1, rtol=1e-9)
    np.testing.assert_allclose(x[:, 3], V * np.cos(gamma) * t1, rtol=1e-9)


@pytest.mark.parametrize(("method", "scipy_method"), [("dopri5", "RK45"), ("dop853", "DOP853")])
def test_per_lane_matches_scipy_step_for_step(paperplane, method, scipy_method):
    """With SciPy's step-size rule (step_controller="i") the per-lane integrator uses the same
    pair, error norm and step-size rule as solve_ivp's RK45 or DOP853, so at equal tolerances
    it reproduces solve_ivp's result to round-off, not merely to the tolerance, in the same
    number of steps."""
    alpha = 0.17
    x0 = _lanes(np.linspace(2.0, 7.0, N_LANES), -0.18)
    sol = integrate_batch(
        PM,
        paperplane,
        x0,
        Constant(jnp.array([alpha, 0.0])),
        6.0,
        method=method,
        step_controller="i",
    )
    rhs = _numpy_point_mass(paperplane, alpha)
    for i in range(N_LANES):
        ref = solve_ivp(rhs, (0.0, 6.0), x0[i], method=scipy_method, rtol=1e-6, atol=1e-9)
        np.testing.assert_allclose(np.asarray(sol.x[i]), ref.y[:, -1], rtol=1e-10, atol=1e-10)
        assert int(sol.n_accepted[i]) == ref.t.size - 1


@pytest.mark.parametrize("method", ["dopri5", "dop853"])
def test_pi_control_within_tolerance_of_tight_reference(paperplane, method):
    """The default PI step-size control (Hairer's DOPRI5 beta = 0.04; none for DOP853) keeps
    the result within the tolerance of a tight DOP853 reference."""
    alpha = 0.17
    x0 = _lanes(np.linspace(2.0, 7.0, N_LANES), -0.18)
    sol = integrate_batch(PM, paperplane, x0, Constant(jnp.array([alpha, 0.0])), 6.0, method=method)
    rhs = _numpy_point_mass(paperplane, alpha)
    for i in range(N_LANES):
        ref = solve_ivp(rhs, (0.0, 6.0), x0[i], method="DOP853", rtol=1e-13, atol=1e-13)
        np.testing.assert_allclose(np.asarray(sol.x[i]), ref.y[:, -1], rtol=2e-5, atol=2e-5)


def test_shared_steps_within_tolerance_of_tight_reference(paperplane):
    alpha = 0.17
    x0 = _lanes(np.linspace(2.0, 7.0, N_LANES), -0.18)
    sol = integrate_batch(
        PM, paperplane, x0, Constant(jnp.array([alpha, 0.0])), 6.0, step_size="shared"
    )
    rhs = _numpy_point_mass(paperplane, alpha)
    for i in range(N_LANES):
        ref = solve_ivp(rhs, (0.0, 6.0), x0[i], method="DOP853", rtol=1e-13, atol=1e-13)
        np.testing.assert_allclose(np.asarray(sol.x[i]), ref.y[:, -1], rtol=2e-5, atol=2e-5)


def test_ground_contact_agrees_with_simulate(paperplane):
    """Each lane stops on the ground (h = 0) where diffrax's event location in
    jaxflight.simulate puts the contact, in time and state."""
    alpha = 0.17
    V0 = np.linspace(2.5, 6.5, N_LANES)
    x0 = _lanes(V0, 0.0)
    control = Constant(jnp.array([alpha, 0.0]))
    stop = integrate_batch(
        PM, paperplane, x0, control, 6.0, rtol=1e-10, atol=1e-12, ground_stop=True
    )
    assert stop.status_names() == ["ground contact"] * N_LANES
    assert np.all(np.asarray(stop.status) == GROUND_CONTACT)
    np.testing.assert_allclose(np.asarray(stop.x[:, 2]), 0.0, atol=1e-9)
    for i in (0, N_LANES - 1):  # one compilation, two lanes
        ev = simulate(
            PM,
            paperplane,
            x0[i],
            control,
            6.0,
            n_out=2,
            rtol=1e-10,
            atol=1e-12,
            events=[GroundContact()],
        )
        assert ev.status == "ground contact"
        assert float(stop.t[i]) == pytest.approx(ev.t_end, abs=1e-7)
        np.testing.assert_allclose(np.asarray(stop.x[i]), ev.final_state, rtol=1e-6, atol=1e-7)


def test_control_jump_lands_on_pulse_edges(paperplane):
    """An angle-of-attack pulse from 0.3 s to 0.7 s: the steps end on the jumps, and the
    result matches SciPy integrating the three constant-control pieces separately."""
    base, bump = 0.12, 0.08
    control = Offset(jnp.array([base, 0.0]), Pulse(jnp.array([bump, 0.0]), 0.3, 0.7))
    x0 = _lanes(np.linspace(3.0, 6.0, N_LANES), -0.1)
    sol = integrate_batch(
        PM, paperplane, x0, control, 1.5, rtol=1e-10, atol=1e-12, jump_ts=[0.3, 0.7]
    )
    pieces = [(0.0, 0.3, base), (0.3, 0.7, base + bump), (0.7, 1.5, base)]
    for i in range(N_LANES):
        x = x0[i]
        for ta, tb, alpha in pieces:
            r = solve_ivp(
                _numpy_point_mass(paperplane, alpha),
                (ta, tb),
                x,
                method="DOP853",
                rtol=1e-13,
                atol=1e-13,
            )
            x = r.y[:, -1]
        np.testing.assert_allclose(np.asarray(sol.x[i]), x, rtol=1e-8, atol=1e-9)


def test_batched_aircraft_axis(paperplane, vacuum):
    """Lanes with different aircraft (here: aero on and off) through aircraft_axis=0."""
    stacked = jax_tree_stack([paperplane if i % 2 else vacuum for i in range(N_LANES)])
    x0 = _lanes(5.0, 0.2)
    control = Constant(jnp.array([0.17, 0.0]))
    sol = integrate_batch(PM, stacked, x0, control, 0.5, aircraft_axis=0, rtol=1e-10, atol=1e-12)
    on = integrate_batch(PM, paperplane, x0, control, 0.5, rtol=1e-10, atol=1e-12)
    off = integrate_batch(PM, vacuum, x0, control, 0.5, rtol=1e-10, atol=1e-12)
    for i in range(N_LANES):
        ref = on if i % 2 else off
        np.testing.assert_allclose(np.asarray(sol.x[i]), np.asarray(ref.x[i]), rtol=1e-9)


def jax_tree_stack(trees):
    import jax

    return jax.tree_util.tree_map(lambda *xs: jnp.stack([jnp.asarray(x) for x in xs]), *trees)


_TWO_DEVICES = """
import json
import numpy as np, jax, jax.numpy as jnp
from jaxflight.aircraft import load_aircraft
from jaxflight.batch import integrate_batch
from jaxflight.controls import Constant
from jaxflight.dynamics import PointMassLongitudinal
n = 7
x0 = np.stack([np.linspace(2, 7, n), np.full(n, -0.18), np.full(n, 2.0), np.zeros(n)], 1)
sol = integrate_batch(PointMassLongitudinal(), load_aircraft("paperplane"), x0,
                      Constant(jnp.array([0.17, 0.0])), 6.0, devices="auto", chunk_size=3,
                      step_controller="i")
print(json.dumps({"devices": jax.device_count(), "x": np.asarray(sol.x).tolist(),
                  "x0": x0.tolist(), "status": np.asarray(sol.status).tolist()}))
"""


def test_lanes_split_over_two_cpu_devices(paperplane):
    """With two host devices the lanes are split between them (shard_map, padded to an even
    count), and on each device into groups of 3 (lax.map, the last group padded); each lane
    still reproduces SciPy's RK45 to round-off."""
    import json
    import os
    import subprocess
    import sys

    env = dict(os.environ, XLA_FLAGS="--xla_force_host_platform_device_count=2")
    out = subprocess.run(
        [sys.executable, "-c", "import jaxflight\n" + _TWO_DEVICES],
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
        check=True,
    )
    r = json.loads(out.stdout.strip().splitlines()[-1])
    assert r["devices"] == 2
    assert r["status"] == [SUCCESS] * 7
    rhs = _numpy_point_mass(paperplane, 0.17)
    for x0, x in zip(r["x0"], r["x"], strict=True):
        ref = solve_ivp(rhs, (0.0, 6.0), x0, method="RK45", rtol=1e-6, atol=1e-9)
        np.testing.assert_allclose(x, ref.y[:, -1], rtol=1e-10, atol=1e-10)


def test_max_steps_status(paperplane):
    x0 = _lanes(np.linspace(2.0, 7.0, N_LANES), -0.18)
    sol = integrate_batch(PM, paperplane, x0, Constant(jnp.array([0.17, 0.0])), 6.0, max_steps=5)
    assert set(sol.status_names()) == {BATCH_STATUSES[2]}
    assert np.all(np.asarray(sol.t) < 6.0)


def test_bad_requests(paperplane):
    c = Constant(jnp.array([0.17, 0.0]))
    x0 = _lanes(4.0, -0.1)
    with pytest.raises(ValueError, match="step_size"):
        integrate_batch(PM, paperplane, x0, c, 1.0, step_size="adaptive")
    with pytest.raises(ValueError, match="ground_stop"):
        integrate_batch(PM, paperplane, x0, c, 1.0, step_size="shared", ground_stop=True)
    with pytest.raises(ValueError, match="method"):
        integrate_batch(PM, paperplane, x0, c, 1.0, method="rk4")
    with pytest.raises(ValueError, match="step_controller"):
        integrate_batch(PM, paperplane, x0, c, 1.0, step_controller="pid")
    with pytest.raises(ValueError, match="must exceed"):
        integrate_batch(PM, paperplane, x0, c, 0.0)
    with pytest.raises(ValueError, match=r"\(B, 4\)"):
        integrate_batch(PM, paperplane, x0[:, :3], c, 1.0)
    with pytest.raises(ValueError, match="rtol"):
        integrate_batch(PM, paperplane, x0, c, 1.0, rtol=0.0)
    with pytest.raises(ValueError, match="chunk_size"):
        integrate_batch(PM, paperplane, x0, c, 1.0, chunk_size=0)
    from jaxflight.controls import PiecewiseLinear

    table = PiecewiseLinear([0.0, 1.0], [[0.17, 0.0], [0.17, 0.0]])
    with pytest.raises(OutOfRangeError, match="control table"):
        integrate_batch(PM, paperplane, x0, table, 2.0)


def test_forward_mode_derivative_matches_central_differences(paperplane):
    """d(final state)/d(V0) by jax.jvp through the loop against central differences."""
    import jax

    control = Constant(jnp.array([0.17, 0.0]))
    x0 = jnp.asarray(_lanes(np.linspace(3.0, 6.0, N_LANES), -0.1))
    dx0 = jnp.zeros_like(x0).at[:, 0].set(1.0)

    def final(x):
        return integrate_batch(PM, paperplane, x, control, 1.0, rtol=1e-10, atol=1e-12).x

    _, tangent = jax.jvp(final, (x0,), (dx0,))
    eps = 1e-5
    fd = (final(x0 + eps * dx0) - final(x0 - eps * dx0)) / (2 * eps)
    np.testing.assert_allclose(np.asarray(tangent), np.asarray(fd), rtol=1e-5, atol=1e-7)
