"""The axisymmetric mode's body in the tank (SPEC section 5b): the inviscid forced heave run
through by the near-axis viscosity floor, the buoyancy from the ring forces at rest, and the
fluid kept out of a fine body whose side lies on a lattice line."""
import dataclasses

import numpy as np
import pytest

from wecpipe import forced_heave as forced, sph
from wecpipe.cases import load_case, parse_case

from test_axisymmetric import SMALL


@pytest.mark.slow
def test_inviscid_cylinder_runs_through_with_the_near_axis_floor():
    # cylinder2's inviscid axisymmetric forced heave at D/dp = 10 (3 periods): without a
    # near-axis viscosity floor a ring near the axis is shot down it and through the floor. At
    # this coarse resolution 2h covers two thirds of the body's radius and the floor needs 0.05
    # (the default 0.01 carries D/dp = 20 and 30 through; docs/axisymmetric.md): with 0.01 or
    # none the run stops before 3.4 s (measured). With 0.05 it must run through, each analysed
    # period's B33 between 3 and 8 times BEM's 4.0 kg/s (separation at the sharp edge, which an
    # inviscid SPH run has too: a period's B33 is chaotic here, 16 to 25 kg/s from runs whose
    # first step or CFL differed by a few per cent) and A33 within 25 % of BEM's 6.08 kg
    # (measured 6.1 to 6.4: coarse). The tank is cut to 0.6 wavelengths with a 0.3 damping band
    # (the subject is the floor; two thirds the particles).
    case = load_case("cases/cylinder2.toml")
    case = dataclasses.replace(case, forced_heave=dataclasses.replace(
        case.forced_heave, axi_axis_alpha=0.05, tank_wavelengths=0.6, damping_wavelengths=0.3))
    fs = forced.setup(case, dim="axi", d_over_dp=10, alpha=0.0)
    assert fs.settings.axis_alpha == 0.05 and fs.settings.alpha == 0.0
    run = forced.run(fs, 3, snapshot=False)
    _fit, co = forced.analyse(run, case, 2)
    b = co.per_period["radiation_damping"]
    assert all(3 * 4.0 < x < 8 * 4.0 for x in b), b
    assert abs(co.added_mass / 6.08 - 1) < 0.25, co.added_mass


@pytest.mark.parametrize("shape", ["cylinder", "sphere"])
def test_buoyancy_of_a_body_at_rest_from_ring_forces(shape):
    # the force on the body integrates p n_z 2 pi r ds: at rest it must be the buoyancy
    # rho g V (lattice volume). SPH's wall offset costs a few per cent, first order in dp:
    # measured +1.2 % / +0.9 % (cylinder) and +1.9 % / +0.1 % (hemisphere, a staircase surface)
    # at D/dp = 20 / 30 over t = 0.3-0.5 s, after the start-up has settled (over 0.3-0.6 s:
    # +1.2 / +0.7 % and +1.9 / -0.1 %). The test asks for 2 % at D/dp = 30 and for the error to
    # fall from 20 to 30 (a force that does not converge to the buoyancy fails).
    case = parse_case(SMALL.format(shape=shape), "s.toml")   # the sphere's draft 0.1 m is its radius
    err = []
    for n in (20, 30):
        fs = forced.setup(case, dim="axi", d_over_dp=n)
        assert fs.symmetry_factor == 1.0 and fs.axisymmetric
        sim = sph.make_simulation(fs.settings, fs.particles)
        sim.run_until(0.5, 10 ** 9)
        bf = sim.body_forces(0)
        t, fz = np.asarray(bf["time"]), np.asarray(bf["fz"])
        err.append(fz[t > 0.3].mean() / (1000 * 9.81 * fs.body_volume) - 1.0)
        assert np.all(np.asarray(bf["fx"]) == 0.0)   # rings: no net radial force is reported
    assert abs(err[1]) < 0.02 and abs(err[1]) < abs(err[0]), err


def test_fluid_stays_out_of_a_fine_body_whose_side_is_on_a_lattice_line():
    # cylinder2 at D/dp = 15: R / dp = 7.5, so a fluid column starts on the side, dp/4 from the
    # fine body's outer column (body_refine 2). mDBC gives the wall particles the pressure of the
    # fluid beside them, which does not push out a fluid particle that starts among them: that
    # column sank into the body (1.0 dp past the surface by t = 0.85 s, 1.65 dp by 1.15 s,
    # measured), and at D/dp = 25 it crossed the hollow body to the axis and stopped the run.
    # The set-up now leaves out a fluid row within dp/4 outside a flat face (the gap to the
    # body's particles is then at least 0.79 dp, as on a face midway between lattice lines); the
    # fluid keeps outside the surface (at most 0.01 dp past it over the first 1.2 s, measured).
    # Bound: 0.5 dp past the surface, i.e. in among the body's outer column, which the unfixed
    # set-up passes at t = 0.65 s. The tank is cut to 0.4 wavelengths with a 0.2 damping band
    # (half the particles): there the fluid came within 0.11 dp past the surface, the unfixed
    # set-up 1.05 dp (measured, with clear_of_flat_faces keeping every point).
    case = load_case("cases/cylinder2.toml")
    case = dataclasses.replace(case, forced_heave=dataclasses.replace(case.forced_heave, tank_wavelengths=0.4,
                                                                      damping_wavelengths=0.2))
    fs = forced.setup(case, d_over_dp=15, dim="axi", body_refine=2)
    ps, dp = fs.particles, fs.dp
    R, draft = case.body.radius, case.body.draft
    body, fluid = ps.kind == sph.MOVING, ps.kind == sph.FLUID
    from scipy.spatial import cKDTree
    gaps = cKDTree(ps.pos[body][:, [0, 2]]).query(ps.pos[fluid][:, [0, 2]])[0]
    assert gaps.min() > 0.75 * dp
    # only the column on the side goes, from the bottom (z = -draft = -14 dp) to the still
    # level: 14 points; the bottom, midway between lattice rows, loses nothing
    assert fs.offsets["side"] == 0.5 and fs.offsets["bottom"] == 0.0
    assert forced.setup(case, d_over_dp=15, dim="axi", body_refine=1).counts["fluid"] - fs.counts["fluid"] == 14
    t, z, _ = forced.motion_table(fs.omega, fs.amplitude, 2.0)
    worst = []

    def probe(sim):
        a = sim.arrays()
        f = a["kind"] == sph.FLUID
        zb = np.interp(sim.time, t, z)
        worst.append(np.max(np.minimum(R - a["x"][f], a["z"][f] - (zb - draft))) / dp)

    forced.run(fs, 0.9, snapshot=False, every=0.05, callback=probe)
    assert len(worst) >= 20
    assert max(worst) < 0.5, max(worst)
