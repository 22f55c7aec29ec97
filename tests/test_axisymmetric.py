"""Axisymmetric (r, z) SPH mode (SPEC section 5b): still tank, standing wave, ring-mass forces,
and the forced-heave set-up's checks. Coarse versions of benchmarks/study_axisymmetric.py."""
import dataclasses
import math

import numpy as np
import pytest
from click.testing import CliRunner

from wecpipe import forced_heave as forced, sph
from wecpipe.sph import axiverify
from wecpipe.forced_heave import experiment
from wecpipe.cases import CaseError, load_case, parse_case
from wecpipe.cli import cli

SMALL = """
name = "small"
[body]
shape = "{shape}"
diameter = 0.2
draft = 0.1
[water]
depth = 0.3
[bem]
# coarse (the command's BEM reference is not what these tests check): seconds, not a minute
panel_size = 0.025
omega_min = 5.0
omega_max = 11.0
n_omega = 4
[forced_heave]
amplitude = 0.02
period = 0.8
d_over_dp = 20
tank_wavelengths = 0.6
damping_wavelengths = 0.3
coefsound = 10
"""


def test_ring_masses_and_area_mass_of_a_uniform_lattice():
    # m_a = rho0 2 pi r_a dp^2: the ring masses of a lattice filling r < R, 0 < z < H add up to
    # rho0 pi R^2 H exactly (midpoint rule in r is exact for the linear integrand 2 pi r)
    dp, R, H = 0.01, 0.2, 0.1
    pts = sph.lattice((0.0, 0.0, -H), (R, 0.0, 0.0), dp, 2)
    ps = sph.assemble([(pts, sph.FLUID, -1)], dp, 2, 1000.0, 9.81, 1e5, 0.0, axisymmetric=True)
    np.testing.assert_allclose(ps.mass.sum(), 1000.0 * math.pi * R ** 2 * H, rtol=1e-12)
    with pytest.raises(ValueError, match="r = x > 0"):
        sph.assemble([(pts - [R, 0, 0], sph.FLUID, -1)], dp, 2, 1000.0, 9.81, 1e5, 0.0, axisymmetric=True)
    # the core's area monitor sees V/dp^2 = 1 on the initial lattice
    st = sph.SolverSettings(dim=2, dp=dp, c0=10.0, lo=(0, 0, -H), hi=(R, 0, 0.05), axisymmetric=True)
    sim = sph.make_simulation(st, ps)
    lo, hi, outside = sim.area_monitor()
    assert abs(lo - 1) < 2e-3 and abs(hi - 1) < 2e-3 and outside == 0   # density is hydrostatic, not rho0


def test_hoop_term_cancels_the_ring_pair_sum_for_a_lattice_at_rest():
    # [AX-2] with the discrete hoop factor Q_a: for the initial lattice (hydrostatic density,
    # no motion) the radial acceleration of an interior particle is what the planar 2D sum
    # leaves, not a fraction of the hoop term P/(rho r). Measured |a_r| r / (P/rho) up to
    # 2e-5 (largest at the axis); with rho_a/r_a for the hoop it was about 1e-2. 1e-3 allowed.
    tank = axiverify.cylindrical_tank(0.3, 0.3, 0.01)
    sim = sph.make_simulation(tank.settings, tank.particles)
    sim.compute_rates()
    acc = np.asarray(sim.last_acceleration()).reshape(-1, 3)
    a = sim.arrays()
    dp = 0.01
    inner = ((a["kind"] == sph.FLUID) & (a["x"] < 0.3 - 4 * dp) & (a["z"] < -4 * dp) & (a["z"] > -0.3 + 4 * dp))
    ratio = np.abs(acc[inner, 0]) * a["x"][inner] / (a["pressure"][inner] / a["rho"][inner])
    assert inner.sum() > 300 and ratio.max() < 1e-3, ratio.max()


