"""Wind and aerodynamic drag (paper eqs. 14-18).

Each axis n of the world frame has a steady wind drawn from [wind_min, wind_max] with a random
sign (eq. 17), plus a gust of +-gust_fraction of it, uniform white noise sampled and held every
gust sample time (eq. 18). The drag force on the vehicle is K_d (v - w)^2 (-sign(v - w)) per axis
with K_d = 1/2 C_d rho A (eqs. 14-15).
"""

from __future__ import annotations

import math

import numpy as np

from mjlander.config import ConfigError, Wind
from mjlander.core.geometry import rotate1, rotate_zyx1
from mjlander.core.jit import kernel, layout
from mjlander.core.rng import BlockStream, generators
from mjlander.world.air.airwake import airwake, airwake_params, ground_effect
from mjlander.world.air.airwake_field import empty_field, field_at
from mjlander.world.air.surface_layer import (
    SIGMA_RATIO,
    SURFACE_LAYER,
    friction_velocity,
    surface_layer_start,
    surface_layer_step1,
)
from mjlander.world.air.turbulence import (
    W20_HEIGHT,
    dryden_scales,
    dryden_step1,
    log_profile,
    stationary_start,
)
from mjlander.world.ship.ship import DECK_STATE


class WindField:
    """Steady wind plus sample-and-hold gusts, per simulation.

    Args:
      cfg: wind settings.
      seeds: per-simulation seeds, (nsim,).
      low, high: per-simulation steady wind range, m/s, (nsim,); default cfg.min, cfg.max.
      deck: the ship's deck (mjlander.sim.deck.Deck; None without a ship): the paper's wind
        does not depend on the ship, its wind over deck does.
      rotors: the frame's (rotor_factor's columns).
    """

    def __init__(self, cfg: Wind, seeds, *, low=None, high=None, deck=None, rotors: int = 4):
        seeds = np.atleast_1d(seeds)
        self.cfg = cfg
        n = len(seeds)
        low = np.broadcast_to(cfg.min if low is None else low, (n,))
        high = np.broadcast_to(cfg.max if high is None else high, (n,))
        self.steady = np.zeros((n, 3))
        if cfg.enabled:
            for i, s in enumerate(seeds):
                g = generators(s, "wind")
                mag = g.uniform(float(low[i]), float(high[i]), 3)
                sign = np.where(g.uniform(-1.0, 1.0, 3) < 0.0, -1.0, 1.0)
                self.steady[i] = mag * sign * np.asarray(cfg.axes, dtype=float)
        self._gusts = BlockStream(seeds, "gust", 3, kind="uniform")
        self._next = 0.0
        self.gust = np.zeros((n, 3))
        self.rotor_factor = np.ones((n, rotors))   # every rotor in free air (the paper's)
        self._deck = deck

    def over_deck(self) -> np.ndarray:
        """The steady wind relative to the ship now: speed m/s and the angle it comes from off
        the bow, rad (positive from starboard), (nsim, 2)."""
        d = self._deck.state().rows
        return over_deck(self.steady[:, 0], self.steady[:, 1], d["vel"][:, 0], d["vel"][:, 1],
                         d["yaw"])

    def velocity(self, t: float, pos=None, vel=None, quat=None, dt=None) -> np.ndarray:
        """Air velocity at time t, m/s, world frame, (nsim, 3) (eq. 16): the same everywhere
        (the vehicle's pos, vel, quat and the step dt are not needed)."""
        if not self.cfg.enabled:
            return self.steady
        while t >= self._next - 1e-9:
            self.gust = self.cfg.gust_fraction * self.steady * self._gusts.next()
            self._next += self.cfg.gust_sample_time
        return self.steady + self.gust


