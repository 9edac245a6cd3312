"""Continuous Dryden turbulence over the sea (wind.model: dryden), in the per-step kernels.

The low-altitude form of MIL-F-8785C (section 3.7.2; MIL-HDBK-1797 appendix A repeats it), for a
height h above the sea in feet (clamped to 10-1000 ft) and the mean wind W20 at 20 ft (6.1 m):

  L_w = h,  L_u = L_v = h / (0.177 + 0.000823 h)^1.2             (scale lengths, ft)
  sigma_w = 0.1 W20,  sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4

with the spectra, one-sided in omega = V Omega (rad/s, V the speed the air passes the vehicle
at: Taylor's frozen turbulence), each integrating to sigma^2:

  Phi_u(omega) = sigma_u^2 (2 L_u / (pi V)) / (1 + (L_u omega / V)^2)
  Phi_v,w(omega) = sigma^2 (L / (pi V)) (1 + 3 (L omega / V)^2) / (1 + (L omega / V)^2)^2

Each is white noise through its shaping filter, discretised exactly over a control period: the
longitudinal one first-order, sqrt(2 T) / (1 + T s) with T = L / V; the lateral and vertical
ones (1 + sqrt(3) T s) sqrt(T) / (1 + T s)^2, realised as two cascaded lags a, b with output
sqrt(3) a + (1 - sqrt(3)) b. The filters run at unit variance and are scaled by sigma(h) after,
so a vehicle that climbs or descends sees the intensities of its height. u lies along the mean
wind, v to its left, w up.

The mean wind follows a logarithmic profile over the sea, U(h) = U_ref ln(h / z0) / ln(h_ref /
z0), with z0 the sea's roughness length (2e-4 m, DNV-RP-C205 table 2-1, open sea without waves
to 1e-3 m in rough seas).
"""

from __future__ import annotations

import math

import numpy as np

from mjlander.core.jit import kernel, layout

FT = 0.3048                   # m per ft
H_MIN_FT, H_MAX_FT = 10.0, 1000.0   # the low-altitude model's range
W20_HEIGHT = 20.0 * FT        # m, where W20 is taken
V_MIN = 1.0                   # m/s, the slowest the air is taken to pass (Taylor's hypothesis)
SQRT3 = math.sqrt(3.0)
NSTATES = 5                   # u; v: a, b; w: a, b

TURBULENCE = layout(
    ("x", "f8", (NSTATES,)),  # the unit-variance filters' states
)


@kernel
def log_profile(h, u_ref, h_ref, z0):
    """The mean wind speed m/s at h m above the sea for u_ref m/s at h_ref m (roughness z0 m);
    below z0 + 0.1 m taken at that height."""
    hh = max(h, z0 + 0.1)
    return u_ref * math.log(hh / z0) / math.log(h_ref / z0)


@kernel
def dryden_scales(h, w20):
    """(sigma_u, sigma_v, sigma_w m/s, L_u, L_v, L_w m) at h m above the sea with W20 m/s."""
    hf = min(max(h / FT, H_MIN_FT), H_MAX_FT)
    c = 0.177 + 0.000823 * hf
    lw = hf * FT
    luv = hf / c ** 1.2 * FT
    sw = 0.1 * w20
    suv = sw / c ** 0.4
    return suv, suv, sw, luv, luv, lw


