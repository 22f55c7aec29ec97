"""Splitting and merging of fluid rings in the axisymmetric mode (wecpipe.sph.remesh, SPEC section 5b)."""
import dataclasses
import json
import math

import numpy as np
import pytest
from click.testing import CliRunner

from wecpipe import forced_heave as forced, sph
from wecpipe.sph import remesh
from wecpipe.forced_heave import store
from wecpipe.cases import CaseError, load_case, parse_case
from wecpipe.cli import cli

DP = 0.01
RHO0 = 1000.0


def rings(pts, area, rho=RHO0):
    """Ring masses that give the points the areas V/dp^2 `area` at density rho."""
    return area * 2 * math.pi * pts[:, 0] * rho * DP * DP


def test_split_and_merge_conserve_mass_and_vertical_momentum_and_restore_the_areas():
    # a block of rings that drifted in (area 2.5 at spacing 1.58 dp) and one that drifted out
    # (area 0.45 at spacing 0.67 dp), with a wall row below: after at most three passes every
    # fluid ring's area is inside [0.6, 1.7] (split_above 1.7 halves 2.5 to 1.25; merge_below
    # 0.6 pairs 0.45 + 0.45 or 0.45 + 0.9). Mass is conserved exactly (sums of the same terms:
    # 1e-13) and vertical momentum to round-off (1e-12); the wall rows come back first, untouched.
    s_big, s_small = math.sqrt(2.5) * DP, math.sqrt(0.45) * DP
    big = np.array([(0.5 * s_big + i * s_big, 0.0, -0.05 - j * s_big) for i in range(6) for j in range(5)])
    small = np.array([(0.2 + i * s_small, 0.0, -0.05 - j * s_small) for i in range(9) for j in range(8)])
    wall = np.array([(0.005 + i * DP, 0.0, -0.2) for i in range(40)])
    pos = np.concatenate([big, wall, small])
    kind = np.concatenate([np.zeros(len(big), int), np.ones(len(wall), int), np.zeros(len(small), int)])
    rng = np.random.default_rng(3)
    rho = RHO0 * (1 + 0.002 * rng.standard_normal(len(pos)))
    mass = np.concatenate([rings(big, 2.5, rho[:len(big)]), np.full(len(wall), 7.0),
                           rings(small, 0.45, rho[len(big) + len(wall):])])
    vel = rng.standard_normal((len(pos), 3))
    p, v, r, m, k = pos, vel, rho, mass, kind
    for _ in range(3):
        res = remesh.split_merge(p, v, r, m, k, DP)
        p, v, r, m, k = res.pos, res.vel, res.rho, res.mass, res.kind
    np.testing.assert_allclose(m.sum(), mass.sum(), rtol=1e-13)
    np.testing.assert_allclose(np.sum(m * v[:, 2]), np.sum(mass * vel[:, 2]), rtol=0, atol=1e-12 * np.sum(mass))
    fl = k == 0
    a = remesh.areas(p[fl], r[fl], m[fl], DP)
    assert a.min() >= 0.6 and a.max() <= 1.7, (a.min(), a.max())
    assert np.array_equal(p[~fl], wall) and np.array_equal(m[~fl], np.full(len(wall), 7.0))
    # the first pass split all 30 large rings
    first = remesh.split_merge(pos, vel, rho, mass, kind, DP)
    assert first.split == len(big) and first.merged > 0


def test_a_split_keeps_its_daughters_clear_of_a_wall():
    # a large ring 0.6 dp above a wall: split along z, one daughter would be 0.6 - 0.4 = 0.2 dp from
    # it; the split goes along r instead (both daughters 0.6 dp above the wall, above the 0.5 dp
    # clearance), conserving the ring's mass; with a second wall 0.6 dp to its side as well it is
    # not split at all
    ring = np.array([[0.1, 0.0, 0.0]])
    wall_below = np.array([[0.1 + i * 0.5 * DP, 0.0, -0.6 * DP] for i in range(-6, 7)])
    for walls, splits in ((wall_below, True),
                          (np.concatenate([wall_below, [[0.1 + 0.6 * DP, 0.0, z * DP] for z in (-0.5, 0, 0.5)]]), False)):
        pos = np.concatenate([ring, walls])
        kind = np.concatenate([[0], np.ones(len(walls), int)])
        mass = np.concatenate([rings(ring, 2.6), np.ones(len(walls))])
        res = remesh.split_merge(pos, np.zeros_like(pos), np.full(len(pos), RHO0), mass, kind, DP)
        d = res.pos[res.kind == 0]
        assert res.split == int(splits) and len(d) == 1 + int(splits)
        gap = np.min(np.linalg.norm(d[:, None, [0, 2]] - walls[None, :, [0, 2]], axis=2))
        assert gap >= 0.5 * DP - 1e-15
        np.testing.assert_allclose(res.mass[res.kind == 0].sum(), mass[0], rtol=1e-14)


