"""Compiled per-step kernels: numba's njit with the project's settings.

The per-control-step work of a batch (sensing, control, allocation, the landing logic) runs in
small kernels that loop over the simulations of a batch row by row. For one simulation they
remove numpy's per-call overhead (a few microseconds per ufunc call, hundreds of calls per step),
and for many they fuse the loops; every row is computed the same way whatever nsim is, so a
simulation gives the same numbers alone or in a batch.

Settings: ``cache=True`` (compiled once per machine, into __pycache__), ``error_model="numpy"``
(x / 0 gives inf or nan, as in numpy, instead of raising), no fastmath (IEEE arithmetic, no
reassociation or fused multiply-add). NUMBA_DISABLE_JIT=1 runs the same kernels as Python.

A cache index numba cannot read is a cache miss, not an error: numba pickles the types of a
kernel's arguments and callees into its index (``__pycache__/*.nbi``) and unpickles them before
it compares the source's stamp, so an index left by another version of this package (a kernel
or record that moved or was renamed since) raised ModuleNotFoundError or AttributeError on
import. ``kernel`` reads such an index as empty: the kernel compiles again and its index is
written anew.
"""

from __future__ import annotations

import math
import pickle

import numba

PI = math.pi
TWO_PI = 2.0 * math.pi


def kernel(fn):
    """Compile fn as a per-step kernel (see module docstring)."""
    dispatcher = numba.njit(cache=True, nogil=True, error_model="numpy")(fn)
    _tolerate_stale_index(dispatcher)
    return dispatcher


def entry(fn):
    """The kernel fn's compiled entry point, to call in place of fn where every call passes
    arguments of the types of the call just made (the same arrays, or arrays made the same way,
    and scalars of the same kind): numba's dispatch, which types every argument on every call
    to find the compiled version, is skipped (about 0.1 us an argument; 3 us of a 21-argument
    call for one simulation). Made after a call to fn, when fn has one compiled version, the
    one that call ran; else (several, or NUMBA_DISABLE_JIT=1) fn itself."""
    overloads = getattr(fn, "overloads", None)
    if overloads is None or len(overloads) != 1:
        return fn
    return next(iter(overloads.values())).entry_point


def _tolerate_stale_index(dispatcher) -> None:
    """Make the dispatcher's cache read an index it cannot unpickle as empty (see the module
    docstring). The cache file object is numba's (``_cache._cache_file``, numba 0.60-0.68);
    where a numba lays it out otherwise, its own behaviour stays."""
    index = getattr(getattr(dispatcher, "_cache", None), "_cache_file", None)
    load = getattr(index, "_load_index", None)
    if load is None:   # NUMBA_DISABLE_JIT=1, or another numba's layout
        return

    def load_or_miss():
        try:
            return load()
        except (AttributeError, ImportError, EOFError, TypeError, ValueError, IndexError,
                pickle.UnpicklingError):
            return {}

    index._load_index = load_or_miss


@kernel
def wrap1(a):
    """Angle wrapped to [-pi, pi), rad: the shorter way round, eqs. (33)-(34) (scalar; the same
    maths as rotations.wrap for arrays)."""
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


@kernel
def held_since(cond, since, t):
    """A timer of how long cond has held: (s since it began at t, -inf while it does not hold;
    when it began, s, NaN while it does not). Call it every step with the since it returned."""
    if not cond:
        return -math.inf, math.nan
    if not math.isfinite(since):
        since = t
    return t - since, since


def layout(*fields):
    """A named structure for kernels: one definition per layout, fields read by name.

    fields: (name, dtype) or (name, dtype, shape) tuples, as numpy's structured dtypes take.
    Kernels take an array of the structure: (nsim,) for per-simulation state (``st[i].name``),
    (1,) for a batch's constants (``prm[0].name``); Python sees each field as a column view
    (``st["name"]``). Adding a field is one edit here.
    """
    import numpy

    # np.record elements: attribute access in plain Python (NUMBA_DISABLE_JIT=1) as in numba
    return numpy.dtype((numpy.record, numpy.dtype(list(fields), align=True)))
