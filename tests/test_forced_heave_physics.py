"""Forced-heave physics on small cases (SPEC section 6): signs and magnitudes, the hydrostatic
stiffness, the quarter tank against the full one, wall roughness against Ursell's damping, and
the warnings that weigh the radiation damping against the drag."""
import functools
import json
import math
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from wecpipe import forced_heave as forced
from wecpipe.cases import load_case, parse_case
from wecpipe.cli import cli

from test_forced_heave import SECTION, section

ROOT = Path(__file__).resolve().parents[1]


def test_heaving_section_2d_signs_and_magnitude(tmp_path):
    # 2D rectangular section B = 0.2 m, T = 0.12 m at omega^2 B / (2 g) = 0.63, inviscid:
    # Vugts (1968) gives an added-mass coefficient A33/(rho B T) of about 0.6-1.0 and a damping
    # B33/(rho B T omega) of about 0.3-0.6 there; at D/dp = 10 we ask for the right sign and
    # order of magnitude: [0.3, 1.5] and [0.1, 1.0].
    r = CliRunner().invoke(cli, ["forced-heave", str(section(tmp_path)), "--dim", "2", "--inviscid", "--json",
                                 "--out", str(tmp_path / "o")])
    assert r.exit_code == 0, r.output
    d = json.loads(r.stdout)
    m = 1000 * 0.2 * 0.12
    w = 2 * math.pi / 0.8
    assert 0.3 < d["added_mass"] / m < 1.5
    assert 0.1 < d["radiation_damping"] / (m * w) < 1.0
    for k in ("case", "amplitude", "period", "dp", "added_mass", "radiation_damping", "drag_coefficient", "kc",
              "spread", "particles", "wall_time_s"):
        assert k in d
    np.testing.assert_allclose(d["kc"], 2 * math.pi * 0.03 / 0.2)
    assert d["body_refine"] == 2   # the default body lattice, dp/2
    # the tank's return times: a wave reflected where the damping zone starts is back at the body
    # after 2 (r_zone - R) / c_g, c_g = d omega / dk of omega^2 = g k tanh(k d) (here by central
    # differences, to 1e-6), in periods; with this test's short zone (0.35 wavelengths) that is
    # within the 3 periods simulated, and the run says so
    tank = d["tank"]
    k = 2 * math.pi / tank["wavelength"]
    om = lambda q: math.sqrt(9.81 * q * math.tanh(q * 0.3))
    cg = (om(k * (1 + 1e-5)) - om(k * (1 - 1e-5))) / (2e-5 * k)
    assert abs(om(k) / w - 1) < 1e-9   # the wavelength is the radiated wave's
    zone = tank["half_width"] - tank["damping_length"]
    np.testing.assert_allclose(tank["return_periods"]["zone"], 2 * (zone - 0.1) / cg / 0.8, rtol=1e-6)
    np.testing.assert_allclose(tank["return_periods"]["wall"], 2 * (tank["half_width"] - 0.1) / cg / 0.8, rtol=1e-6)
    assert tank["return_periods"]["zone"] < 3
    assert "damping zone is 0.35 wavelengths long" in r.stderr and "docs/validation.md, 'Tank size'" in r.stderr
    assert (tmp_path / "o" / "section2d_fh_2d_dodp10_q_inviscid.h5").exists()
    assert (tmp_path / "o" / "section2d_fh_2d_dodp10_q_inviscid_force.png").exists()
    # a repeated command reads the finished run back instead of running it again
    r2 = CliRunner().invoke(cli, ["forced-heave", str(section(tmp_path)), "--dim", "2", "--inviscid", "--json",
                                  "--out", str(tmp_path / "o")])
    assert r2.exit_code == 0 and "not repeated" in r2.stderr
    np.testing.assert_allclose(json.loads(r2.stdout)["added_mass"], d["added_mass"], rtol=1e-12)


