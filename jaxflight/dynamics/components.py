"""A state derivative kept as one array per component, and its stacking into one array.

The 6-DOF models compute x_dot component by component (see :mod:`jaxflight.dynamics.six_dof`).
Stacking those components matters to XLA's CPU backend: it fuses a concatenation of a few
operands with the code that computes them, but not one of a dozen, which for a single flight
costs a separate kernel per component at every evaluation. :func:`stack_components` stacks in
groups of at most four and concatenates the groups, which gives the same array.
"""

from __future__ import annotations

from collections.abc import Sequence

import jax.numpy as jnp

from jaxflight._types import Array

FUSED_GROUP_SIZE = 4


def stack_components(components: Sequence[Array]) -> Array:
    """``jnp.stack(components)``, built from groups of at most four (see the module docstring)."""
    n = FUSED_GROUP_SIZE
    groups = [jnp.stack(components[i : i + n]) for i in range(0, len(components), n)]
    return jnp.concatenate(groups)
