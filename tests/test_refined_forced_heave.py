"""Forced heave on two resolution levels: `forced-heave --refine` and the case's [refinement]
(wecpipe/forced_heave/refined.py, docs/refinement.md)."""
import json

import numpy as np
from click.testing import CliRunner

from wecpipe import forced_heave as forced, sph
from wecpipe.cases import Refinement, parse_case
from wecpipe.cli import cli
from wecpipe.forced_heave import refined
from wecpipe.sph import refine

from test_forced_heave import SECTION, interrupted_and_resumed, section


def _case(**kw):
    text = SECTION.format(**{**dict(period=0.8, periods=2, analysis=1, tank=0.75, damp=0.35), **kw})
    return parse_case(text, "section2d.toml")


def test_two_level_setup_puts_the_body_and_its_fluid_on_the_fine_level():
    # the 2D section at D/dp = 10 at the body: the body is the fine set-up's (its volume and
    # particle count), the box reaches one diameter beyond the body's side (R + D = 0.3 m) and
    # stops above the floor by the guard band; fine fluid only in the box and its band, coarse
    # fluid everywhere, with masses and smoothing lengths of their own level
    case = _case()
    fs = refined.setup(case, Refinement(), dim=2, quarter=True, d_over_dp=10)
    one = forced.setup(case, dim=2, quarter=True, d_over_dp=10)
    r, ps = fs.refinement, fs.particles
    assert r["dp_fine"] == one.dp and r["dp_coarse"] == 2 * one.dp and fs.dp == one.dp
    assert fs.counts["body"] == one.counts["body"] and fs.body_volume == one.body_volume
    np.testing.assert_allclose(r["box_hi"][0], 0.1 + 0.2, rtol=1e-12)
    np.testing.assert_allclose(r["box_lo"][2], -0.3 + r["guard_band"], rtol=1e-12)
    fl = ps.kind == sph.FLUID
    fine, coarse = fl & (ps.level == refine.FINE), fl & (ps.level == refine.COARSE)
    assert r["particles"] == {"fine_fluid": int(fine.sum()), "coarse_fluid": int(coarse.sum())}
    assert fs.counts["fluid"] == int(fl.sum()) and fs.counts["total"] == ps.n
    box = refine.Refinement(tuple(r["box_lo"]), tuple(r["box_hi"]), r["dp_coarse"], 2)
    assert np.all(box.inside(ps.pos[fine], r["guard_band"] + 1e-9))
    assert np.all(ps.level[ps.kind == sph.MOVING] == refine.FINE) and np.all(ps.level[ps.kind == sph.WALL] == 0)
    np.testing.assert_allclose(ps.mass[fine], 1000.0 * r["dp_fine"] ** 2, rtol=1e-12)
    np.testing.assert_allclose(ps.mass[coarse], 1000.0 * r["dp_coarse"] ** 2, rtol=1e-12)
    np.testing.assert_allclose(ps.h[fine] * 2, ps.h[coarse][0], rtol=1e-12)


def test_a_two_level_run_resumes_from_its_checkpoint_to_round_off():
    # as tests/test_forced_heave.py's one-level resume: the state in id order is all the run
    # carries (each particle's level and smoothing length are the set-up's, the passive flags
    # are recomputed from the positions), so the resumed run follows the uninterrupted one to
    # the summation order. Measured: 1e-16 of the peak force at the resume, 1e-14 a third of a
    # period later and 3e-8 two periods on (1e-11 without the passive shifting, whose discrete
    # choices near the box's edges follow the round-off); 1e-6 is allowed, far below the
    # shift of one time step (~1e-3)
    case = _case()
    fs = refined.setup(case, Refinement(), dim=2, quarter=True, d_over_dp=10)
    full, saved, rest = interrupted_and_resumed(fs, 1, 15)   # over the ramp period
    assert 0 < saved[-1]["time"] < full.time[-1]
    assert rest.steps == full.steps
    np.testing.assert_allclose(rest.force, full.force, rtol=0, atol=1e-6 * np.max(np.abs(full.force)))