def test_remeshed_forced_heave_keeps_the_areas_in_the_band_and_resumes(tmp_path):
    # cylinder2, axisymmetric, D/dp = 10, three periods. Without splitting and merging, the rings
    # under the body mix radially and the areas leave [0.5, 2]: measured 5 rings outside at
    # t = 2.4 s and 18 at 3.0 s (area 0.19-1.29), 102 of 2595 by 7.2 s (0.07-4.53). With it,
    # sampled at each pass's eve (the worst moment), at most 5 were outside over six periods (one
    # sample): 3 are allowed here. The tank is cut to 0.4 wavelengths with a 0.2 damping band
    # (1750 particles, half the time; the rings that leave the band are those under the body):
    # there, with remeshing, at most 2 outside over the three periods; without, 9 at 2.1 s and
    # 23 at 3.3 s (measured). The fluid mass is conserved (1e-12: sums of the same ring
    # masses in another order). A run resumed from a checkpoint taken after the particle count
    # changed follows the uninterrupted one within 1e-4 of the peak force: measured 2.2e-5 over the
    # last 0.7 s. The resumed run differs from the other by round-off only (the summation order
    # after the re-sort), but the axisymmetric flow amplifies it (3e-7 without remeshing here, the
    # 2D section of test_forced_heave.py 1.5e-11), and a pass's discrete choices (which pair merges)
    # can follow it; a physical change is far larger (one time step shifts the force by ~1e-3).
    case = load_case("cases/cylinder2.toml")
    case = dataclasses.replace(case, forced_heave=dataclasses.replace(case.forced_heave, tank_wavelengths=0.4,
                                                                      damping_wavelengths=0.2))
    fs = forced.setup(case, dim="axi", d_over_dp=10, remesh=True)
    seen, kept = [], {}

    def probe(s):
        seen.append((s.time, *s.area_monitor()))

    def checkpoint(state):
        if "state" not in kept and state["time"] >= 2.5:
            kept["state"] = state
    full = forced.run(fs, 3, every=0.3, callback=probe, checkpoint=checkpoint, checkpoint_every=0.0)
    assert full.split > 0 and full.merged > 0
    assert max(int(s[3]) for s in seen) <= 3, seen
    fl0 = fs.particles.kind == sph.FLUID
    fl = full.snapshot["kind"] == sph.FLUID
    np.testing.assert_allclose(np.sum(full.snapshot["mass"][fl]), np.sum(fs.particles.mass[fl0]), rtol=1e-12)
    st = kept["state"]
    assert len(st["x"]) != fs.particles.n   # the particle count had changed by then
    # through the command's checkpoint file, which carries the ring masses and the next pass's time
    path = tmp_path / ".c.checkpoint.h5"
    store.save_checkpoint(path, "key", st)
    back = store.load_checkpoint(path, "key", None)
    assert back["next_remesh"] == st["next_remesh"] and np.array_equal(back["mass"], st["mass"])
    rest = forced.run(fs, 3, snapshot=False, resume=back)
    assert rest.steps == full.steps and (rest.split, rest.merged) == (full.split, full.merged)
    np.testing.assert_allclose(rest.force, full.force, rtol=0, atol=1e-4 * np.max(np.abs(full.force)))


def test_remesh_is_refused_outside_the_axisymmetric_mode(tmp_path):
    case = load_case("cases/cylinder2.toml")
    assert case.forced_heave.axi_remesh is False   # off unless asked for
    bad = case.text.replace("[forced_heave]", "[forced_heave]\naxi_remesh = 1")
    with pytest.raises(CaseError, match="axi_remesh.*true or false"):
        parse_case(bad, "bad.toml")
    on = parse_case(case.text.replace("[forced_heave]", "[forced_heave]\naxi_remesh = true"), "on.toml")
    assert forced.setup(on, dim="axi", d_over_dp=10).remesh and not forced.setup(on, dim=3, d_over_dp=10).remesh
    assert on.hash != case.hash
    with pytest.raises(CaseError, match="axisymmetric mode"):
        forced.setup(case, dim=2, d_over_dp=10, remesh=True)
    r = CliRunner().invoke(cli, ["forced-heave", "cases/cylinder2.toml", "--dim", "2", "--remesh",
                                 "--out", str(tmp_path / "never")])
    assert r.exit_code == 2 and "--remesh" in r.stderr and len(r.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "never").exists()


def test_a_repeated_command_reads_back_the_area_range_and_ring_counts(tmp_path, cyl_case, cyl_nc):
    # the second call finds the finished run in OUT and reports what the first measured: the
    # area range (a dataset of /result, which the read-back once missed, reporting (1, 1) and
    # rewriting the file with it) and the splitting and merging counts
    case = tmp_path / "c.toml"
    # cylinder2's body in deep water, with a coarse BEM (seconds), in the cut tank of the test
    # above (0.4 wavelengths, a 0.2 band: the subject is the read-back, not the tank)
    case.write_text(cyl_case.text + "[forced_heave]\ntank_wavelengths = 0.4\ndamping_wavelengths = 0.2\n")
    args = ["forced-heave", str(case), "--axisymmetric", "--remesh", "--d-over-dp", "7", "--periods", "2",
            "--json", "--out", str(tmp_path / "o"), "--bem-file", str(cyl_nc)]
    first = CliRunner().invoke(cli, args)
    assert first.exit_code == 0, first.output
    again = CliRunner().invoke(cli, args)
    assert again.exit_code == 0 and "not repeated" in again.stderr
    a, b = json.loads(first.stdout), json.loads(again.stdout)
    assert a["particle_area_range"] != [1.0, 1.0]   # the relaxation alone moves the areas
    assert a["rings_split"] + a["rings_merged"] > 0    # counts worth reading back
    for k in ("particle_area_range", "rings_split", "rings_merged", "particles_end", "drag_coefficient"):
        assert b[k] == a[k], k
