"""Two resolution levels (SPEC section 9, wecpipe/sph/refine.py, cpp/sph/levels.hpp)."""
import math
import sys
from pathlib import Path

import numpy as np
import pytest

from wecpipe import sph
from wecpipe.sph import refine

from test_sph_core import _dam_break, _forced_heave_sim, _periodic_box_sim

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))


@pytest.mark.parametrize("make,steps", [(lambda: _dam_break(2, 0.01, boundary="mdbc", half_pairs=False), 30),
                                        (lambda: _periodic_box_sim(False), 10),
                                        (lambda: _forced_heave_sim("axi", 12, 0.5, False), 30)],
                         ids=["dambreak2d_mdbc", "periodic3d", "axisymmetric"])
def test_per_particle_smoothing_equal_to_h_gives_the_uniform_rates(make, steps):
    # The per-particle smoothing path (pair constants at h_ab, one loop instantiation of its
    # own) with every h_a = h must compute what the uniform gather loop does: only the
    # kernel constant's rounding (alpha_D from c_dim / h^dim) differs, 1e-11 after tens of
    # steps in the axisymmetric tank (measured 5e-11 relative), 1e-9 leaves room while a
    # wrong h_ab or constant would be of the size of the rates.
    out = []
    for per_particle in (False, True):
        sim = make()
        if per_particle:
            a = sim.arrays()
            sim.set_smoothing(np.asarray(a["h"])[np.argsort(a["id"])])
        for _ in range(steps):
            sim.step()
        sim.compute_rates()
        a = sim.arrays()
        o = np.argsort(a["id"])
        out.append((np.asarray(sim.last_acceleration()).reshape(-1, 3)[o], np.asarray(sim.last_density_rate())[o]))
    (a0, d0), (a1, d1) = out
    assert np.abs(a1 - a0).max() <= 1e-9 * np.abs(a0).max()
    assert np.abs(d1 - d0).max() <= 1e-9 * np.abs(d0).max()


@pytest.mark.parametrize("dim,axi", [(2, False), (2, True), (3, False)], ids=["2d", "axi", "3d"])
def test_children_conserve_mass_and_momentum(dim, axi):
    # every split: the children's masses add up to the parent's and they share its velocity,
    # so mass and momentum are kept to round-off (1e-12 relative); in (r, z) each child has
    # the ring mass of its own radius, rho0 2 pi r dp_fine^2, as the fine lattice would
    rng = np.random.default_rng(3)
    dp = 0.02
    n = 50
    pos = rng.uniform(0.05, 0.5, (n, 3))
    if dim == 2:
        pos[:, 1] = 0.0
    mass = 1000.0 * 2 * math.pi * pos[:, 0] * dp ** 2 if axi else np.full(n, 1000.0 * dp ** dim)
    vel = rng.normal(0, 0.3, (n, 3))
    c_pos, c_mass = refine.children(pos, mass, dp, dim, axi)
    assert c_pos.shape == (n, 2 ** dim, 3)
    np.testing.assert_allclose(c_mass.sum(axis=1), mass, rtol=1e-12)
    np.testing.assert_allclose(c_pos.mean(axis=1), pos, rtol=0, atol=1e-15)
    mom = (c_mass[:, :, None] * vel[:, None, :]).sum(axis=1)
    np.testing.assert_allclose(mom, mass[:, None] * vel, rtol=1e-12)
    if axi:
        np.testing.assert_allclose(c_mass, 1000.0 * 2 * math.pi * c_pos[:, :, 0] * (dp / 2) ** 2, rtol=1e-12)


def test_adapt_creates_children_where_fluid_came_in_and_drops_fine_beyond_the_band():
    ref = refine.Refinement(lo=(0.2, 0, 0.2), hi=(0.4, 0, 0.4), dp=0.02, dim=2)
    coarse = sph.lattice((0, 0, 0), (0.6, 0, 0.6), ref.dp, 2)
    fine = refine.fine_points(coarse, ref)
    assert np.all(ref.inside(fine, ref.band)) and len(fine) > 4 * np.sum(ref.inside(coarse))
    # a fine particle moved out beyond the band, and a cell of the band emptied of fine fluid
    fine = fine.copy()
    fine[0] = [0.05, 0.0, 0.05]
    cell = np.flatnonzero(np.max(np.abs(fine[:, [0, 2]] - [0.19, 0.31]), axis=1) < 0.01)
    assert len(cell) == 4
    fine = np.delete(fine, cell, axis=0)
    pos = np.concatenate([coarse, fine])
    n_c = len(coarse)
    level = np.concatenate([np.zeros(n_c, np.int32), np.ones(len(fine), np.int32)])
    mass = np.where(level == 1, 1000 * ref.dp_fine ** 2, 1000 * ref.dp ** 2)
    vel = np.zeros_like(pos)
    vel[:, 0] = np.arange(len(pos))
    res = refine.adapt(pos, vel, np.full(len(pos), 1000.0), mass, np.zeros(len(pos), np.int32), level, ref)
    assert res.removed == 1 and res.created == 1
    kids = res.level[-4:] == 1
    assert kids.all()
    np.testing.assert_allclose(res.pos[-4:].mean(axis=0), [0.19, 0.0, 0.31], atol=1e-12)
    np.testing.assert_allclose(res.mass[-4:].sum(), 1000 * ref.dp ** 2, rtol=1e-12)
    assert np.all(res.vel[-4:, 0] == res.vel[res.source[-1] == res.source, 0][0])
    assert len(res.pos) == len(pos) - 1 + 4


