"""Batched integration: many flights of one dynamics model stepped together in one loop.

:func:`integrate_batch` integrates ``B`` initial states of any :mod:`jaxflight.dynamics` model at
once with an embedded explicit Runge-Kutta pair (``method``):

* ``"dopri5"`` (default): Dormand-Prince 5(4) (J. R. Dormand and P. J. Prince, "A family of
  embedded Runge-Kutta formulae", J. Comput. Appl. Math. 6(1), 1980; the coefficients below are
  those of that paper, as tabulated in Hairer, Norsett and Wanner, *Solving Ordinary
  Differential Equations I*, 2nd ed., 1993, Table II.5.2), SciPy's RK45: six evaluations a step;
* ``"dop853"``: Dormand-Prince 8(5,3) as in Hairer's DOP853 (ibid., sec. II.10), SciPy's
  DOP853, whose published coefficients it reads from ``scipy.integrate.DOP853``: twelve
  evaluations a step and far fewer steps (on the 6-DOF benchmark flight at rtol 1e-6, SciPy's
  DOP853 needs 1,972 evaluations to RK45's 2,662, and ends 75 times closer to a tight
  reference).

The whole batch is one system of shape ``(n_states, B)``: each stage evaluates the model's
right-hand side vmapped over the lanes, and the whole integration is a single
``lax.while_loop`` that keeps only the current state, so the cost is a few vectorised
right-hand-side evaluations per iteration and no per-lane control flow.

Step-size control follows Hairer, Norsett and Wanner (sec. II.4):

* error norm: root-mean-square over the state components of ``err_i / (atol + rtol max(|y_i|,
  |y_new_i|))`` (for DOP853, Hairer's blend of its fifth- and third-order estimates); a step is
  accepted when the norm is below 1;
* new step (``step_controller="i"``, SciPy's rule): ``h * min(10, 0.9 norm^(-1/(q+1)))`` after
  acceptance (at most ``h`` right after a rejection), ``h * max(0.2, 0.9 norm^(-1/(q+1)))`` after
  rejection, q the order of the error estimator (4 or 7); with it one lane takes exactly
  SciPy's steps at equal tolerances;
* ``step_controller="pi"`` (default): proportional-integral control, Hairer's DOPRI5 "Lund
  stabilisation" (K. Gustafsson, ACM TOMS 17(4), 1991): after acceptance the factor is
  ``0.9 norm^-(1/5 - 0.75 beta) norm_prev^beta`` with beta = 0.04, which damps the
  grow-reject cycle of the classic rule (on the 6-DOF benchmark flight 40 rejected steps of 428
  instead of 71 of 442); DOP853 keeps beta = 0, as Hairer's code does;
* first step: Hairer's starting-step algorithm (sec. II.4), one extra evaluation.

Two ways to share the work (``step_size``):

* ``"per_lane"`` (default): each lane has its own time and step size; an iteration advances every
  unfinished lane by one attempted step (finished lanes are masked). The loop runs for as many
  iterations as the lane needing the most attempts.
* ``"shared"``: all lanes share one time and one step size, set by the largest error norm over the
  batch (the batch is one ODE system under a max-norm over lanes). Every lane then takes as many
  steps as the hardest lane needs at each moment, so this usually costs more iterations; it is
  kept for comparison and for problems where lockstep outputs are wanted.

Ground contact (``ground_stop=True``): a lane stops where the model's altitude falls through
``ground_altitude`` (m). The crossing is located inside the step that brackets it by a secant
estimate followed by Newton corrections, each a real Runge-Kutta step from the current point
(so the final state is as accurate as any step, not an interpolant), until the altitude is within
``event_atol`` of the ground. This requires ``step_size="per_lane"``.

Controls may jump at ``jump_ts`` (s): a step that would cross a jump is shortened to end on it,
its last stages see the control just before the jump, and the next step starts afresh after it.

Large batches are integrated in groups of lanes small enough for each group's arrays to stay in
the processor's cache (``chunk_size``, one group after another), and split over several devices
when JAX has more than one (``devices``; on a CPU, ``XLA_FLAGS=
--xla_force_host_platform_device_count=N`` set before JAX starts gives N devices, one per core).
In the per-lane mode lanes are independent, so neither changes a result.

Only the final state of each lane is kept. The loop is differentiable in forward mode
(``jax.jvp``, ``jax.jacfwd``): step-size decisions carry no derivative, so the derivatives are
those of the Runge-Kutta map along the steps taken (and, with ``ground_stop``, of the contact
time and state). For reverse-mode gradients through a flight use
:func:`jaxflight.simulate.solve`.
"""

from __future__ import annotations