@pytest.mark.parametrize("refine", [1, 2])
def test_slow_forced_heave_recovers_hydrostatic_stiffness(tmp_path, refine):
    # T = 6 s, far below the tank's first sloshing frequency (T1 = 2 W / sqrt(g d) = 1.05 s) and
    # with omega^2 A33 ~ 1 % of K33: the in-phase force -b1/a is the quasi-static stiffness.
    # In a closed tank of width W the displaced water raises the whole surface, so that
    # stiffness is rho g B W / (W - B) (here 1.29 K33; mass conservation), which SPH must
    # recover within 5 %. No damping zone: it would hold back the level's adjustment. The body
    # on the finer lattice (dp/2) is the same wall to the fluid and must give the same stiffness.
    case = parse_case(SECTION.format(period=6.0, periods=2, analysis=1, tank=0.034, damp=0.001), "slow.toml")
    fs = forced.setup(case, dim=2, quarter=True, alpha=0.0, body_refine=refine)
    w_tank = 2 * fs.half_width
    run = forced.run(fs, 2, snapshot=False)
    fit, co = forced.analyse(run, case, 1)
    k33 = 1000 * 9.81 * 0.2
    np.testing.assert_allclose(-fit.b1[0] / 0.03, k33 * w_tank / (w_tank - 0.2), rtol=0.05)


@pytest.mark.slow
def test_quarter_tank_matches_full_tank_3d():
    # the same lattice run as a quarter (two symmetry planes, mirror particles) and as the full
    # tank over half a period (tiny 3D case): the full tank's flow is mirror-symmetric, so the
    # quarter's mirror particles must reproduce its force history. Measured the same to 3e-13 of
    # the force's swing; 1e-4 is allowed, room for rounding that the flow amplifies on another
    # machine, where a wrong mirror term changes the pairs it touches at order one
    text = """
name = "tiny3d"
[body]
shape = "cylinder"
diameter = 0.12
draft = 0.06
[water]
depth = 0.08
[forced_heave]
amplitude = 0.012
period = 0.3
periods = 2
analysis_periods = 1
tank_wavelengths = 0.25
damping_wavelengths = 0.1
coefsound = 8
alpha = 0.0
"""
    case = parse_case(text, "tiny3d.toml")
    res = {}
    for q in (True, False):
        fs = forced.setup(case, dim=3, quarter=q, dp=0.01)
        res[q] = forced.run(fs, 0.5, snapshot=False)   # half a period: the ramp's first half
    assert res[True].steps == res[False].steps
    np.testing.assert_allclose(res[True].time, res[False].time, rtol=0, atol=1e-12)
    peak = np.max(np.abs(res[False].force - res[False].force[0]))
    assert peak > 0.05 * abs(res[False].force[0])   # the body has moved the water
    np.testing.assert_allclose(res[True].force, res[False].force, rtol=0, atol=1e-4 * peak)


CIRCLE = """
name = "circle2d"
[body]
shape = "sphere"
diameter = 5.0
[water]
depth = 8.0
[forced_heave]
amplitude = 0.25
period = 3.2
d_over_dp = 12
alpha = 0.0
periods = 6
analysis_periods = 3
tank_wavelengths = 1.5
damping_wavelengths = 1.0
wall_force = "{wall_force}"
body_refine = {refine}
"""