def test_refine_option_reports_both_levels_and_keeps_its_own_files(tmp_path):
    # --refine: the JSON row carries both spacings, the box and the fluid particles per level
    # (adding up to the run's fluid), the run's files are named by both D/dp, and a uniform
    # run into the same folder is another run (its own key and file); a case's [refinement]
    # turns the levels on and --no-refine off
    path = section(tmp_path, periods=2, analysis=1)
    out = tmp_path / "o"
    args = ["forced-heave", str(path), "--dim", "2", "--inviscid", "--json", "--out", str(out)]
    r = CliRunner().invoke(cli, args + ["--refine"])
    assert r.exit_code == 0, r.output
    row = json.loads(r.stdout)
    ref = row["refinement"]
    assert ref["d_over_dp_fine"] == 10 and ref["d_over_dp_coarse"] == 5
    assert ref["dp_fine"] == row["dp"] == 0.02 and ref["dp_coarse"] == 0.04
    assert ref["particles"]["coarse_fluid"] > 0 and ref["particles"]["fine_fluid"] > 0
    assert np.isfinite(row["added_mass"]) and row["radiation_damping"] > 0
    assert (out / "section2d_fh_2d_dodp10_q_coarse5_inviscid.h5").exists()
    assert "two levels: D/dp = 10" in r.stderr
    u = CliRunner().invoke(cli, args)
    assert u.exit_code == 0 and json.loads(u.stdout)["refinement"] is None and "not repeated" not in u.stderr
    assert (out / "section2d_fh_2d_dodp10_q_inviscid.h5").exists()
    path.write_text(path.read_text() + "\n[refinement]\nmargin = 1.0\n")
    again = CliRunner().invoke(cli, args)   # the case's table: the run above, read back
    assert again.exit_code == 0 and "not repeated" in again.stderr
    assert json.loads(again.stdout)["refinement"]["particles"] == ref["particles"]
    off = CliRunner().invoke(cli, args + ["--no-refine"])
    assert off.exit_code == 0 and json.loads(off.stdout)["refinement"] is None


def test_refinement_input_errors_are_one_line(tmp_path):
    # a bad [refinement] field, a box that the tank has no room for, and the levels with the
    # axisymmetric ring remeshing: exit 2, one line naming the field, nothing written
    cases = [("[refinement]\nmargin = -1\n", ["--dim", "2"], "refinement.margin = -1.0: must be > 0"),
             ("[refinement]\nvelocity = \"linear\"\n", ["--dim", "2"], "refinement.velocity"),
             ("[refinement]\nshift = 0.5\n", ["--dim", "2"], "refinement.shift = 0.5: must be <= 0.1"),
             ("[refinement]\noverlap = -1\n", ["--dim", "2"], "refinement.overlap = -1.0: must be >= 0"),
             ("[refinement]\noverlap = 1\n", ["--dim", "2"], "refinement.overlap = 1: the band leaves the body"),
             ("", ["--dim", "2", "--refine", "--d-over-dp", "10"], "leaves no room for a refinement box"),
             ("", ["--dim", "axi", "--refine", "--remesh"], "remesh with refinement")]
    for i, (extra, opts, match) in enumerate(cases):
        path = tmp_path / f"c{i}.toml"
        text = SECTION.format(period=0.8, periods=2, analysis=1, tank=0.3, damp=0.2) if "room" in match else \
            SECTION.format(period=0.8, periods=2, analysis=1, tank=0.75, damp=0.35)
        path.write_text(text + "\n" + extra)
        r = CliRunner().invoke(cli, ["forced-heave", str(path), "--inviscid", "--out", str(tmp_path / "never"), *opts])
        assert r.exit_code == 2, (match, r.output)
        assert match in r.stderr and len(r.stderr.strip().splitlines()) == 1 and "Traceback" not in r.output
        assert not (tmp_path / "never").exists()


def test_overlap_band_sets_the_inner_box_and_names_its_runs():
    # [refinement] overlap = 0.5 on the 2D quarter section in a 0.6 m deep tank (D/dp 10 at the
    # body): the coarse level is passive inside the box moved in by 0.5 coarse h at its side and
    # bottom, which lie in the water; the symmetry plane's side and the top above the surface
    # stay. The band's runs carry the inner box in their key; without a band the key is the one
    # of the levels alone (runs made before the band keep theirs).
    from wecpipe.forced_heave.store import _refinement_key
    case = parse_case(SECTION.format(period=0.8, periods=2, analysis=1, tank=0.75, damp=0.35)
                      .replace("depth = 0.3", "depth = 0.6"), "s.toml")
    fs = refined.setup(case, Refinement(overlap=0.5), dim=2, quarter=True, d_over_dp=10)
    r = fs.refinement
    h0 = sph.smoothing_length(r["dp_coarse"], 2)
    np.testing.assert_allclose(r["inner_hi"][0], r["box_hi"][0] - 0.5 * h0, rtol=1e-12)
    np.testing.assert_allclose(r["inner_lo"][2], r["box_lo"][2] + 0.5 * h0, rtol=1e-12)
    assert r["inner_lo"][0] == r["box_lo"][0] and r["inner_hi"][2] == r["box_hi"][2]
    assert fs.settings.refine_inner_box == (tuple(r["inner_lo"]), tuple(r["inner_hi"]))
    plain = refined.setup(case, Refinement(), dim=2, quarter=True, d_over_dp=10)
    assert set(_refinement_key(plain.refinement)) == {"dp_coarse", "box_lo", "box_hi", "shift", "velocity"}
    assert _refinement_key(r)["inner_hi"] == r["inner_hi"]