def _two_level_tank(width, depth, dp, box_lo, box_hi):
    """A 2D hydrostatic tank: coarse particles everywhere, fine ones in the box and its band."""
    st = sph.SolverSettings(dim=2, dp=dp, c0=20 * math.sqrt(9.81 * depth), lo=(0, 0, 0),
                            hi=(width, 0, 1.5 * depth), refine_box=(box_lo, box_hi))
    ref = refine.Refinement(box_lo, box_hi, dp, 2)
    coarse = sph.lattice((0, 0, 0), (width, 0, depth), dp, 2)
    wa = sph.box_walls((0, 0, 0), (width, 0, 1.5 * depth), dp, 2, sph.wall_layers(dp, 2))
    ps = refine.two_level_set(coarse, [(wa, 1, -1)], ref, 1000.0, 9.81, st.eos_b, depth)
    return sph.make_simulation(st, ps), ps, ps.level


def test_hydrostatic_tank_with_a_refined_box_stays_at_rest():
    # A box of fine particles in the middle of a tank at rest (level edges across and along the
    # depth). After 1 s (about 10 sloshing periods of the start-up transient): the pressure of
    # the active particles near each point of lines through the box and its edges, corrected to
    # the point's depth, is rho g (d - z) within 2 % (the bound; measured 0.8 to 1.1 %
    # high, as the uniform coarse tank is at this spacing; rows nearer the surface than 2.5 dp,
    # where rho g (d - z) is small, are left out), at each depth the points across the level
    # edges agree within 0.5 % (measured 0.2 %), and no active particle moved by its own spacing
    # (measured: fine 0.005 dp_f, coarse 0.03 dp).
    width, depth, dp = 0.5, 0.25, 0.025
    lo, hi = (0.15, 0.0, 0.075), (0.35, 0.0, 0.175)
    sim, ps, level = _two_level_tank(width, depth, dp, lo, hi)
    sph.run(sim, 1.0)
    a = sim.arrays()
    o = np.argsort(a["id"])
    x, z, rho = a["x"][o], a["z"][o], a["rho"][o]
    active = (a["kind"][o] == 0) & (np.asarray(sim.passive())[o] == 0)
    disp = np.hypot(x - ps.pos[:, 0], z - ps.pos[:, 2])
    spacing = np.where(level == 1, dp / 2, dp)
    assert np.all(disp[active] < spacing[active])
    p = sim.eos_b * ((rho / 1000.0) ** 7 - 1.0) + 1000 * 9.81 * z
    ratios = np.zeros((6, 7))
    for i, zq in enumerate((0.04, 0.065, 0.085, 0.125, 0.165, 0.185)):
        for j, xq in enumerate((0.07, 0.14, 0.16, 0.25, 0.34, 0.36, 0.43)):
            near = active & (np.hypot(x - xq, z - zq) < 1.5 * dp)
            ratios[i, j] = (p[near].mean() - 1000 * 9.81 * zq) / (1000 * 9.81 * (depth - zq))
    assert np.all(np.abs(ratios - 1.0) < 0.02), ratios
    assert np.all(np.ptp(ratios, axis=1) < 0.005), ratios


def test_rebuild_adds_children_and_carries_the_run_on():
    # a running two-level tank whose band lost the fine fluid of one coarse cell: rebuild()
    # gives a simulation with that cell's four children, the same time and step count, the
    # boundary particles unchanged, and the fluid's mass grown by exactly the parent's mass
    # (the parent stays: passive or active, it is the coarse level's)
    width, depth, dp = 0.6, 0.3, 0.02
    lo, hi = (0.2, 0.0, 0.08), (0.4, 0.0, 0.22)
    st = sph.SolverSettings(dim=2, dp=dp, c0=20 * math.sqrt(9.81 * depth), lo=(0, 0, 0),
                            hi=(width, 0, 1.5 * depth), refine_box=(lo, hi))
    ref = refine.Refinement(lo, hi, dp, 2)
    coarse = sph.lattice((0, 0, 0), (width, 0, depth), dp, 2)
    fine = refine.fine_points(coarse, ref)
    cell = np.max(np.abs(fine[:, [0, 2]] - [0.19, 0.15]), axis=1) < 0.01
    fine = fine[~cell]
    wa = sph.box_walls((0, 0, 0), (width, 0, 1.5 * depth), dp, 2, sph.wall_layers(dp, 2))
    ps = sph.assemble([(wa, 1, -1), (np.concatenate([coarse, fine]), 0, -1)], dp, 2, 1000.0, 9.81, st.eos_b, depth)
    level = np.concatenate([np.zeros(len(wa) + len(coarse), np.int32), np.ones(len(fine), np.int32)])
    ps.mass[level == 1] = 1000.0 * ref.dp_fine ** 2
    ps.h, ps.level = refine.smoothing(level, ref), level
    sim = sph.make_simulation(st, ps)
    for _ in range(5):
        sim.step()
    new, res = refine.rebuild(sim, ps, ref, lambda p: sph.make_simulation(st, p))
    assert res.created == 1 and res.removed == 0
    assert new is not sim and new.size == sim.size + 4
    assert new.time == sim.time and new.steps == sim.steps
    a0, a1 = sim.arrays(), new.arrays()
    o0, o1 = np.argsort(a0["id"]), np.argsort(a1["id"])
    f0, f1 = a0["kind"][o0] == 0, a1["kind"][o1] == 0
    np.testing.assert_array_equal(a1["x"][o1][~f1], a0["x"][o0][~f0])
    np.testing.assert_allclose(a1["mass"][o1][f1].sum() - a0["mass"][o0][f0].sum(), 1000.0 * dp ** 2, rtol=1e-9)
    assert np.sum(np.asarray(a1["level"]) == 1) == np.sum(level == 1) + 4
    same, res2 = refine.rebuild(new, ps, ref, lambda p: sph.make_simulation(st, p))
    assert same is new and res2.created == 0 and res2.removed == 0
    new.step()


