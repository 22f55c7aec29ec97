"""The floating body in SPH (SPEC section 5, "Bodies") and the free decay [DC-1].

The SPH runs use cylinder2 (D = 0.3 m, draft 0.28 m) axisymmetric at D/dp = 10 in a tank one
radiated wavelength wide, at coefsound 10 (the flow's Mach number about 0.01; 1.5 times
fewer steps than 15): coarse, but its natural period, buoyancy and work books are what a
floating body must get right at any resolution.
"""
import json
import math

import numpy as np
import pytest
from click.testing import CliRunner
from scipy.integrate import solve_ivp

from wecpipe.cases import parse_case
from wecpipe.cli import cli
from wecpipe.floating import body as fbody
from wecpipe.floating import decay

CASE = """
name = "cyl_float"
[body]
shape = "cylinder"
diameter = 0.3
draft = 0.28
drag_coefficient = 1.5
[water]
depth = 1.0
[bem]
panel_size = 0.05
omega_min = 1.0
omega_max = 16.0
n_omega = 30
[forced_heave]
d_over_dp = 10
tank_wavelengths = 1
damping_wavelengths = 0.5
coefsound = 10
"""


@pytest.fixture(scope="module")
def case():
    return parse_case(CASE, "cyl_float.toml")


def _run(case, t_after, **kw):
    # held for the default quarter period: a hold of 0.1 s leaves the start-up transient of the
    # fluid force, and the body at rest then moves 11 mm (measured)
    ds = decay.setup(case, dim="axi", **kw)
    return ds, decay.run(ds, ds.hold + t_after).series


def test_decay_analysis_recovers_linear_damping_and_cd_of_a_synthetic_decay():
    # m + A33 = 26 kg, K33 = 693.4 N/m, B = 10 N s/m, Cd = 1.5 on A_d = pi 0.15^2, integrated to 1e-10:
    # [DC-1]'s equivalent linearisation is good to a few 0.1 % at zeta ~ 0.05 (measured 0.2 % on B,
    # 0.4 % on Cd); 3 % leaves room for the turning points' interpolation
    M, K, B, Cd, rho, A = 26.0, 693.4, 10.0, 1.5, 1000.0, math.pi * 0.15 ** 2

    def rhs(_t, y):
        return [y[1], (-K * y[0] - B * y[1] - 0.5 * rho * Cd * A * abs(y[1]) * y[1]) / M]
    t = np.arange(0, 8, 1e-3)
    z, w = solve_ivp(rhs, (0, 8), [0.06, 0.0], t_eval=t, rtol=1e-10, atol=1e-12).y
    fit = decay.fit_decay(t, z, w, t_from=0.0, period_estimate=1.2, stiffness=K, rho=rho, area=A, diameter=0.3)
    assert fit.b_linear == pytest.approx(B, rel=0.03)
    assert fit.drag_coefficient == pytest.approx(Cd, rel=0.03)
    tn = 2 * math.pi * math.sqrt(M / K)
    assert fit.natural_period == pytest.approx(tn, rel=2e-3)
    assert fit.equilibrium == pytest.approx(0.0, abs=1e-4)


def test_body_at_rest_stays_at_its_draft(case):
    # released at equilibrium: the SPH buoyancy carries the displaced mass; the bound is
    # 2 % of the draft (5.6 mm, 0.19 dp here) over half a natural period (1.5 mm measured)
    ds, s = _run(case, 0.6, offset=0.0)
    after = s["time"] >= ds.hold
    assert np.max(np.abs(s["heave"][after])) < 0.02 * case.body.draft


def test_coulomb_pto_above_the_lock_threshold_holds_the_body(case):
    # raised by 0.06 m the body is pulled down by K33 z0 = 41.6 N; friction 1.5 times that holds
    # it (heave within 1 % of the offset), half of it lets it go (it falls by more than 10 %)
    k33z = case.hydrostatic_stiffness * 0.06
    ds, s = _run(case, 0.4, offset=0.06, pto=fbody.PtoSpec(friction=1.5 * k33z))
    after = s["time"] >= ds.hold
    assert np.max(np.abs(s["heave"][after] - 0.06)) < 0.01 * 0.06
    assert np.all(s["velocity"][after] == 0.0)
    ds, s = _run(case, 0.4, offset=0.06, pto=fbody.PtoSpec(friction=0.5 * k33z))
    assert s["heave"][-1] < 0.9 * 0.06


def test_energy_books_of_a_damped_decay_close(case):
    # the fluid's work on the body = the PTO's absorbed energy + the body's kinetic and potential
    # energy change; the core's update makes this exact, so 1e-9 (round-off over some 3000 steps) is
    # the bound, far inside the 1 %. The absorbed energy is the damper's B w^2 dt.
    b = 40.0
    ds, s = _run(case, 0.8, offset=0.06, pto=fbody.PtoSpec(damping=b))
    books = fbody.energy_books(s, ds.mass, case.water.gravity, ds.hold)
    assert books["relative_residual"] < 1e-9
    # the damper takes a good part of the hydrostatic energy K33 z0^2 / 2 = 1.25 J (0.64 J measured)
    assert books["absorbed"] > 0.2 * 0.5 * case.hydrostatic_stiffness * 0.06 ** 2
    t, w = s["time"], s["velocity"]
    i = np.flatnonzero(t >= ds.hold)[1:]
    w_mid = 0.5 * (w[i] + w[i - 1])
    assert books["absorbed"] == pytest.approx(np.sum(b * w_mid ** 2 * (t[i] - t[i - 1])), rel=1e-9)
    assert np.allclose(s["f_pto"][i], -b * w_mid, rtol=1e-9, atol=1e-9)