def test_near_axis_blend_is_local_and_keeps_the_lattice_at_rest():
    # SolverSettings(axi_momentum="blend") (SPEC section 5b, near the axis): within 2h of the axis
    # the fluid pairs blend from the uncorrected ring form of [AX-2] to the area form. It must
    # change nothing beyond 2h (bitwise: the same arithmetic), change the near-axis accelerations,
    # and keep the lattice at rest as the ring form does: the same 1e-3 bound on |a_r| r / (P/rho)
    # as above (the area form gives zero for uniform pressure on the mirrored lattice). The blend
    # evaluates every pair from each end (Params::half_pairs does not apply to it), so the ring
    # form it is compared with bitwise does too (as by default).
    tank = axiverify.cylindrical_tank(0.3, 0.3, 0.01)
    acc, arr = [], []
    for form in ("ring_uncorrected", "blend"):
        sim = sph.make_simulation(dataclasses.replace(tank.settings, axi_momentum=form, half_pairs=False),
                                  tank.particles)
        sim.compute_rates()
        a = sim.arrays()
        order = np.argsort(a["id"])
        acc.append(np.asarray(sim.last_acceleration()).reshape(-1, 3)[order])
        arr.append({k: v[order] for k, v in a.items()})
    a, dp, h = arr[1], 0.01, tank.settings.h
    fluid = a["kind"] == sph.FLUID
    far, near = fluid & (a["x"] >= 2 * h), fluid & (a["x"] < 2 * h)
    assert near.sum() > 50 and far.sum() > 300
    np.testing.assert_array_equal(acc[0][far], acc[1][far])
    assert np.abs(acc[0][near] - acc[1][near]).max() > 0
    inner = fluid & (a["x"] < 0.3 - 4 * dp) & (a["z"] < -4 * dp) & (a["z"] > -0.3 + 4 * dp)
    ratio = np.abs(acc[1][inner, 0]) * a["x"][inner] / (a["pressure"][inner] / a["rho"][inner])
    assert ratio.max() < 1e-3, ratio.max()
    with pytest.raises(ValueError, match="axi_momentum = 'rings'"):
        sph.make_simulation(dataclasses.replace(tank.settings, axi_momentum="rings"), tank.particles)


def test_near_axis_viscosity_floor_acts_only_near_the_axis_and_below_alpha():
    # SolverSettings.axis_alpha (forced_heave.axi_axis_alpha): a pair whose nearer ring lies
    # within 2h of the axis gets at least axis_alpha (1 - r_min / 2h) of artificial viscosity.
    # On a tank whose fluid moves at random (approaching pairs, where [SPH-3] acts), with
    # alpha = 0: a particle beyond 4h (every neighbour beyond 2h) must feel exactly the same
    # acceleration with and without the floor (the same arithmetic, bitwise), one near the axis
    # must not; and with alpha = 0.01, at the floor, nothing may change anywhere (bitwise):
    # viscous runs are the runs of earlier versions.
    tank = axiverify.cylindrical_tank(0.3, 0.3, 0.01)
    rng = np.random.default_rng(3)
    ps = tank.particles
    vel = np.where((ps.kind == sph.FLUID)[:, None], rng.normal(0.0, 0.05, ps.vel.shape), 0.0)
    vel[:, 1] = 0.0
    ps = dataclasses.replace(ps, vel=vel)

    def rates(alpha, axis_alpha):
        st = dataclasses.replace(tank.settings, alpha=alpha, axis_alpha=axis_alpha)
        sim = sph.make_simulation(st, ps)
        sim.compute_rates()
        a = sim.arrays()
        order = np.argsort(a["id"])
        return np.asarray(sim.last_acceleration()).reshape(-1, 3)[order], {k: v[order] for k, v in a.items()}

    h = tank.settings.h
    acc0, a = rates(0.0, 0.0)
    acc1, _ = rates(0.0, 0.01)
    fluid = a["kind"] == sph.FLUID
    far, near = fluid & (a["x"] >= 4 * h), fluid & (a["x"] < h)
    assert far.sum() > 300 and near.sum() > 20
    np.testing.assert_array_equal(acc0[far], acc1[far])
    assert np.abs(acc0[near] - acc1[near]).max() > 1e-3 * np.abs(acc0[near]).max()
    np.testing.assert_array_equal(rates(0.01, 0.0)[0], rates(0.01, 0.01)[0])