# --- wind.model: dryden ------------------------------------------------------------------------
def air_params(rotors: int):
    """The dryden wind's constants (DrydenWind.prm) for a frame of that many rotors (4: the
    paper's layout)."""
    return layout(
        ("h_ref", "f8"),             # m, the mean wind's reference height above the sea
        ("z0", "f8"),                # m, the sea's roughness length
        ("sea_level", "f8"),         # m, world z of the mean sea surface
        ("turbulence", "?"),
        ("marine", "?"),             # the marine surface layer's turbulence (else Dryden's)
        ("charnock", "f8"),          # its Charnock alpha (0: COARE 3.0's, with the wind)
        ("relative", "?"),           # speed and direction are the wind over deck
        ("ship", "?"),               # there is a deck (airwake, ground effect)
        ("airwake", "?"),
        ("cfd", "?"),                # the airwake is an imported field (airwake_field)
        ("per_rotor", "?"),          # the wake's downwash at each rotor (else the centre's on all)
        ("ground_effect", "?"),
        ("rotors", "f8", (rotors, 3)),  # m, rotor hubs in the vehicle frame
        ("radius", "f8"),            # m, rotor radius
        ("inflow", "f8"),            # s/m, thrust change per m/s of vertical air at a rotor
        ("deck_center", "f8", (2,)),  # m, the deck box's centre from the spot, deck frame
        ("deck_half", "f8", (2,)),   # m, its half extents
    )


AIR_PARAMS = air_params(4)

AIR_STATE = layout(
    ("x", "f8", (5,)),           # the Dryden filters' states (mjlander.world.air.turbulence)
    ("speed", "f8"),             # m/s, the mean wind at the reference height (per simulation)
    ("direction", "f8"),         # rad, where it comes from (nautical, or off the bow)
    ("mean", "f8", (3,)),        # m/s, the mean air velocity at the vehicle, world
    ("wod", "f8", (2,)),         # the wind over deck now: speed m/s, angle off the bow rad
    ("uref", "f8"),              # m/s, the true wind at h_ref that ustar, z0 were solved for
    ("ustar", "f8"),             # m/s, the marine surface layer's friction velocity
    ("z0", "f8"),                # m, its Charnock roughness
)


class DrydenWind:
    """A mean wind over the sea with Dryden turbulence, the hangar's airwake and the deck's
    ground effect, per simulation (wind.model: dryden; docs/air.md).

    velocity() gives the air at the vehicle's centre (its drag); rotor_factors the thrust of
    each rotor relative to free air: the deck's ground effect times the change the air's
    vertical speed at that rotor makes (the airwake's downwash differs rotor to rotor: its
    gradient is a torque). A ShipLanding tells it where the deck is (follow).

    Args:
      sc: the scenario; seeds: per simulation; variation: the per-simulation values
        (mjlander.sim.variation.Variation: wind_speed, wind_direction_deg); plant: the compiled
        model's indices; deck: the ship's deck (mjlander.sim.deck.Deck; None without a ship), whose
        state the airwake and the ground effect read every step.
    """

    def __init__(self, sc, seeds, variation, plant, deck=None):
        cfg, n = sc.air, len(np.atleast_1d(seeds))
        self.cfg = cfg
        self.prm = np.zeros(1, air_params(len(plant.rotor_offsets)))
        p = self.prm[0]
        p["h_ref"], p["z0"], p["sea_level"] = cfg.reference_height, cfg.roughness, cfg.sea_level
        p["turbulence"], p["relative"] = cfg.turbulence, cfg.relative_to == "ship"
        p["marine"] = cfg.turbulence_model == "marine"
        p["charnock"] = cfg.charnock or 0.0
        p["ship"] = sc.ship is not None
        p["airwake"] = cfg.airwake.enabled and sc.ship is not None
        p["per_rotor"] = cfg.airwake.per_rotor
        p["ground_effect"] = cfg.ground_effect
        p["rotors"], p["radius"] = plant.rotor_offsets, sc.vehicle.rotor_radius
        p["inflow"] = sc.vehicle.inflow_sensitivity
        if plant.deck_geom >= 0:
            m = plant.model
            p["deck_center"] = m.geom_pos[plant.deck_geom, :2]
            p["deck_half"] = m.geom_size[plant.deck_geom, :2]
        deck_box = ((float(p["deck_center"][0] - p["deck_half"][0]), float(p["deck_half"][1]),
                     sc.ship.deck_height - cfg.sea_level) if sc.ship is not None else ())
        self.wake = airwake_params(plant.hangar, cfg.airwake, *deck_box)
        self.field = empty_field()
        if p["airwake"] and cfg.airwake.field is not None:
            imported = airwake_field(cfg.airwake.field)
            imported.check_covers(sc.landing.holding_altitude if sc.landing else 0.0,
                                  start_wind_over_deck(sc, variation))
            turns = sc.ship is not None and (np.any(variation.ship_turn_rate_deg != 0.0) or
                                             any(c[2] != 0.0 for c in sc.ship.changes))
            if turns and not imported.field.periodic:
                raise ConfigError(f"wind.airwake.field: {imported.path}: a turning ship meets "
                                  "the wind from every direction; the field must hold a whole "
                                  "turn of evenly spaced directions")
            self.field, p["cfd"] = imported.field, True
        self.state = np.zeros(n, AIR_STATE)
        self.state["uref"] = np.nan       # u* not yet solved
        if p["marine"]:     # frozen sinusoids from each simulation's own stream
            self.noise = None
            self.gusts = surface_layer_start([generators(s, "surface layer")
                                              for s in np.atleast_1d(seeds)])
        else:
            self.noise = BlockStream(np.atleast_1d(seeds), "turbulence", 5)
            self.state["x"] = stationary_start(n, self.noise.next())["x"]
            self.gusts = np.zeros(n, SURFACE_LAYER)     # not read
        self.state["speed"] = variation.wind_speed
        self.state["direction"] = np.radians(variation.wind_direction_deg)
        self._deck = deck
        self._still = np.zeros(n, DECK_STATE)      # no ship: the deck rows are never read
        self.air = np.zeros((n, 3))
        self.rotor_factor = np.ones((n, len(plant.rotor_offsets)))

    def over_deck(self) -> np.ndarray:
        """The mean wind relative to the ship at the reference height as last computed: speed
        m/s and the angle it comes from off the bow, rad (positive from starboard), (nsim, 2)."""
        return self.state["wod"].copy()

    def velocity(self, t: float, pos: np.ndarray, vel: np.ndarray, quat: np.ndarray,
                 dt: float) -> np.ndarray:
        """The air at each vehicle's centre over the next dt s, m/s, world (nsim, 3); the rotors'
        thrust factors into rotor_factor (nsim, N)."""
        deck = self._deck.state().rows if self._deck is not None else self._still
        noise = (self.noise.next() if self.cfg.turbulence and self.noise is not None
                 else np.zeros((len(pos), 5)))
        _air_step(self.prm, self.wake, self.field, self.state, self.gusts, noise, pos, vel, quat,
                  deck, dt, self.air, self.rotor_factor)
        return self.air