@functools.lru_cache(maxsize=None)
def _radiated_over_input_power(wall_force, refine=1):
    # inviscid heave of the half-immersed circle R = 2.5 m at T = 3.2 s (K R = 0.98), D/dp = 12:
    # P_in = <-F v> against the energy flux of the two radiated waves, 2 x 1/2 rho g |eta_1|^2 c_g,
    # |eta_1| the first harmonic of the surface (water column from the particle areas) at
    # x = 5-8 m, past the evanescent modes and before the damping zone (at 9.5 m)
    from wecpipe.models.freqdomain import wavenumber
    case = parse_case(CIRCLE.format(wall_force=wall_force, refine=refine), "circle2d.toml")
    fs = forced.setup(case, dim=2, quarter=True)
    gauges = np.array([5.0, 6.0, 7.0, 8.0])
    assert gauges[-1] < fs.half_width - fs.damping_length - 1.0
    period = 3.2
    run, t, eta, _wall = forced.gauged_run(fs, 6, gauges, period / 32)
    sel = t > 3 * period - 1e-9
    m = np.stack([np.ones(sel.sum()), np.sin(fs.omega * t[sel]), np.cos(fs.omega * t[sel])], axis=1)
    c = np.linalg.lstsq(m, eta[sel], rcond=None)[0]
    amp = np.hypot(c[1], c[2])
    k = float(wavenumber(np.array([fs.omega]), fs.depth, 9.81)[0])
    cg = 0.5 * fs.omega / k * (1 + 2 * k * fs.depth / math.sinh(2 * k * fs.depth))
    p_wave = np.mean(1000.0 * 9.81 * amp ** 2 * cg)
    ft = run.time > 3 * period - 1e-9
    p_in = np.trapezoid(-run.force[ft] * run.velocity[ft], run.time[ft]) / (run.time[ft][-1] - run.time[ft][0])
    _fit, co = forced.analyse(run, case, 3)
    return p_wave / p_in, co.radiation_damping


def test_body_on_a_finer_lattice_is_a_smoother_wall():
    # The same energy budget with the body's particles at dp/2 (body_refine = 2, the default)
    # instead of dp: a finer wall is less rough on the fluid's scale, so less power is lost near
    # the body and B33 from the force comes down towards Ursell's (1949) 7821 N s/m per m
    # (studies/energy_budget_2d.py; docs/validation.md, "Wall roughness", for finer runs).
    # At this coarse D/dp = 12 (measured: P_wave / P_in 0.55 -> 0.78, B33 +47 % -> +20 % of
    # Ursell's) the test asks for the ratio up by 0.12, B33 down by 12 %, dp/1 more than 35 %
    # above Ursell's and dp/2 less than 30 %: a finer body that changed nothing fails them all.
    ursell_b33 = 7821.0
    ratio_1, b33_1 = _radiated_over_input_power("pair", 1)
    ratio_2, b33_2 = _radiated_over_input_power("pair", 2)
    assert ratio_2 > ratio_1 + 0.12
    assert b33_2 < 0.88 * b33_1
    assert b33_1 > 1.35 * ursell_b33
    assert abs(b33_2 / ursell_b33 - 1) < 0.30


def test_radiation_share_is_b33_over_the_drag_damping_that_fh4_reads():
    # The short-zone warning weighs a tank's reflection by B33 / B_drag, B_drag the linear
    # damping whose force [FH-4] reads as the case's Cd. So a force a1 = -(B33 + B33/share) omega a
    # must give back the case's Cd through fourier.coefficients (to round-off, 1e-12); and the
    # two shipped cylinders give the figures the warning quotes (share 0.17 and 1.7, with their
    # BEM B33 at the forcing period: 3.971 and 44.88 kg/s, cases/*.toml).
    from types import SimpleNamespace

    from wecpipe.analysis import fourier
    from wecpipe.forced_heave import checks
    for name, b33, expect in (("cylinder2", 3.971, 0.17), ("cylinder1", 44.88, 1.7)):
        case = load_case(ROOT / "cases" / f"{name}.toml")
        fh = case.forced_heave
        fs = SimpleNamespace(omega=2 * math.pi / fh.period, amplitude=fh.amplitude, three_dimensional_force=True)
        share = checks.radiation_share(case, fs, b33)
        assert round(share, 2 if share < 1 else 1) == expect
        a1 = -(b33 + b33 / share) * fs.omega * fs.amplitude
        fit = fourier.HarmonicFit(np.array([0.0]), np.array([a1]), np.array([1]))
        co = fourier.coefficients(fit, omega=fs.omega, amplitude=fs.amplitude, density=case.water.density,
                                  gravity=case.water.gravity, area=case.body.waterplane_area, radiation_damping=b33)
        assert math.isclose(co.drag_coefficient, case.body.drag_coefficient, rel_tol=1e-12)
    # unknown where there is no BEM B33, a 2D section, or no Cd in the case
    assert checks.radiation_share(case, fs, None) is None
    assert checks.radiation_share(case, SimpleNamespace(omega=1.0, amplitude=0.1, three_dimensional_force=False), 3.0) is None