import functools
from typing import NamedTuple

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np
from jax.sharding import Mesh
from jax.sharding import PartitionSpec as P

try:  # JAX >= 0.6
    from jax import shard_map as _shard_map

    _SHARD_MAP_OPTIONS = {"check_vma": False}
except ImportError:  # pragma: no cover - older JAX
    from jax.experimental.shard_map import shard_map as _shard_map

    _SHARD_MAP_OPTIONS = {"check_rep": False}

from jaxflight._types import Array
from jaxflight.aircraft.model import Aircraft
from jaxflight.controls import AbstractControl, check_times
from jaxflight.dynamics.components import stack_components
from jaxflight.dynamics.models import AbstractDynamics

STEP_SIZE_MODES = ("per_lane", "shared")
BATCH_STATUSES = ("success", "ground contact", "max_steps", "step size too small")
SUCCESS, GROUND_CONTACT, MAX_STEPS, STEP_TOO_SMALL = range(4)

# --- Dormand-Prince 5(4) (Dormand & Prince 1980; Hairer et al. 1993, Table II.5.2) -------------
_C = (0.0, 1 / 5, 3 / 10, 4 / 5, 8 / 9, 1.0, 1.0)
_A = (
    (),
    (1 / 5,),
    (3 / 40, 9 / 40),
    (44 / 45, -56 / 15, 32 / 9),
    (19372 / 6561, -25360 / 2187, 64448 / 6561, -212 / 729),
    (9017 / 3168, -355 / 33, 46732 / 5247, 49 / 176, -5103 / 18656),
)
# fifth-order weights (the solution; equal to the seventh stage's row, "first same as last")
_B = (35 / 384, 0.0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84, 0.0)
# fifth- minus fourth-order weights: the local error estimate
_E = (
    71 / 57600,
    0.0,
    -71 / 16695,
    71 / 1920,
    -17253 / 339200,
    22 / 525,
    -1 / 40,
)
_SAFETY, _MIN_FACTOR, _MAX_FACTOR = 0.9, 0.2, 10.0
# PI control (Hairer's DOPRI5 with "Lund stabilisation"; Gustafsson 1991): the accepted-step
# factor is 0.9 err^-(1/5 - 0.75 beta) err_prev^beta with beta = 0.04 (Hairer, Norsett &
# Wanner, sec. II.4; on the 6-DOF benchmark flight beta 0.04-0.06 gave the fewest attempted
# steps, 0.08 and above more); err_prev is floored at 1e-4
_PI_BETA_DOPRI5 = 0.04
_PI_MIN_PREVIOUS_ERROR = 1e-4
STEP_CONTROLLERS = ("pi", "i")
METHODS = ("dopri5", "dop853")
_MAX_EVENT_ITERATIONS = 8
_AUTO_CHUNK_LANES = 256
# up to this many lanes the right-hand side's output is stacked in fused groups (_make_rhs);
# measured on a 2-core x86 CPU: 15 % faster for one lane, slower from four lanes on
_FUSED_STACK_MAX_LANES = 2


class BatchSolution(eqx.Module):
    """Final states of a batch of flights.

    Attributes:
        t: time (s) at which each lane stopped, shape (B,): ``t1``, or the ground-contact time.
        x: state of each lane at ``t``, shape (B, n_states) (SI, rad; the model's state order).
        status: per-lane code, shape (B,): index into :data:`BATCH_STATUSES` (0 success,
            1 ground contact, 2 max_steps reached, 3 step size too small).
        n_accepted: accepted steps per lane, shape (B,).
        n_rejected: rejected steps per lane, shape (B,).
        n_iterations: loop iterations (attempted steps of the slowest lane of each group of
            lanes), summed over the groups and devices (scalar).
    """

    t: Array
    x: Array
    status: Array
    n_accepted: Array
    n_rejected: Array
    n_iterations: Array

    def status_names(self) -> list[str]:
        """Per-lane status as strings (host-side)."""
        return [BATCH_STATUSES[int(s)] for s in np.asarray(self.status)]


def _rms(v: Array) -> Array:
    """Root-mean-square over the state axis (axis 0) of an (n, B) array -> (B,)."""
    return jnp.sqrt(jnp.mean(v * v, axis=0))


