"""Compiled per-step kernels: numba's njit with the project's settings.

The per-control-step work of a batch (sensing, control, allocation, the landing logic) runs in
small kernels that loop over the simulations of a batch row by row. For one simulation they
remove numpy's per-call overhead (a few microseconds per ufunc call, hundreds of calls per step),
and for many they fuse the loops; every row is computed the same way whatever nsim is, so a
simulation gives the same numbers alone or in a batch.

Settings: ``cache=True`` (compiled once per machine, into __pycache__), ``error_model="numpy"``
(x / 0 gives inf or nan, as in numpy, instead of raising), no fastmath (IEEE arithmetic, no
reassociation or fused multiply-add). NUMBA_DISABLE_JIT=1 runs the same kernels as Python.
"""

from __future__ import annotations

import math

import numba

PI = math.pi
TWO_PI = 2.0 * math.pi


def kernel(fn):
    """Compile fn as a per-step kernel (see module docstring)."""
    return numba.njit(cache=True, nogil=True, error_model="numpy")(fn)


@kernel
def wrap1(a):
    """Angle wrapped to [-pi, pi), rad (scalar; the same maths as rotations.wrap)."""
    return (a + PI) % TWO_PI - PI


@kernel
def max1(a, b):
    """np.maximum for scalars: NaN in either argument gives NaN."""
    return a if (a >= b or math.isnan(a)) else b


@kernel
def min1(a, b):
    """np.minimum for scalars: NaN in either argument gives NaN."""
    return a if (a <= b or math.isnan(a)) else b


@kernel
def clip1(x, lo, hi):
    """min(max(x, lo), hi), scalar, as rotations.clip."""
    return min1(max1(x, lo), hi)