@pytest.mark.parametrize("name", ["sphere", "cylinder2"])
def test_corrected_ring_form_balances_the_fluid_at_rest_where_walls_meet_the_axis(name):
    # The initial state of the forced-heave runs (hydrostatic density, no motion) at D/dp = 25.
    # Uncorrected ring form: the fluid within 2h of the axis at the floor and under the body
    # gets |a_r| = 0.63 g dp/(2 r) (a hydrostatic pressure over a kernel cut by the wall; every
    # shape), and under the hemisphere's curved bottom a_z = -1.67 g (uniform pressure, kernel
    # cut unevenly in r): the seeds of the near-axis jet of the issue 6 note. The corrected form
    # (the default) measured |a_r| <= 0.018 g / 0.037 g and |a_z| <= 0.12 g / 0.21 g (sphere /
    # cylinder2); the planar 2D lattice leaves up to 0.2-0.4 g on the first row at a wall (the
    # same 0.21 g along cylinder2's whole floor, the far wall's 0.36 g at D/dp = 50), so the test
    # allows the planar wall's 0.25 g in z and a tenth of the uncorrected radial push.
    # The body on the fluid's own lattice (body_refine = 1): on the default finer lattice (dp/2,
    # the true shape) a fluid particle whose cell reaches into a curved body starts nearer than
    # dp to its particles, a start-up push of its own (docs/validation.md, "Wall roughness") that is not this
    # test's subject.
    kw = dict(period=3.2, amplitude=0.25) if name == "sphere" else {}
    fs = forced.setup(load_case(f"cases/{name}.toml"), dim="axi", d_over_dp=25, alpha=0.0, body_refine=1, **kw)
    g, out = fs.settings.gravity, {}
    for form in ("ring", "ring_uncorrected"):
        sim = sph.make_simulation(dataclasses.replace(fs.settings, axi_momentum=form), fs.particles)
        sim.compute_rates()
        acc = np.asarray(sim.last_acceleration()).reshape(-1, 3)
        a = sim.arrays()
        near = (a["kind"] == sph.FLUID) & (a["x"] < 2 * fs.settings.h)
        out[form] = (np.abs(acc[near, 0]).max() / g, np.abs(acc[near, 2]).max() / g)
    assert out["ring_uncorrected"][0] > 0.5, out        # the seed is there without the correction
    assert out["ring"][0] < 0.06 and out["ring"][1] < 0.25, out
    if name == "sphere":
        assert out["ring_uncorrected"][1] > 1.0, out


def test_still_cylindrical_tank_pressure_and_radial_velocity():
    # SPEC section 5b ladder (a), as the forced-heave runs use the mode (h = 1.2 sqrt(2) dp):
    # 0.3 m deep, R = 0.3 m, dp = 0.01 m (30 particles deep). The square lattice is not the
    # discrete equilibrium at this h (the planar twin moves too), so the tank first settles: a
    # 3 s start-up relaxation (velocities damped at 10/s), released at t = 3 s, statistics over
    # 4.5-6 s. Measured: bottom pressure 0.997 (axis), 0.997 (R/2), 0.997 (wall) of rho g d,
    # held at the 1 %; rms radial velocity 6.9e-4 sqrt(g d), held at the 1e-3
    # (over 1.5-3 s after a 1 s relaxation it was 2.4e-3, still decaying: with that relaxation
    # it falls below 1e-3 from t = 5.5 s on); the fastest particle 4.9e-3 sqrt(g d), held at
    # 0.02; density noise within 2h of the axis 1.7e-4 rho0, held at 5e-4; particle areas
    # [0.79, 2.48]: [0.6, 3] allowed, wider than that is a drift.
    r = axiverify.still_tank(0.3, 0.3, 0.01, t_end=6.0, settle=4.5, relax=3.0)
    np.testing.assert_allclose(r["bottom_pressure_ratio"], 1.0, atol=0.01)
    assert r["radial_velocity_rms"] < 1e-3, r["radial_velocity_rms"]
    assert r["radial_velocity_max"] < 0.02, r["radial_velocity_max"]
    assert r["density_noise_axis"] < 5e-4, r["density_noise_axis"]
    assert 0.6 < r["area_range"][0] <= r["area_range"][1] < 3.0, r["area_range"]