def _make_rhs(model: AbstractDynamics, aircraft, control, aircraft_axis, control_axis):
    """f(t (B,), y (n, B)) -> (n, B): the model's vector field vmapped over the lanes.

    Over many lanes the components are stacked as rows after the vmap, so that XLA computes
    each as one contiguous, vectorised row. Over a few lanes (a single flight) kernel launches
    dominate instead: the components are stacked inside the vmapped function by
    :func:`~jaxflight.dynamics.components.stack_components`, which XLA's CPU backend fuses with
    the code computing them.
    """
    in_axes = (0, 1, aircraft_axis, control_axis)

    def components(t, x, ac, ctl):
        return model.state_derivative_components(x, ctl(t, x), ac)

    def grouped(t, x, ac, ctl):
        return stack_components(components(t, x, ac, ctl))

    by_rows = jax.vmap(components, in_axes=in_axes, out_axes=0)
    by_groups = jax.vmap(grouped, in_axes=in_axes, out_axes=1)

    def rhs(t, y):
        if y.shape[1] > _FUSED_STACK_MAX_LANES:
            return jnp.stack(by_rows(t, y, aircraft, control))
        return by_groups(t, y, aircraft, control)

    return rhs


class _Tableau(NamedTuple):
    """An embedded explicit Runge-Kutta pair: nodes c, coefficients a (rows of the lower
    triangle), solution weights b, the order of the error estimator, and the error weights
    (``e`` for one estimate; ``e5`` and ``e3`` for DOP853's two)."""

    c: tuple[float, ...]
    a: tuple[tuple[float, ...], ...]
    b: tuple[float, ...]
    error_order: int
    e: tuple[float, ...] = ()
    e5: tuple[float, ...] = ()
    e3: tuple[float, ...] = ()
    pi_beta: float = 0.0


_DOPRI5 = _Tableau(c=_C[:6], a=_A, b=_B[:6], error_order=4, e=_E, pi_beta=_PI_BETA_DOPRI5)


@functools.cache
def _dop853() -> _Tableau:
    """Dormand and Prince's 8(5,3) pair as in Hairer's DOP853 (Hairer, Norsett & Wanner 1993,
    sec. II.10), with the coefficients SciPy publishes on its ``DOP853`` class (no PI term, as in
    Hairer's code)."""
    from scipy.integrate import DOP853

    n = DOP853.n_stages  # 12
    a = tuple(tuple(float(v) for v in DOP853.A[i, :i]) for i in range(n))
    return _Tableau(
        c=tuple(float(v) for v in DOP853.C[:n]),
        a=a,
        b=tuple(float(v) for v in DOP853.B),
        error_order=7,
        e5=tuple(float(v) for v in DOP853.E5[:n]),
        e3=tuple(float(v) for v in DOP853.E3[:n]),
    )


def _tableau(method: str) -> _Tableau:
    return _DOPRI5 if method == "dopri5" else _dop853()


def _weighted(ws, ks):
    """sum_i w_i k_i over the nonzero weights."""
    return sum(w * k for w, k in zip(ws, ks, strict=False) if w != 0.0)


def _rk_step(tab: _Tableau, f, t, y, k1, h, t_last, atol, rtol):
    """One step of the pair ``tab`` of size h (B,) from (t, y); stages at c = 1 are evaluated at
    ``t_last`` (t + h, or the instant before a control jump). Returns (y_new, f(y_new), error
    norm (B,)): the root-mean-square error relative to atol + rtol max(|y|, |y_new|), or for
    DOP853 Hairer's blend of its fifth- and third-order estimates."""
    hb = h[None, :]
    ks = [k1]
    for i in range(1, len(tab.c)):
        ti = t_last if tab.c[i] == 1.0 else t + tab.c[i] * h
        ks.append(f(ti, y + hb * _weighted(tab.a[i], ks)))
    y_new = y + hb * _weighted(tab.b, ks)
    k_new = f(t_last, y_new)
    scale = atol + rtol * jnp.maximum(jnp.abs(y), jnp.abs(y_new))
    if tab.e:
        norm = _rms(hb * _weighted(tab.e, ks + [k_new]) / scale)
    else:
        # Hairer's DOP853 norm: |h| e5^2 / sqrt(n (e5^2 + 0.01 e3^2)) (sums of squares)
        e5 = jnp.sum((_weighted(tab.e5, ks) / scale) ** 2, axis=0)
        e3 = jnp.sum((_weighted(tab.e3, ks) / scale) ** 2, axis=0)
        denominator = e5 + 0.01 * e3
        safe = jnp.where(denominator > 0.0, denominator, 1.0)
        norm = jnp.where(denominator > 0.0, jnp.abs(h) * e5 / jnp.sqrt(safe * y.shape[0]), 0.0)
    return y_new, k_new, norm


