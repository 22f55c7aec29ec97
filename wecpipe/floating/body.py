"""The floating body of the SPH core (SPEC section 5, "Bodies"): heave only, moved by the
fluid force and its PTO (cpp/body/pto.hpp, the terms the Cummins model uses), its series
read back from the core, and the work books that check them.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

SERIES = ("time", "heave", "velocity", "f_fluid", "f_pto", "power")
UNITS = {"time": "s", "heave": "m", "velocity": "m/s", "f_fluid": "N", "f_pto": "N", "power": "W"}


@dataclass(frozen=True)
class PtoSpec:
    """The PTO of a floating body, SI: linear damping [N s/m], Coulomb friction [N], spring
    [N/m] (about equilibrium). In 2D all three are per metre of the section."""
    damping: float = 0.0
    friction: float = 0.0
    stiffness: float = 0.0

    def core(self):
        from .. import _core
        p = _core.PtoParams()
        p.damping, p.friction, p.stiffness = self.damping, self.friction, self.stiffness
        return p

    @property
    def label(self):
        parts = [f"B_pto = {self.damping:g} N s/m"] if self.damping else []
        if self.friction:
            parts.append(f"Coulomb {self.friction:g} N")
        if self.stiffness:
            parts.append(f"spring {self.stiffness:g} N/m")
        return ", ".join(parts) or "no PTO"


def attach(sim, *, mass, scale, origin, release, pto: PtoSpec, body=0):
    """Make `body` of `sim` float in heave: the full body's mass [kg], the full body's force
    over the simulated part's (symmetry planes), the heave of its particles' rest positions
    from equilibrium [m], held until `release` [s]."""
    sim.set_floating(body, float(mass), float(scale), float(origin), float(release), pto.core())


def series(sim, before=None, body=0):
    """The body's series so far (one entry per step, at its end), after `before` (a resumed
    run's earlier series, a dict of arrays)."""
    fb = sim.floating(body)
    now = {k: np.asarray(fb[k], float) for k in SERIES}
    if before is None:
        return now
    return {k: np.concatenate([np.asarray(before[k], float), now[k]]) for k in SERIES}


def state(sim, body=0):
    """The body's state between two steps: displacement from the rest positions, velocity,
    Coulomb stick flag and slip direction (a checkpoint's part)."""
    fb = sim.floating(body)
    return {"z": float(fb["z"]), "w": float(fb["w"]), "stuck": bool(fb["stuck"]), "direction": int(fb["direction"])}


def restore(sim, st, body=0):
    sim.set_floating_state(body, float(st["z"]), float(st["w"]), bool(st["stuck"]), int(st["direction"]))


def energy_books(s, mass, gravity, t_from=0.0):
    """The body's work books from t_from on [J]: work of the fluid force against the PTO's
    absorbed energy, the kinetic and the potential energy's change (mass * gravity * heave).
    Each step's heave change is dt (w^n + w^n+1) / 2 (the symplectic update), so the books
    close to round-off when the core applies the forces it records."""
    t, z, w = s["time"], s["heave"], s["velocity"]
    sel = np.flatnonzero(t >= t_from)
    if len(sel) < 2:
        raise ValueError("energy_books: fewer than two steps after t_from")
    i = sel[1:]
    dz = z[i] - z[i - 1]
    fluid = float(np.sum(s["f_fluid"][i] * dz))
    dt = t[i] - t[i - 1]
    absorbed = float(np.sum(s["power"][i] * dt))
    kinetic = 0.5 * mass * (w[i[-1]] ** 2 - w[sel[0]] ** 2)
    potential = mass * gravity * (z[i[-1]] - z[sel[0]])
    residual = fluid - absorbed - kinetic - potential
    scale = max(abs(fluid), abs(absorbed), abs(kinetic), abs(potential), 1e-300)
    return {"fluid_work": fluid, "absorbed": absorbed, "kinetic": float(kinetic), "potential": float(potential),
            "residual": float(residual), "relative_residual": float(abs(residual) / scale)}


def mean_power(s, t_from):
    """The PTO's mean absorbed power over [t_from, end] [W]."""
    t = s["time"]
    sel = np.flatnonzero(t >= t_from)
    if len(sel) < 2:
        return math.nan
    i = sel[1:]
    return float(np.sum(s["power"][i] * (t[i] - t[i - 1])) / (t[i[-1]] - t[sel[0]]))