def test_axisymmetric_standing_wave_period():
    # ladder (b): eta = A J0(k r) sin(omega t), k R = 3.8317, R = 0.5 m, d = 0.25 m, A = 5 mm,
    # dp = 0.025 m (10 particles deep), h = 1.2 sqrt(2) dp: period within 2 % of
    # omega^2 = g k tanh(k d) (measured +0.46 %, -0.48 % at dp = 0.0125; 2 % is the issue's
    # tolerance). With h = sqrt(2) dp both this and the planar twin are 3-5 % short.
    r = axiverify.standing_wave(0.5, 0.25, 0.025, periods=3.0)
    assert abs(r["period_error"]) < 0.02, r["period_sph"]
    # the same code without the ring terms on the planar mode cos(pi x / R): also within 2 %
    p = axiverify.standing_wave(0.5, 0.25, 0.025, periods=3.0, axisymmetric=False)
    assert abs(p["period_error"]) < 0.02, p["period_sph"]


def test_lattice_measures_of_the_axisymmetric_body():
    case = parse_case(SMALL.format(shape="cylinder"), "s.toml")
    fs = forced.setup(case, dim="axi")
    # cylinder on a lattice aligned with r = 0 and the still level: volume and waterplane exact
    np.testing.assert_allclose(fs.body_volume, math.pi * 0.01 * 0.1, rtol=1e-12)
    np.testing.assert_allclose(fs.waterplane_lattice, math.pi * 0.01, rtol=1e-12)
    assert fs.settings.axisymmetric and fs.settings.symmetry == (None, None)
    assert np.all(fs.particles.pos[:, 0] > 0)


def test_axisymmetric_refusals(tmp_path):
    case = parse_case(SMALL.format(shape="cylinder"), "s.toml")
    with pytest.raises(CaseError, match="no full tank"):
        forced.setup(case, dim="axi", quarter=False)
    box = dataclasses.replace(case, body=dataclasses.replace(case.body, shape="box"))
    with pytest.raises(CaseError, match="body of revolution"):
        forced.setup(box, dim="axi")
    p = tmp_path / "s.toml"
    p.write_text(SMALL.format(shape="cylinder"))
    r = CliRunner().invoke(cli, ["forced-heave", str(p), "--axisymmetric", "--dim", "2"])
    assert r.exit_code == 2 and "--axisymmetric" in r.output and "Traceback" not in r.output
    r = CliRunner().invoke(cli, ["forced-heave", str(p), "--axisymmetric", "--full"])
    assert r.exit_code == 2 and "no full tank" in r.output
    # the form of [AX-2] is a case key; a bad one is a one-line error naming key, value and choices
    p.write_text(SMALL.format(shape="cylinder") + 'axi_momentum = "rings"\n')
    r = CliRunner().invoke(cli, ["forced-heave", str(p), "--axisymmetric"])
    assert r.exit_code == 2 and "Traceback" not in r.output, r.output
    assert "forced_heave.axi_momentum" in r.output and "rings" in r.output and "ring_uncorrected" in r.output
    assert parse_case(SMALL.format(shape="cylinder") + 'axi_momentum = "area"\n', "s.toml").forced_heave.axi_momentum == "area"
    assert case.forced_heave.axi_momentum == "ring"   # the default: the corrected ring form


def test_shipped_cases_are_bodies_of_revolution():
    for name in ("sphere", "cylinder1", "cylinder2"):
        assert load_case(f"cases/{name}.toml").body.axisymmetric


def test_an_sph_instability_is_a_one_line_error(tmp_path, monkeypatch):
    # the solver's instability check (SPEC section 5) reaches the user as one line, exit 1
    def unstable(*a, **k):
        raise RuntimeError("SPH instability at step 12 (t = 0.01 s): particle 3: density outside [0.7, 1.3] rho0")
    monkeypatch.setattr(experiment, "run", unstable)
    p = tmp_path / "s.toml"
    p.write_text(SMALL.format(shape="cylinder"))
    r = CliRunner().invoke(cli, ["forced-heave", str(p), "--axisymmetric", "--inviscid", "--out", str(tmp_path / "o")])
    assert r.exit_code == 1, r.output
    assert "SPH instability at step 12" in r.output and "Traceback" not in r.output
    assert "experimental" in r.output
    assert not list((tmp_path / "o").glob("*.h5"))


def test_a_negative_list_skin_is_refused():
    # the fresh searches gather to 2h + skin: a negative skin would drop pairs inside 2h
    tank = axiverify.cylindrical_tank(0.3, 0.3, 0.02)
    with pytest.raises(ValueError, match="list_skin = -0.1"):
        sph.make_simulation(dataclasses.replace(tank.settings, list_skin=-0.1), tank.particles)
