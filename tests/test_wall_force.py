"""The mDBC wall's pressure force on the fluid along the wall normal (wall_force = "normal",
SPEC section 5): the normal push kept, the tangential part (friction) dropped."""
import math

import numpy as np
import pytest

from wecpipe import sph


def _wall_pairs(form, wall, ghost, fluid_pos, kind, rng):
    # isolated fluid particles (more than 2h apart: no fluid-fluid pairs) beside an mDBC wall,
    # compressed by 0.1-1 % so that every pair pushes; inviscid, no gravity, no diffusion, so each
    # fluid particle's acceleration is the sum of its wall pairs' pressure forces alone
    dp = 0.01
    ps = sph.assemble([(fluid_pos, sph.FLUID, -1), (wall, kind, 0 if kind == sph.MOVING else -1, ghost)],
                      dp, 2, 1000.0, 0.0, 1e4, 1.0)
    nf = len(fluid_pos)
    ps.rho[:nf] = 1000.0 * (1 + rng.uniform(0.001, 0.01, nf))
    st = sph.SolverSettings(dim=2, dp=dp, c0=10.0, gravity=0.0, alpha=0.0, delta=0.0, boundary="mdbc",
                            lo=(-0.4, 0, -0.4), hi=(0.4, 0, 0.4), wall_force=form)
    sim = sph.make_simulation(st, ps)
    if kind == sph.MOVING:
        sim.step()   # the body's force is recorded by a step
        return {k: float(np.asarray(v)[0]) for k, v in sim.body_forces(0).items()}
    sim.compute_rates()
    order = np.argsort(sim.arrays()["id"])
    return np.asarray(sim.last_acceleration()).reshape(-1, 3)[order][:nf]


def _tilted_wall(theta, rng, dp=0.01):
    # 4 rows of wall below the face z = 0, ghosts mirrored across it, and a row of fluid
    # particles 0.3-1.5 dp above it, 2.6 h apart (jittered by 0.3 dp), all tilted by theta
    # about the y axis; returns wall, ghost offsets, fluid and the face's unit normal
    h = sph.smoothing_length(dp, 2)
    n = np.array([math.sin(theta), 0.0, math.cos(theta)])
    rot = np.array([[math.cos(theta), 0, math.sin(theta)], [0, 1, 0], [-math.sin(theta), 0, math.cos(theta)]])
    wall = sph.lattice((-0.3, 0, -4 * dp), (0.3, 0, 0), dp, 2)
    ghost = -2 * wall[:, 2:3] * n
    xs = np.arange(-0.2, 0.2, 2.6 * h)
    fl = np.stack([xs + rng.uniform(-0.3, 0.3, len(xs)) * dp, np.zeros(len(xs)),
                   rng.uniform(0.3, 1.5, len(xs)) * dp], axis=1)
    return wall @ rot.T, ghost, fl @ rot.T, n


@pytest.mark.parametrize("theta", [0.0, 0.5])
def test_normal_wall_force_keeps_the_normal_push_and_drops_the_tangential(theta):
    # wall_force = "normal" (Params::wall_force 1) replaces each fluid-wall pair's pressure force
    # F by (F . n) n, n the wall particle's ghost offset direction. Against the pair form on the
    # same state: the normal components equal to rounding and the tangential ones zero, on a
    # flat wall tilted by theta (ghosts mirrored across its face). The pair form's tangential
    # part is what the normal form removes; it is 1 % of the normal push here (measured 0.028
    # against 3.4 m/s^2), so the 1e-9 bounds below are far from both.
    wall, ghost, fl, n = _tilted_wall(theta, np.random.default_rng(3))
    tang = np.array([n[2], 0.0, -n[0]])
    acc = {form: _wall_pairs(form, wall, ghost, fl, sph.WALL, np.random.default_rng(4)) for form in ("pair", "normal")}
    scale = np.abs(acc["pair"] @ n).min()
    assert scale > 1.0 and np.abs(acc["pair"] @ tang).max() > 1e-3 * scale
    np.testing.assert_allclose(acc["normal"] @ n, acc["pair"] @ n, rtol=1e-9)
    assert np.abs(acc["normal"] @ tang).max() < 1e-9 * scale


def test_normal_wall_force_on_a_body_has_no_friction():
    # the body's reaction takes the same projection: on a flat floor the normal form's force has
    # no horizontal part and the same vertical one; on a circle (ghosts mirrored along the radius)
    # every pair's push passes through the centre, so the pressure moment about it vanishes,
    # where the pair form's lines of action miss it (its moment measured 1.3e-2 N m/m against
    # 1e-16). Bounds 1e-9 of the vertical force: rounding.
    dp = 0.01
    h = sph.smoothing_length(dp, 2)
    rng = np.random.default_rng(3)
    floor, ghost, fl, _n = _tilted_wall(0.0, rng, dp)
    f = {form: _wall_pairs(form, floor, ghost, fl, sph.MOVING, np.random.default_rng(4)) for form in ("pair", "normal")}
    assert abs(f["pair"]["fz"]) > 1.0 and abs(f["pair"]["fx"]) > 1e-3 * abs(f["pair"]["fz"])
    assert f["normal"]["fz"] == pytest.approx(f["pair"]["fz"], rel=1e-9)
    assert abs(f["normal"]["fx"]) < 1e-9 * abs(f["pair"]["fz"])
    # a hollow circle R = 0.1 m about the origin (the body's reference point), fluid around it
    R = 0.1
    pts = sph.lattice((-R, 0, -R), (R, 0, R), dp, 2)
    r = np.hypot(pts[:, 0], pts[:, 2])
    shell = pts[(r < R) & (r > R - 4 * dp)]
    rs = np.hypot(shell[:, 0], shell[:, 2])[:, None]
    ang = np.arange(0, 2 * math.pi, 2.6 * h / (R + dp))
    rad = R + rng.uniform(0.3, 1.5, len(ang)) * dp
    ring = np.stack([rad * np.cos(ang), np.zeros(len(ang)), rad * np.sin(ang)], axis=1)
    c = {form: _wall_pairs(form, shell, shell / rs * 2 * (R - rs), ring, sph.MOVING, np.random.default_rng(5))
         for form in ("pair", "normal")}
    fscale = abs(c["pair"]["fz"])
    assert fscale > 1.0 and abs(c["pair"]["my"]) > 1e-4 * fscale * R
    assert abs(c["normal"]["my"]) < 1e-9 * fscale * R