def _initial_step(f, t0, y0, f0, t1, rtol, atol, error_order):
    """Hairer, Norsett & Wanner (1993) sec. II.4 starting step, per lane (B,), for a pair whose
    error estimator has order ``error_order`` (as SciPy's ``select_initial_step``)."""
    interval = t1 - t0
    scale = atol + jnp.abs(y0) * rtol
    d0 = _rms(y0 / scale)
    d1 = _rms(f0 / scale)
    h0 = jnp.where((d0 < 1e-5) | (d1 < 1e-5), 1e-6, 0.01 * d0 / jnp.where(d1 > 0, d1, 1.0))
    h0 = jnp.minimum(h0, interval)
    f1 = f(t0 + h0, y0 + h0[None, :] * f0)
    d2 = _rms((f1 - f0) / scale) / h0
    dmax = jnp.maximum(d1, d2)
    h1 = jnp.where(
        dmax <= 1e-15,
        jnp.maximum(1e-6, h0 * 1e-3),
        (0.01 / jnp.where(dmax > 0, dmax, 1.0)) ** (1.0 / (error_order + 1)),
    )
    return jnp.minimum(jnp.minimum(100.0 * h0, h1), interval)


# Rows of the per-lane integer bookkeeping array carried by the loop. Per-lane scalars are kept
# in two stacked arrays (times and counters) rather than a dozen (B,) arrays, so each iteration
# updates them in two fused operations.
_PHASE, _STATUS, _REJECTED, _FRESH, _N_ACC, _N_REJ, _N_EVENT = range(7)