@kernel
def _ship_axes(dx, dy, dz, d):
    """World offset (dx, dy, dz) from the spot in the deck's (yaw-only) axes: forward, port, up."""
    c, s = math.cos(d.yaw), math.sin(d.yaw)
    return c * dx + s * dy, -s * dx + c * dy, dz


@kernel
def over_deck1(rx, ry, yaw):
    """The air's velocity (rx, ry) m/s relative to a ship of yaw rad (world x north, y west):
    its speed m/s and the angle it comes from off the bow, rad, positive from starboard (0
    without relative air)."""
    c, s = math.cos(yaw), math.sin(yaw)
    # where it comes from, in the ship's axes (forward, port)
    fx, fy = c * -rx + s * -ry, -s * -rx + c * -ry
    speed = math.hypot(rx, ry)
    return speed, (-math.atan2(fy, fx) if speed > 0.0 else 0.0)


@kernel
def _mean_wind(const, row, d):
    """Row r's mean air velocity at the reference height (world, m/s; and the wind over deck's
    speed m/s and angle off the bow rad) for the deck d."""
    if const.relative:   # the wind over deck is given: the true wind is it plus the ship's velocity
        b = -d.yaw + row.direction     # nautical bearing the relative wind comes from
        ax, ay = -row.speed * math.cos(b), row.speed * math.sin(b)
        ax, ay = ax + d.vel[0], ay + d.vel[1]
    else:
        ax, ay = -row.speed * math.cos(row.direction), row.speed * math.sin(row.direction)
    # over deck: the air relative to the ship, from which side of the bow (positive starboard)
    wod, theta = over_deck1(ax - d.vel[0], ay - d.vel[1], d.yaw)
    return ax, ay, wod, theta if const.ship else 0.0