def test_overlap_box_moves_in_only_the_sides_that_lie_in_the_water():
    # A box through the surface of a tank [0, 1] x [0, 0.5]: its two sides and its bottom lie in
    # the water and move in by the width; its top (above the surface) stays. A box reaching past
    # the tank's left wall (or an axis) keeps that side.
    ref = refine.Refinement((0.3, 0.0, 0.2), (0.7, 0.0, 0.6), 0.04, 2)
    lo, hi = refine.overlap_box(ref, 0.05, (0.0, 0.0, 0.0), (1.0, 0.0, 0.5))
    assert lo == pytest.approx((0.35, 0.0, 0.25)) and hi == pytest.approx((0.65, 0.0, 0.6))
    ref = refine.Refinement((-0.1, 0.0, 0.2), (0.7, 0.0, 0.6), 0.04, 2)
    lo, hi = refine.overlap_box(ref, 0.05, (0.0, 0.0, 0.0), (1.0, 0.0, 0.5))
    assert lo[0] == -0.1 and hi[0] == pytest.approx(0.65)


def test_overlap_band_is_active_on_both_levels():
    # With an inner box, fine particles are passive outside the refinement box and coarse ones
    # only inside the inner box: in the band between, both levels are active. An inner box that
    # leaves the refinement box is refused.
    width, depth, dp = 0.5, 0.25, 0.025
    lo, hi = (0.15, 0.0, 0.075), (0.35, 0.0, 0.175)
    ilo, ihi = (0.2, 0.0, 0.1), (0.3, 0.0, 0.175)
    sim, ps, level = _two_level_tank(width, depth, dp, lo, hi)
    sim.set_level_overlap(list(ilo), list(ihi))
    a = sim.arrays()
    lv = level[a["id"]]
    fl = a["kind"] == 0
    passive = np.asarray(sim.passive()) == 1
    in_box = refine.Refinement(lo, hi, dp, 2).inside(np.c_[a["x"], a["y"], a["z"]])
    in_inner = refine.Refinement(ilo, ihi, dp, 2).inside(np.c_[a["x"], a["y"], a["z"]])
    assert np.array_equal(passive[fl & (lv == 1)], ~in_box[fl & (lv == 1)])
    assert np.array_equal(passive[fl & (lv == 0)], in_inner[fl & (lv == 0)])
    band = fl & in_box & ~in_inner
    assert np.any(band & (lv == 0) & ~passive) and np.any(band & (lv == 1) & ~passive)
    with pytest.raises(ValueError, match="within the refinement box"):
        sim.set_level_overlap([0.1, 0.0, 0.1], list(ihi))


def test_standing_wave_through_an_overlap_band_keeps_its_period_and_decay():
    # The first sloshing mode of benchmarks/refine_standing_wave.py (1 m x 0.5 m, d/dp 12.5
    # coarse, the fine box through the surface, 3 periods), with the first-order (MLS) velocity
    # and an overlap band of 1.5 coarse h: its period and decay per period within 2 % (the
    # issue's bound) of the uniform run's. The uniform runs at d/dp 12.5 and 25 agree within
    # 0.2 % in both, so the coarse one stands for the fine one here. Measured: -0.2 % and -0.7 %
    # (4 periods against the fine run: -0.04 % and -0.5 %). Without the band this wave grows by
    # 22 % a period (docs/refinement.md).
    import refine_standing_wave as bench
    dp = bench.DEPTH / 12.5
    uniform = bench.run(dp, 3, False)
    two = bench.run(dp, 3, True, "mls", overlap=1.5)
    assert two["period"] == pytest.approx(uniform["period"], rel=0.02)
    assert two["decay_per_period"] == pytest.approx(uniform["decay_per_period"], rel=0.02)
    assert two["fit_misfit"] < 0.02
