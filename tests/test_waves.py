"""Wave generation and analysis (SPEC section 8): piston theory [WV-1], the harmonic and zero
up-crossing analysis, the reflection analysis [WV-4], and the SPH flume."""
import math

import numpy as np
import pytest

from wecpipe.waves import theory


def test_biesel_transfer_function_limits():
    # shallow water: H/S -> kd (the piston pushes the whole column); deep water: H/S -> 2
    for kd in (1e-3, 1e-2):
        assert theory.biesel_ratio(kd, 1.0) == pytest.approx(kd, rel=1e-4)
    assert theory.biesel_ratio(20.0, 1.0) == pytest.approx(2.0, rel=1e-12)
    assert theory.biesel_ratio(1e4, 1.0) == 2.0
    # monotonic in between
    r = [theory.biesel_ratio(k, 1.0) for k in np.linspace(0.1, 5, 50)]
    assert np.all(np.diff(r) > 0)


def test_piston_motion_ramps_in_and_its_velocity_is_its_derivative():
    stroke, k, t, x, v = theory.piston_motion(0.1, 1.2, 1.0, 9.81, 6.0)
    assert x[0] == 0 and v[0] == 0
    assert np.max(np.abs(x[t > 2.4])) == pytest.approx(0.5 * stroke, rel=1e-3)
    np.testing.assert_allclose(np.gradient(x, t)[5:-5], v[5:-5], atol=2e-3 * np.max(np.abs(v)))


def test_harmonic_and_zero_crossing_analysis_of_a_known_record():
    t = np.arange(0, 20, 0.01)
    w = 2 * math.pi / 1.3
    eta = 0.02 + 0.05 * np.cos(w * t - 0.4)
    a, c = theory.harmonic(t, eta, w)
    assert abs(a) == pytest.approx(0.05, rel=1e-9) and np.angle(a) == pytest.approx(-0.4, abs=1e-9)
    assert c == pytest.approx(0.02, abs=1e-9)
    tz, hz = theory.zero_up_crossing(t, eta)
    assert tz == pytest.approx(1.3, rel=1e-4) and hz == pytest.approx(0.1, rel=1e-3)


@pytest.mark.parametrize("kr", [0.0, 0.1, 0.5])
def test_mansard_funke_separates_incident_and_reflected_waves(kr):
    # a standing pattern of known parts, at gauges spaced as the flume's (lambda/10, lambda/4)
    k = 2 * math.pi / 2.2
    x = np.array([1.0, 1.22, 1.55])
    ai, ar = 0.05 * np.exp(0.3j), kr * 0.05 * np.exp(-1.1j)
    b = ai * np.exp(-1j * k * x) + ar * np.exp(1j * k * x)
    got_i, got_r, got_k = theory.mansard_funke(x, b, k)
    assert got_i == pytest.approx(0.05, rel=1e-10) and got_k == pytest.approx(kr, abs=1e-10)


FLUME = """
name = "small_flume"
[body]
shape = "cylinder"
diameter = 0.05
draft = 0.04
[water]
depth = 0.1
[waves]
height = 0.02
period = 0.53
"""


@pytest.fixture(scope="module")
def small_flume_run():
    # depth 0.1 m, T = 0.53 s (wavelength 0.40 m, kd = 1.6), H = 0.02 m at H/dp = 2: 2,300
    # particles, seven periods, about 20 s on two cores
    from wecpipe.cases import parse_case
    from wecpipe.waves import flume, tank
    case = parse_case(FLUME, "small_flume.toml")
    fl = tank.setup(case, h_over_dp=2, periods=7)
    r = flume.run(fl, 7 * fl.period)
    return fl, r, flume.analyse(fl, r.time, r.elevation)


def test_flume_generates_the_target_wave(small_flume_run):
    # Biesel's stroke gives the target height two depths from the paddle within 10 % (the issue's
    # bound at a coarse resolution; measured -8.2 %), at the target period within 1 % (measured
    # 0.4 %); further down the flume the wave loses height (docs/waves.md, about 12 % per
    # wavelength here), so no gauge may exceed the target by more than 5 %
    fl, r, res = small_flume_run
    near = res["gauges"]["near"]
    assert near["height"] == pytest.approx(fl.height, rel=0.10)
    for name in ("near", "mf1", "mf2"):
        assert res["gauges"][name]["period"] == pytest.approx(fl.period, rel=0.01), name
    assert all(g["height"] is None or g["height"] < 1.05 * fl.height for g in res["gauges"].values())
    # the beach takes the wave: what comes back is a small part of what goes out
    assert res["reflection"] is not None and res["reflection"]["coefficient"] < 0.2
    assert np.all(np.isfinite(r.elevation))


def test_waves_command_rejects_bad_input(tmp_path):
    from click.testing import CliRunner
    from wecpipe.cli import cli
    path = tmp_path / "f.toml"
    path.write_text(FLUME)
    for args, field in ((["--height", "0.2"], "breaking limit"), (["--period", "inf"], "period = inf"),
                        (["--h-over-dp", "0"], "h_over_dp = 0"), (["--periods", "2"], "--periods = 2")):
        r = CliRunner().invoke(cli, ["waves", str(path), *args, "--out", str(tmp_path / "o")])
        assert r.exit_code == 2 and field in r.stderr and "Traceback" not in r.output, (args, r.output)
    assert not (tmp_path / "o").exists()
