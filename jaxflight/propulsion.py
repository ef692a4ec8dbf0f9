"""Propulsion: jet thrust with altitude lapse, and fuel flow.

Jet thrust along the body x axis (Stengel, *Flight Dynamics*, sec. 3.3; MAE 331 Assignment 6,
eq. 3):

    T_max(h) = T_SL (rho(h) / rho_SL)^n [1 - exp((h - h_lapse) / h_scale)]
    T = dT T_max

with n = 1, h_lapse = 15,000 m, h_scale = 2,000 m for the T-X and n = 0.7, h_lapse = 17,000 m
for BizJet A. Fuel flow is TSFC x thrust.
"""

from __future__ import annotations

import abc

import equinox as eqx
import jax.numpy as jnp

from jaxflight._types import Array
from jaxflight.units import RHO_SL


class AbstractPropulsion(eqx.Module):
    """Propulsion model: maximum thrust (N) at altitude h (m) and density rho (kg/m^3)."""

    @abc.abstractmethod
    def max_thrust(self, h, rho, mach) -> Array:
        """Full-throttle thrust, N."""

    def thrust(self, throttle, h, rho, mach) -> Array:
        """Thrust (N) at throttle fraction ``throttle`` (0-1; values above 1 are not clipped)."""
        return throttle * self.max_thrust(h, rho, mach)

    def fuel_flow(self, thrust) -> Array:
        """Fuel mass flow, kg/s, for a thrust in N (zero without a TSFC)."""
        return jnp.zeros_like(jnp.asarray(thrust))


class NoPropulsion(AbstractPropulsion):
    """A glider."""

    def max_thrust(self, h, rho, mach) -> Array:
        return jnp.zeros_like(jnp.asarray(h, dtype=float))


class JetThrust(AbstractPropulsion):
    """Jet thrust with density and altitude lapse (module docstring).

    Attributes:
        T_SL: sea-level static maximum thrust, N.
        density_exponent: n in (rho/rho_SL)^n.
        h_lapse: altitude where the exponential term removes all thrust, m.
        h_scale: scale height of the exponential term, m.
        tsfc: thrust-specific fuel consumption, kg/(N s) (0 if not modelled).
        rho_SL: reference sea-level density, kg/m^3.
    """

    T_SL: float | Array
    density_exponent: float | Array = 1.0
    h_lapse: float | Array = 15000.0
    h_scale: float | Array = 2000.0
    tsfc: float | Array = 0.0
    rho_SL: float | Array = RHO_SL

    def max_thrust(self, h, rho, mach) -> Array:
        lapse = 1.0 - jnp.exp((h - self.h_lapse) / self.h_scale)
        # (rho / rho_SL)^n as exp(n ln(rho / rho_SL)): the same number, and two vectorised
        # operations on XLA's CPU backend where a float64 power is a scalar library call
        density_lapse = jnp.exp(self.density_exponent * jnp.log(rho / self.rho_SL))
        return self.T_SL * density_lapse * lapse

    def fuel_flow(self, thrust) -> Array:
        return self.tsfc * thrust