@kernel
def _air_step(params, wake, field, state, gusts, noise, pos, vel, quat, deck, dt, air, factor):
    """DrydenWind.velocity for every simulation (see its docstring and mjlander.world.air.airwake;
    wake: its AIRWAKE record, (1,); field: an imported airwake's Field (airwake_field); gusts:
    the surface layer's SURFACE_LAYER rows, (nsim,))."""
    const, wk = params[0], wake[0]
    scratch = np.empty(8)
    for i in range(pos.shape[0]):
        row, d = state[i], deck[i]
        ax, ay, wod, theta = _mean_wind(const, row, d)
        h = pos[i, 2] - const.sea_level
        z0, ustar = const.z0, 0.0
        if const.marine:      # the roughness of the sea under this wind (Charnock), solved again
            uref = math.hypot(ax, ay)     # only when the true wind changes
            if not (uref == row.uref):
                row.ustar, row.z0 = friction_velocity(uref, const.h_ref, const.charnock)
                row.uref = uref
            ustar, z0 = row.ustar, row.z0
        f = log_profile(h, 1.0, const.h_ref, z0)
        mx, my = ax * f, ay * f
        row.mean[0], row.mean[1], row.mean[2] = mx, my, 0.0
        row.wod[0], row.wod[1] = wod, theta
        u = math.hypot(mx, my)
        ex, ey = (mx / u, my / u) if u > 0.0 else (1.0, 0.0)
        # the wake at the centre, in the deck's axes
        du = w = di = px = py = 0.0
        if const.ship:
            sx, sy, sz = _ship_axes(pos[i, 0] - d.pos[0], pos[i, 1] - d.pos[1],
                                    pos[i, 2] - d.pos[2], d)
            if const.cfd:        # the field's perturbation, ship axes to world (yaw)
                field_at(sx, sy, sz, theta, field, scratch)
                c, s = math.cos(d.yaw), math.sin(d.yaw)
                px = (c * scratch[0] - s * scratch[1]) * wod
                py = (s * scratch[0] + c * scratch[1]) * wod
                w, di = scratch[2] * wod, scratch[3]
            elif const.airwake:
                du, w, di = airwake(sx, sy, sz, wod, theta, wk)
        tu = tv = tw = 0.0
        if const.turbulence:
            airspeed = math.hypot(mx - vel[i, 0], my - vel[i, 1])
            if const.marine:
                tu, tv, tw = surface_layer_step1(gusts[i], h, airspeed, ustar, dt)
                su, sv, sw = (SIGMA_RATIO[0] * ustar, SIGMA_RATIO[1] * ustar,
                              SIGMA_RATIO[2] * ustar)
            else:
                w20 = log_profile(W20_HEIGHT, math.hypot(ax, ay), const.h_ref, const.z0)
                tu, tv, tw = dryden_step1(row.x, noise[i], h, airspeed, w20, dt)
                su, sv, sw, _, _, _ = dryden_scales(h, w20)
            if di > 0.0:   # the wake's own turbulence on top: sigma += dI V
                tu += di * wod * tu / su if su > 0.0 else 0.0
                tv += di * wod * tv / sv if sv > 0.0 else 0.0
                tw += di * wod * tw / sw if sw > 0.0 else 0.0
        # the relative wind's unit vector (the deficit acts along it)
        qx, qy = ((ax - d.vel[0]) / wod, (ay - d.vel[1]) / wod) if wod > 0.0 else (0.0, 0.0)
        air[i, 0] = mx + tu * ex - tv * ey - du * qx + px
        air[i, 1] = my + tu * ey + tv * ex - du * qy + py
        air[i, 2] = tw + w
        _rotor_factors(const, wk, field, scratch, i, pos, quat, d, wod, theta, tw, w, factor)