def _integrate_lanes(
    model,
    aircraft,
    control,
    x0,
    t0,
    t1,
    rtol,
    atol,
    jump_ts,
    ground_altitude,
    event_atol,
    dt0,
    max_steps,
    *,
    method,
    step_size,
    controller,
    ground_stop,
    aircraft_axis,
    control_axis,
):
    """The lockstep loop over one group of lanes, x0 of shape (B, n)."""
    tab = _tableau(method)
    f = _make_rhs(model, aircraft, control, aircraft_axis, control_axis)
    y0 = x0.T  # (n, B): each state component contiguous over the lanes
    n_lanes = y0.shape[1]
    t_init = jnp.full((n_lanes,), t0, dtype=y0.dtype)
    k1 = f(t_init, y0)
    if dt0 is None:
        h_init = _initial_step(f, t_init, y0, k1, t1, rtol, atol, tab.error_order)
    else:
        h_init = jnp.broadcast_to(jnp.asarray(dt0, dtype=y0.dtype), (n_lanes,))
    h_init = jax.lax.stop_gradient(h_init)
    shared = step_size == "shared"
    if shared:
        h_init = jnp.broadcast_to(jnp.min(h_init), (n_lanes,))

    def altitude(y):  # (n, B) -> (B,)
        return jax.vmap(model.altitude, in_axes=1)(y) - ground_altitude

    def altitude_rate(y, ydot):
        return jax.vmap(lambda x, v: jax.jvp(model.altitude, (x,), (v,))[1], in_axes=(1, 1))(
            y, ydot
        )

    # loop state: y (n, B), k1 = f(t, y) (n, B), th = [t, h] (2, B) with h the next step
    # (positive; signed while locating ground contact), flags (7, B) int32 rows _PHASE (0 stepping,
    # 1 locating ground contact, 2 finished), _STATUS, _REJECTED (the current step was rejected),
    # _FRESH (k1 must be re-evaluated after a control jump), counters; and the iteration count
    state = (
        y0,
        k1,
        jnp.stack([t_init, h_init, jnp.full_like(t_init, _PI_MIN_PREVIOUS_ERROR)]),
        jnp.zeros((7, n_lanes), dtype=jnp.int32),
        jnp.zeros((), dtype=jnp.int32),
    )

    def cond(s):
        return jnp.any(s[3][_PHASE] < 2) & (s[4] < max_steps)

    def body(s):
        y, k1, th, flags, it = s
        t, h_prev, err_prev = th[0], th[1], th[2]
        phase, status = flags[_PHASE], flags[_STATUS]
        was_rejected, fresh = flags[_REJECTED] != 0, flags[_FRESH] != 0
        if jump_ts is not None:
            k1 = jax.lax.cond(
                jnp.any(fresh),
                lambda: jnp.where(fresh[None, :], f(t, y), k1),
                lambda: k1,
            )
        stepping = phase == 0
        locating = phase == 1
        # step proposal: clip to t1 and to the next control jump
        t_value = jax.lax.stop_gradient(t)
        min_step = 10.0 * jnp.abs(jnp.nextafter(t_value, jnp.inf) - t_value)
        h = jnp.where(stepping, jnp.maximum(h_prev, min_step), h_prev)
        t_end = t + h
        to_end = stepping & (t_end >= t1)
        t_end = jnp.where(to_end, t1, t_end)
        t_last = t_end
        jumped = jnp.zeros_like(stepping)
        if jump_ts is not None:
            later = jnp.where(jump_ts[None, :] > t[:, None], jump_ts[None, :], jnp.inf)
            t_jump = jnp.min(later, axis=1)
            jumped = stepping & (t_end >= t_jump)
            t_end = jnp.where(jumped, t_jump, t_end)
            to_end = to_end & ~jumped
            t_before = jnp.nextafter(jax.lax.stop_gradient(t_jump), -jnp.inf)
            t_last = jnp.where(jumped, t_before, t_end)
        h = jnp.where(stepping, t_end - t, h)
        y_new, k_new, norm = _rk_step(tab, f, t, y, k1, h, t_last, atol, rtol)
        # step-size decisions carry no derivative: forward-mode derivatives are those of the
        # Runge-Kutta map along the chosen steps
        norm = jax.lax.stop_gradient(norm)
        if shared:
            finite = jnp.where(jnp.isfinite(norm), norm, jnp.inf)
            norm = jnp.broadcast_to(jnp.max(jnp.where(stepping, finite, 0.0)), norm.shape)
        ok = norm < 1.0  # False for a NaN norm
        positive = jnp.where(jnp.isfinite(norm) & (norm > 0.0), norm, jnp.where(ok, 1.0, 1e30))
        log_norm = jnp.log(positive)
        # 0.9 norm^-alpha (err_prev^beta after an accepted step), clipped to [0.2, 10], with
        # alpha = 1/(q+1) - 0.75 beta, q the error estimator's order; beta = 0 is SciPy's rule
        beta = tab.pi_beta if controller == "pi" else 0.0
        alpha = 1.0 / (tab.error_order + 1) - 0.75 * beta
        shrink_factor = _SAFETY * jnp.exp(-alpha * log_norm)
        grow_factor = shrink_factor
        if beta:
            grow_factor = shrink_factor * jnp.exp(beta * jnp.log(err_prev))
        grow = jnp.where(norm == 0.0, _MAX_FACTOR, jnp.minimum(_MAX_FACTOR, grow_factor))
        grow = jnp.maximum(_MIN_FACTOR, grow)
        grow = jnp.where(was_rejected, jnp.minimum(1.0, grow), grow)
        shrink = jnp.maximum(_MIN_FACTOR, shrink_factor)

        accept = stepping & ok
        reject = stepping & ~ok
        t_next = jnp.where(accept, t_end, t)
        h_next = jnp.where(accept, h * grow, jnp.where(reject, h * shrink, h_prev))
        take = accept  # lanes whose (t, y) advance this iteration
        n_event = flags[_N_EVENT]
        if ground_stop:
            g0 = altitude(y)
            g1 = altitude(y_new)
            cross = accept & (g0 > 0.0) & (g1 <= 0.0)
            # secant estimate of the crossing inside the step; redo the step to there
            theta = g0 / jnp.where(cross, g0 - g1, 1.0)
            take = accept & ~cross
            t_next = jnp.where(cross, t, t_next)
            h_next = jnp.where(cross, theta * h, h_next)
            phase = jnp.where(cross, 1, phase)
            to_end = to_end & ~cross
            jumped = jumped & ~cross
            # lanes already locating: the step just taken lands near the ground; correct by Newton
            close = jnp.abs(g1) <= event_atol
            rate = altitude_rate(y_new, k_new)
            newton = -g1 / jnp.where(rate != 0.0, rate, 1.0)
            n_event = n_event + locating
            stop = locating & (close | (n_event >= _MAX_EVENT_ITERATIONS))
            take = take | locating
            t_next = jnp.where(locating, t + h, t_next)
            h_next = jnp.where(locating, newton, h_next)
            phase = jnp.where(stop, 2, phase)
            status = jnp.where(stop, GROUND_CONTACT, status)
        finished = accept & to_end
        too_small = reject & (h * shrink < min_step)
        phase = jnp.where(finished | too_small, 2, phase)
        status = jnp.where(too_small, STEP_TOO_SMALL, status)
        rejected = jnp.where(stepping, reject, was_rejected)
        fresh = jnp.where(stepping, jumped & accept, fresh & ~take)
        flags = jnp.stack(
            [
                phase,
                status,
                rejected.astype(jnp.int32),
                fresh.astype(jnp.int32),
                flags[_N_ACC] + accept,
                flags[_N_REJ] + reject,
                n_event,
            ]
        )
        return (
            jnp.where(take[None, :], y_new, y),
            jnp.where(take[None, :], k_new, k1),
            jnp.stack(
                [
                    t_next,
                    h_next,
                    jnp.where(accept, jnp.maximum(norm, _PI_MIN_PREVIOUS_ERROR), err_prev),
                ]
            ),
            flags,
            it + 1,
        )

    y, _, th, flags, it = jax.lax.while_loop(cond, body, state)
    status = jnp.where(flags[_PHASE] < 2, MAX_STEPS, flags[_STATUS])
    return BatchSolution(
        t=th[0],
        x=y.T,
        status=status,
        n_accepted=flags[_N_ACC],
        n_rejected=flags[_N_REJ],
        n_iterations=it,
    )