@kernel
def _lag2_step(x, j, T, dt, n1, n2):
    """The exact step over dt of the two cascaded lags a = x[j], b = x[j + 1] (time constant
    T s each, input sqrt(T) white noise of unit intensity) with standard normal draws n1, n2;
    returns the unit-variance output sqrt(3) a + (1 - sqrt(3)) b."""
    r = dt / T
    phi = math.exp(-r)
    e2 = math.exp(-2.0 * r)
    # covariance of the step's noise: (k / T)^2 integrals of e^(-2 tau / T) [1, tau/T]^T [..],
    # with k^2 = T
    g = 1.0 / T
    q11 = g * (T / 2.0) * (1.0 - e2)
    q12 = g * (T / 4.0) * (1.0 - e2 * (1.0 + 2.0 * r))
    q22 = g * (T / 4.0) * (1.0 - e2 * (1.0 + 2.0 * r + 2.0 * r * r))
    l11 = math.sqrt(max(q11, 0.0))
    l21 = q12 / l11 if l11 > 0.0 else 0.0
    l22 = math.sqrt(max(q22 - l21 * l21, 0.0))
    a, b = x[j], x[j + 1]
    x[j] = phi * a + l11 * n1
    x[j + 1] = phi * b + r * phi * a + l21 * n1 + l22 * n2
    return SQRT3 * x[j] + (1.0 - SQRT3) * x[j + 1]


@kernel
def dryden_step1(x, noise, h, v_air, w20, dt):
    """One simulation's turbulence over one step of dt s: its filters' states x (5,) advanced
    with the standard normal draws noise (5,), at h m above the sea, the air passing at v_air
    m/s, the mean wind at 20 ft w20 m/s: (u, v, w) m/s."""
    su, sv, sw, lu, lv, lw = dryden_scales(h, w20)
    v = max(v_air, V_MIN)
    # longitudinal: first-order Gauss-Markov, unit variance
    phi = math.exp(-dt * v / lu)
    x[0] = phi * x[0] + math.sqrt(1.0 - phi * phi) * noise[0]
    yv = _lag2_step(x, 1, lv / v, dt, noise[1], noise[2])
    yw = _lag2_step(x, 3, lw / v, dt, noise[3], noise[4])
    return su * x[0], sv * yv, sw * yw


@kernel
def dryden_step(state, noise, h, v_air, w20, dt, out):
    """dryden_step1 for every simulation (state: TURBULENCE rows; noise (nsim, 5); h, v_air,
    w20 (nsim,)): (u, v, w) m/s into out (nsim, 3)."""
    for i in range(state.shape[0]):
        out[i, 0], out[i, 1], out[i, 2] = dryden_step1(state[i].x, noise[i], h[i], v_air[i],
                                                       w20[i], dt)


def dryden_psd(omega, sigma, L, V, component: str) -> np.ndarray:
    """The Dryden one-sided PSD (m^2/s^2 per rad/s) of component "u", "v" or "w" at omega rad/s
    (the reference the tests check the kernels against)."""
    x = L * np.asarray(omega, float) / V
    if component == "u":
        return sigma**2 * 2.0 * L / (np.pi * V) / (1.0 + x**2)
    return sigma**2 * L / (np.pi * V) * (1.0 + 3.0 * x**2) / (1.0 + x**2) ** 2


def stationary_start(nsim: int, rng_draws: np.ndarray) -> np.ndarray:
    """TURBULENCE rows started in the filters' stationary distribution from standard normal
    draws (nsim, 5): u at unit variance; each lag pair (a, b) with the covariance of two
    cascaded unit-input lags of k^2 = T, which in units of 1 / T is [[1/2, 1/4], [1/4, 1/4]]
    times T^-1 k^2 = 1."""
    st = np.zeros(nsim, TURBULENCE)
    x = st["x"]
    x[:, 0] = rng_draws[:, 0]
    # stationary covariance of (a, b) for a' = (-a + sqrt(T) xi) / T, b' = (a - b) / T: with
    # k^2 = T: var a = 1/2, cov = 1/4, var b = 1/4 (independent of T); its Cholesky factor
    l11, l21 = math.sqrt(0.5), 0.25 / math.sqrt(0.5)
    l22 = math.sqrt(0.25 - l21 * l21)
    for j, (c1, c2) in ((1, (1, 2)), (3, (3, 4))):
        x[:, j] = l11 * rng_draws[:, c1]
        x[:, j + 1] = l21 * rng_draws[:, c1] + l22 * rng_draws[:, c2]
    return st