@kernel
def _rotor_factors(const, wk, field, scratch, i, pos, quat, d, wod, theta, tw, w_wake, factor):
    """Simulation i's rotor thrust factors: ground effect over the deck times 1 + inflow x the
    air's vertical speed at the rotor (tw m/s the turbulence's, w_wake the wake's at the centre;
    with per_rotor the wake's at each hub instead)."""
    qw, qx, qy, qz = quat[i, 0], quat[i, 1], quat[i, 2], quat[i, 3]
    # the deck's tilted axes: along it, across it and its normal (the same for every rotor)
    e0 = rotate_zyx1(d.yaw, d.pitch[0], d.roll[0], _EX)
    e1 = rotate_zyx1(d.yaw, d.pitch[0], d.roll[0], _EY)
    e2 = rotate_zyx1(d.yaw, d.pitch[0], d.roll[0], _EZ)
    for j in range(const.rotors.shape[0]):
        rotor = const.rotors[j]
        hx, hy, hz = rotate1(qw, qx, qy, qz, rotor[0], rotor[1], rotor[2])
        px, py, pz = pos[i, 0] + hx, pos[i, 1] + hy, pos[i, 2] + hz
        g, w = 1.0, tw + w_wake
        if const.ship:
            # the hub in the deck's tilted frame
            dx, dy, dz = px - d.pos[0], py - d.pos[1], pz - d.pos[2]
            fx = dx * e0[0] + dy * e0[1] + dz * e0[2]
            fy = dx * e1[0] + dy * e1[1] + dz * e1[2]
            fz = dx * e2[0] + dy * e2[1] + dz * e2[2]
            if const.ground_effect and abs(fx - const.deck_center[0]) <= const.deck_half[0] and \
                    abs(fy - const.deck_center[1]) <= const.deck_half[1] and fz > 0.0:
                g = ground_effect(fz, const.radius)
            if const.airwake and const.per_rotor:
                sx, sy, sz = _ship_axes(dx, dy, dz, d)
                if const.cfd:
                    field_at(sx, sy, sz, theta, field, scratch)
                    w = tw + scratch[2] * wod
                else:
                    w = tw + airwake(sx, sy, sz, wod, theta, wk)[1]
        factor[i, j] = g * min(max(1.0 + const.inflow * w, 0.5), 1.5)


_EX, _EY, _EZ = np.array([1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0]), np.array([0.0, 0.0, 1.0])


def over_deck(ax, ay, vx, vy, yaw) -> np.ndarray:
    """Air velocity (ax, ay) m/s relative to a ship moving at (vx, vy) m/s with yaw rad (world
    x north, y west; all (nsim,)): speed m/s and the angle it comes from off the bow, rad,
    positive from starboard, (nsim, 2)."""
    rx, ry = np.asarray(ax, float) - vx, np.asarray(ay, float) - vy
    out = np.empty((len(rx), 2))
    _over_deck(rx, ry, np.asarray(yaw, float), out)
    return out


@kernel
def _over_deck(rx, ry, yaw, out):
    for i in range(rx.shape[0]):
        out[i, 0], out[i, 1] = over_deck1(rx[i], ry[i], yaw[i])


_FIELDS: dict = {}


def airwake_field(name: str):
    """The imported airwake wind.airwake.field names, read and checked once per process (by its
    absolute path)."""
    from mjlander.config import data_file
    from mjlander.world.air.airwake_field import AirwakeField

    path = data_file(name, "wind.airwake.field").resolve()
    if path not in _FIELDS:
        _FIELDS[path] = AirwakeField(path)
    return _FIELDS[path]


def start_wind_over_deck(sc, variation) -> np.ndarray:
    """The direction the mean wind over deck comes from at the start, deg off the bow (positive
    from starboard), per simulation: as given (wind.relative_to: ship), or the true wind made
    relative to the ship at its start heading and speed."""
    air = sc.air
    if air.relative_to == "ship":
        return np.asarray(variation.wind_direction_deg, float)
    h = np.radians(variation.ship_heading_deg)
    b = np.radians(variation.wind_direction_deg)
    ax, ay = -variation.wind_speed * np.cos(b), variation.wind_speed * np.sin(b)
    vx, vy = variation.ship_speed * np.cos(h), -variation.ship_speed * np.sin(h)
    return np.degrees(over_deck(ax, ay, vx, vy, -h)[:, 1])


def wind_field(sc, seeds, variation, plant, deck=None):
    """The scenario's wind: the paper's WindField or a DrydenWind, given the ship's deck (None
    without a ship) when it is built."""
    if sc.air.model == "dryden":
        return DrydenWind(sc, seeds, variation, plant, deck)
    return WindField(sc.air, seeds, low=variation.wind_min, high=variation.wind_max, deck=deck,
                     rotors=len(plant.rotor_offsets))