def _chunked(tree, axis, n_chunks, chunk):
    """Split every array leaf of ``tree`` along ``axis`` (padded by repeating the last entry)
    into ``n_chunks`` groups of ``chunk``: leaves of shape (n_chunks, ..., chunk, ...)."""

    def split(leaf):
        leaf = jnp.moveaxis(jnp.asarray(leaf), axis, 0)
        pad = n_chunks * chunk - leaf.shape[0]
        if pad:
            leaf = jnp.concatenate([leaf, jnp.repeat(leaf[-1:], pad, axis=0)], axis=0)
        leaf = leaf.reshape((n_chunks, chunk) + leaf.shape[1:])
        return jnp.moveaxis(leaf, 1, axis + 1)

    return jax.tree_util.tree_map(split, tree)


def _integrate_grouped(model, aircraft, control, x0, *args, chunk_size, **kw):
    """Integrate the lanes in groups of ``chunk_size`` one after another (``lax.map``), so that
    each group's working arrays stay in the processor's cache; lanes are independent in the
    per-lane mode, so grouping changes no result."""
    n_lanes = x0.shape[0]
    if chunk_size is None or n_lanes <= chunk_size:
        return _integrate_lanes(model, aircraft, control, x0, *args, **kw)
    n_chunks = -(-n_lanes // chunk_size)
    ac_axis, ctl_axis = kw["aircraft_axis"], kw["control_axis"]
    groups = (
        _chunked(x0, 0, n_chunks, chunk_size),
        None if ac_axis is None else _chunked(aircraft, ac_axis, n_chunks, chunk_size),
        None if ctl_axis is None else _chunked(control, ctl_axis, n_chunks, chunk_size),
    )

    def one(g):
        x, ac, ctl = g
        ac = aircraft if ac_axis is None else ac
        ctl = control if ctl_axis is None else ctl
        return _integrate_lanes(model, ac, ctl, x, *args, **kw)

    sols = jax.lax.map(one, groups)

    def merge(leaf):
        return leaf.reshape((n_chunks * chunk_size,) + leaf.shape[2:])[:n_lanes]

    return BatchSolution(
        t=merge(sols.t),
        x=merge(sols.x),
        status=merge(sols.status),
        n_accepted=merge(sols.n_accepted),
        n_rejected=merge(sols.n_rejected),
        n_iterations=jnp.sum(sols.n_iterations),
    )


def _pad_lanes(tree, axis, n):
    """Pad every array leaf of ``tree`` to length ``n`` along ``axis`` by repeating its last
    entry (padded lanes are integrated and dropped)."""

    def pad(leaf):
        leaf = jnp.asarray(leaf)
        extra = n - leaf.shape[axis]
        if not extra:
            return leaf
        last = jax.lax.slice_in_dim(leaf, leaf.shape[axis] - 1, leaf.shape[axis], axis=axis)
        return jnp.concatenate([leaf, jnp.repeat(last, extra, axis=axis)], axis=axis)

    return jax.tree_util.tree_map(pad, tree)


def _integrate(model, aircraft, control, x0, *args, chunk_size, devices, **kw):
    """Split the lanes over ``devices`` (``shard_map``: each device runs its own loops, with no
    communication), then over groups of ``chunk_size`` on each device."""
    if devices is None or len(devices) < 2:
        return _integrate_grouped(model, aircraft, control, x0, *args, chunk_size=chunk_size, **kw)
    n_dev, n_lanes = len(devices), x0.shape[0]
    padded = n_dev * -(-n_lanes // n_dev)
    ac_axis, ctl_axis = kw["aircraft_axis"], kw["control_axis"]
    x0 = _pad_lanes(x0, 0, padded)
    if ac_axis is not None:
        aircraft = _pad_lanes(aircraft, ac_axis, padded)
    if ctl_axis is not None:
        control = _pad_lanes(control, ctl_axis, padded)

    def lanes_spec(axis):
        return P() if axis is None else P(*([None] * axis), "lanes")

    def local(x, ac, ctl, args):
        sol = _integrate_grouped(model, ac, ctl, x, *args, chunk_size=chunk_size, **kw)
        return sol.t, sol.x, sol.status, sol.n_accepted, sol.n_rejected, sol.n_iterations[None]

    run = _shard_map(
        local,
        mesh=Mesh(np.array(devices), ("lanes",)),
        in_specs=(P("lanes"), lanes_spec(ac_axis), lanes_spec(ctl_axis), P()),
        out_specs=P("lanes"),
        **_SHARD_MAP_OPTIONS,
    )
    t, x, status, n_acc, n_rej, n_it = run(x0, aircraft, control, args)
    return BatchSolution(
        t=t[:n_lanes],
        x=x[:n_lanes],
        status=status[:n_lanes],
        n_accepted=n_acc[:n_lanes],
        n_rejected=n_rej[:n_lanes],
        n_iterations=jnp.sum(n_it),
    )


_STATIC_ARGNAMES = (
    "method",
    "step_size",
    "controller",
    "ground_stop",
    "aircraft_axis",
    "control_axis",
    "chunk_size",
    "devices",
)
# XLA's CPU backend compiles elementwise fusions with one of two code generators; for this loop
# (many small kernels per step) the older one gave faster code: on a 2-core x86 CPU a single
# 6-DOF flight took 1.8 ms instead of 2.9 ms, a batch of 1,000 about the same or slightly less.
_CPU_COMPILER_OPTIONS = {"xla_cpu_use_fusion_emitters": False}


@functools.cache
def _integrate_jit(platform: str):
    """The compiled integration for a backend: a plain jax.jit (the model static, the aircraft
    and control pytrees traced), whose call overhead is a small fraction of eqx.filter_jit's,
    which matters for single flights of a few ms; on a CPU with the options above when this
    XLA knows them."""
    options = None
    if platform == "cpu":
        try:
            jax.jit(lambda x: x + 1.0, compiler_options=_CPU_COMPILER_OPTIONS)(0.0)
            options = _CPU_COMPILER_OPTIONS
        except jax.errors.JaxRuntimeError:  # an XLA without the option: its default generator
            pass
    return jax.jit(
        _integrate,
        static_argnums=(0,),
        static_argnames=_STATIC_ARGNAMES,
        compiler_options=options,
    )


def _lane_devices(devices, n_lanes: int):
    """The devices to split ``n_lanes`` over, or None for one device."""
    if devices is None:
        return None
    if isinstance(devices, str):
        if devices != "auto":
            raise ValueError(
                f'devices must be "auto", None or a sequence of devices, got {devices!r}'
            )
        devices = jax.local_devices()
    devices = tuple(devices)
    n = min(len(devices), n_lanes)
    return devices[:n] if n > 1 else None


def _as_float(v):
    """float64 array: JAX arrays and tracers stay JAX arrays, anything else becomes a NumPy
    array (cheaper to hand to the compiled function than a new device array)."""
    if isinstance(v, jax.Array):
        return v.astype(jnp.float64) if v.dtype != jnp.float64 else v
    return np.asarray(v, dtype=np.float64)


def _chunk_lanes(chunk_size, platform: str) -> int | None:
    """Lanes per group for ``chunk_size`` (``"auto"``, None or a positive int)."""
    if chunk_size is None:
        return None
    if chunk_size == "auto":
        if platform != "cpu":  # accelerators want the whole batch at once
            return None
        # measured on a 2-core x86 CPU: 256 lanes was fastest or within a few per cent of it
        # for both the 4-state point mass and the 12-state 6-DOF model
        return _AUTO_CHUNK_LANES
    if isinstance(chunk_size, bool) or not isinstance(chunk_size, int) or chunk_size < 1:
        raise ValueError(f'chunk_size must be a positive int, None or "auto", got {chunk_size!r}')
    return chunk_size


def integrate_batch(
    model: AbstractDynamics,
    aircraft: Aircraft,
    x0,
    control: AbstractControl,
    t1: float,
    *,
    t0: float = 0.0,
    rtol: float = 1e-6,
    atol: float = 1e-9,
    method: str = "dopri5",
    step_size: str = "per_lane",
    step_controller: str = "pi",
    ground_stop: bool = False,
    ground_altitude: float = 0.0,
    event_atol: float = 1e-10,
    jump_ts=None,
    dt0: float | None = None,
    max_steps: int = 100_000,
    aircraft_axis: int | None = None,
    control_axis: int | None = None,
    chunk_size: int | None | str = "auto",
    devices="auto",
) -> BatchSolution:
    """Integrate a batch of flights to ``t1`` and return their final states.

    Args:
        model: a dynamics model (``PointMassLongitudinal()``, ``SixDofEuler()``, ...).
        aircraft: the aircraft; one for all lanes, or batched along ``aircraft_axis``.
        x0: initial states, shape (B, n_states) (SI, rad; the model's state order).
        control: a control history ``u(t, x)`` from :mod:`jaxflight.controls`; one for all lanes,
            or batched along ``control_axis``.
        t1: final time, s (> t0).
        t0: initial time, s.
        rtol, atol: relative and absolute error tolerances (per state component).
        method: ``"dopri5"`` (Dormand-Prince 5(4), SciPy's RK45; default) or ``"dop853"``
            (Dormand-Prince 8(5,3), SciPy's DOP853: 12 evaluations a step, fewer steps at
            tight tolerances); see the module docstring.
        step_size: ``"per_lane"`` (each lane its own step size) or ``"shared"`` (one step size
            for the whole batch, from the largest error norm); see the module docstring.
        step_controller: ``"pi"`` (default; proportional-integral step-size control, fewer
            rejected steps) or ``"i"`` (SciPy's RK45 rule, step for step the same steps); see
            the module docstring.
        ground_stop: stop each lane at ground contact (altitude falling through
            ``ground_altitude``, m); needs ``step_size="per_lane"``. Without it every lane is
            integrated to ``t1`` whatever its altitude.
        event_atol: altitude tolerance (m) of the ground-contact location.
        jump_ts: times (s) where the controls jump (steps, pulses).
        dt0: first step (s); default from the starting-step algorithm, per lane.
        max_steps: the most loop iterations (attempted steps of the slowest lane) in each
            group of lanes; lanes still running then end with status ``max_steps``.
        aircraft_axis, control_axis: ``jax.vmap`` axes of batched aircraft / control pytrees
            (every array leaf batched along that axis).
        chunk_size: with ``step_size="per_lane"``, integrate the lanes in groups of this many,
            one group after another, so each group's arrays stay in cache (results are the same;
            large batches run faster). ``"auto"``: 256 lanes on a CPU, one group on an accelerator;
            ``None``: all lanes in one group. Ignored (one group) with ``step_size="shared"``.
        devices: with ``step_size="per_lane"``, the devices to split the lanes over (each runs
            its own loop); ``"auto"``: every local device of JAX's default backend (on a CPU,
            JAX shows one device unless ``XLA_FLAGS=--xla_force_host_platform_device_count=N``
            is set before JAX starts; then the lanes run on N cores); ``None``: one device.

    Returns:
        :class:`BatchSolution` (final time, state, status and step counts per lane).

    Raises:
        ValueError: bad shapes or options. OutOfRangeError: [t0, t1] outside a control table.
    """
    if step_size not in STEP_SIZE_MODES:
        raise ValueError(f"step_size must be one of {STEP_SIZE_MODES}, got {step_size!r}")
    if method not in METHODS:
        raise ValueError(f"method must be one of {METHODS}, got {method!r}")
    if step_controller not in STEP_CONTROLLERS:
        raise ValueError(
            f"step_controller must be one of {STEP_CONTROLLERS}, got {step_controller!r}"
        )
    if ground_stop and step_size != "per_lane":
        raise ValueError('ground_stop needs step_size="per_lane"')
    if not t1 > t0:
        raise ValueError(f"final time t1 = {t1} s must exceed t0 = {t0} s")
    if not (rtol > 0 and atol >= 0):
        raise ValueError(f"need rtol > 0 and atol >= 0, got rtol = {rtol}, atol = {atol}")
    if not (isinstance(max_steps, int) and 0 < max_steps < 2**31):
        raise ValueError(f"max_steps must be a positive int, got {max_steps!r}")
    if control_axis is None:
        check_times(control, t0, t1)
    x0 = _as_float(x0)
    n_states = len(model.state_names)
    if x0.ndim != 2 or x0.shape[1] != n_states:
        raise ValueError(f"x0 has shape {x0.shape}; {type(model).__name__} needs (B, {n_states})")
    jt = None if jump_ts is None else _as_float(jump_ts).reshape(-1)
    devs = _lane_devices(devices, x0.shape[0]) if step_size == "per_lane" else None
    platform = (devs or jax.devices())[0].platform
    chunk = _chunk_lanes(chunk_size, platform) if step_size == "per_lane" else None
    as_f = _as_float
    return _integrate_jit(platform)(
        model,
        aircraft,
        control,
        x0,
        as_f(t0),
        as_f(t1),
        as_f(rtol),
        as_f(atol),
        jt,
        as_f(ground_altitude),
        as_f(event_atol),
        None if dt0 is None else as_f(dt0),
        np.asarray(max_steps, dtype=np.int32),
        method=method,
        step_size=step_size,
        controller=step_controller,
        ground_stop=ground_stop,
        aircraft_axis=aircraft_axis,
        control_axis=control_axis,
        chunk_size=chunk,
        devices=devs,
    )