@pytest.mark.parametrize("name,coefsound,warns", [("cylinder2_axi", None, False), ("cylinder2", 5.0, False),
                                                  ("cylinder2", 3.0, True), ("cylinder1", 5.0, False)])
def test_low_sound_speed_warning_follows_ten_times_the_edge_speed(name, coefsound, warns):
    # Weak compressibility ([SPH-6]) wants c0 >= 10 |v|max; the fastest fluid sits at the body's
    # edge, about 2 a omega (1.4 measured in cylinder2's axisymmetric run at D/dp = 50). For
    # cylinder2 (a = 0.1 m, T = 1.2 s, depth 1 m) the bound 20 a omega = 10.47 m/s lies between
    # coefsound 3 (9.40 m/s: warns) and 5 (15.66 m/s: quiet); the shipped fast case and
    # cylinder1 (20 a omega = 3.77 m/s) stay quiet. The comparison is of numbers set by the case
    # alone, so the thresholds are exact; the case loader's own floor is coefsound 5, so 3 is put
    # straight into the parsed case. The set-up is forced.setup's (a coarse 2D one: c0, a and
    # omega do not depend on the geometry or dp).
    import dataclasses

    from wecpipe.forced_heave import checks
    case = load_case(ROOT / "cases" / f"{name}.toml")
    cs = case.forced_heave.coefsound if coefsound is None else coefsound
    case = dataclasses.replace(case, forced_heave=dataclasses.replace(case.forced_heave, coefsound=cs))
    fs = forced.setup(case, dim=2, d_over_dp=30)
    msg = checks.sound_speed_warning(case, fs)
    assert (msg is not None) == warns, msg
    if warns:
        assert f"forced_heave.coefsound = {cs:g}" in msg and "10.5 m/s" in msg


@pytest.mark.parametrize("name,b33,coefsound,warns", [
    ("cylinder1", 44.88, 5.0, True), ("cylinder1", 44.88, 7.5, True), ("cylinder1", 44.88, 15.0, False),
    ("cylinder2", 3.971, 5.0, False), ("cylinder2_axi", 3.971, None, False), ("cylinder1", None, 5.0, False)])
def test_low_sound_speed_warns_where_the_radiation_damping_weighs(name, b33, coefsound, warns):
    # A reduced c0 left cylinder2's Cd (B33 over the drag's linear damping 0.17) within 0.02 of
    # coefsound 15, while cylinder1's (1.7) scattered by 0.3 over coefsound 5, 7.5 and 15 (D/dp =
    # 28, six periods; docs/axisymmetric.md, 'A Cd in under an hour'). So a run below the default coefsound
    # warns when that ratio passes RADIATION_SHARE_LOW_C0 = 0.5: cylinder1 at 5 and 7.5 warns, at 15 it does not;
    # cylinder2 and the shipped fast case (both 0.17) stay quiet, and so does a run with no BEM
    # B33 (the ratio unknown). B33 is the BEM value at the forcing period (cases/*.toml, as in
    # the test above). The thresholds are comparisons of numbers set by the case alone: exact.
    import dataclasses
    from types import SimpleNamespace

    from wecpipe.forced_heave import checks
    case = load_case(ROOT / "cases" / f"{name}.toml")
    if coefsound is not None:
        case = dataclasses.replace(case, forced_heave=dataclasses.replace(case.forced_heave, coefsound=coefsound))
    fh = case.forced_heave
    fs = SimpleNamespace(omega=2 * math.pi / fh.period, amplitude=fh.amplitude, three_dimensional_force=True)
    msg = checks.low_c0_radiation_warning(case, checks.radiation_share(case, fs, b33))
    assert (msg is not None) == warns, msg
    if warns:
        assert f"forced_heave.coefsound = {fh.coefsound:g} is below 15" in msg and "weighs 1.7 times" in msg