@pytest.mark.slow
def test_axisymmetric_decay_period_against_bem(case):
    # the natural period of the decay against 2 pi sqrt((m + A33) / K33) with Capytaine's A33 at its
    # own frequency: within 3 % (measured +1.0 % at D/dp = 10)
    from wecpipe.bem import hydro
    from wecpipe.floating.command import bem_period
    ds, s = _run(case, 2.2 * 1.2, offset=0.06)
    fit = decay.fit_decay(s["time"], s["heave"], s["velocity"], t_from=ds.hold, period_estimate=ds.period_estimate,
                          stiffness=ds.stiffness, rho=1000.0, area=case.body.waterplane_area, diameter=0.3)
    coeffs, _ = hydro.bem(case)
    ref = bem_period(case, ds, coeffs)
    assert fit.natural_period == pytest.approx(ref["natural_period"], rel=0.03)
    books = fbody.energy_books(s, ds.mass, case.water.gravity, ds.hold)
    assert books["relative_residual"] < 1e-9 and abs(books["absorbed"]) < 1e-9


def test_decay_command_writes_reads_back_and_rejects_bad_input(case, tmp_path, monkeypatch):
    path = tmp_path / "c.toml"
    path.write_text(CASE)
    r = CliRunner().invoke(cli, ["decay", str(path), "--dim", "axi", "--offset", "0.2"])
    assert r.exit_code == 2 and "offset = 0.21" in r.stderr and "half the draft" in r.stderr
    for args, field in ((["--b-pto", "nan"], "--b-pto"), (["--periods", "0"], "--periods"),
                        (["--mass", "-1"], "--mass"), (["--d-over-dp", "inf"], "--d-over-dp")):
        r = CliRunner().invoke(cli, ["decay", str(path), "--dim", "axi", *args, "--out", str(tmp_path / "bad")])
        assert r.exit_code == 2 and field in r.stderr and "Traceback" not in r.output, (args, r.output)
    assert not (tmp_path / "bad").exists()
    out = tmp_path / "out"
    args = ["decay", str(path), "--dim", "axi", "--periods", "1", "--hold", "0.05", "--no-bem", "-q", "--json",
            "--out", str(out)]
    r = CliRunner().invoke(cli, args)
    assert r.exit_code == 0, r.output
    first = json.loads(r.stdout)
    assert first["offset"] == pytest.approx(0.06) and first["dim"] == "axi" and first["particles"] > 1000
    assert sorted(p.suffix for p in out.iterdir()) == [".csv", ".h5", ".png"]
    r = CliRunner().invoke(cli, args)
    again = json.loads(r.stdout)
    assert "not repeated" in r.stderr and again["final_heave"] == first["final_heave"]
    # the file carries the run key, so a run with another input (periods, PTO, mass) is another
    # file and does not overwrite this one
    assert [p.stem.endswith("_" + first["run_key"][:8]) for p in out.glob("*.h5")] == [True]
    # a fit whose quadratic damping came out negative is reported, not passed off as a Cd
    from types import SimpleNamespace
    fit = SimpleNamespace(damped_period=1.2, natural_period=1.2, zeta=0.1, equilibrium=0.0, b_linear=50.0,
                          drag_coefficient=-20.0, intercept=0.0, slope=0.0, residual=0.0, kc_range=(0.1, 0.3),
                          extrema=np.array([[0.1, 0.06], [0.7, -0.04], [1.3, 0.03], [1.9, -0.02]]))
    monkeypatch.setattr(decay, "fit_decay", lambda *a, **k: fit)
    r = CliRunner().invoke(cli, args)
    assert r.exit_code == 0 and "the Cd from the decay is negative (-20)" in r.stderr, r.output


def test_a_resumed_decay_follows_the_uninterrupted_one(case, tmp_path):
    # a state saved mid-run (through the checkpoint file format of io.runstate) and continued
    # gives the uninterrupted run's heave and series: the state between two steps is all the
    # solver and the body carry (the summation order after the re-sort is the only difference;
    # 1e-8 of the offset leaves room for it over a few hundred steps)
    from wecpipe.io import runstate
    ds = decay.setup(case, dim="axi", offset=0.06, hold=0.05, pto=fbody.PtoSpec(damping=20.0, friction=5.0))
    saved = []
    full = decay.run(ds, 0.3, checkpoint=saved.append, checkpoint_every=0.0)
    mid = next(st for st in saved if 0.1 < st["time"] < 0.25)
    path = tmp_path / ".run.checkpoint.h5"
    runstate.save(path, "k", mid)
    assert runstate.load(path, "other", ds.fs.particles.n) is None
    back = runstate.load(path, "k", ds.fs.particles.n)
    again = decay.run(ds, 0.3, resume=back)
    assert len(again.series["time"]) == len(full.series["time"])
    np.testing.assert_allclose(again.series["heave"], full.series["heave"], rtol=0, atol=1e-8 * 0.06)
    np.testing.assert_allclose(again.series["time"], full.series["time"], rtol=1e-9)
