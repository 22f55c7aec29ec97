"""SPH core (SPEC section 5): kernel, neighbour search, diffusion sign, momentum,
hydrostatic tank, dam break against Martin & Moyce (1952)."""
import math

import numpy as np
import pytest
from scipy import integrate

from wecpipe import _core
from wecpipe import sph


@pytest.mark.parametrize("dim", [2, 3])
def test_kernel_normalisation_and_gradient(dim):
    h = 0.7
    r = np.linspace(0, 2 * h, 4001)
    w = _core.kernel_w(r, h, dim)
    shell = 2 * np.pi * r if dim == 2 else 4 * np.pi * r ** 2
    # integral of W over the plane/space is 1 (Simpson on 4001 points: 1e-9)
    np.testing.assert_allclose(integrate.simpson(w * shell, x=r), 1.0, rtol=1e-9)
    # the first moment vanishes by symmetry; check the gradient against the analytic dW/dr:
    # F(r) r = dW/dr; central differences of W at step 1e-6 h agree to 1e-6
    rr = np.linspace(0.05 * h, 1.95 * h, 50)
    eps = 1e-6 * h
    dw = (_core.kernel_w(rr + eps, h, dim) - _core.kernel_w(rr - eps, h, dim)) / (2 * eps)
    np.testing.assert_allclose(_core.kernel_f(rr, h, dim) * rr, dw, rtol=1e-6)
    assert _core.kernel_w(np.array([2 * h, 3 * h]), h, dim).max() == 0.0


def _random_sim(dim, periodic, n=600, seed=1):
    rng = np.random.default_rng(seed)
    dp = 0.05
    lo, hi = (0.0, 0.0, 0.0), (1.0, 1.0 if dim == 3 else 0.0, 1.0)
    pos = rng.uniform(0, 1, (n, 3))
    if dim == 2:
        pos[:, 1] = 0
    st = sph.SolverSettings(dim=dim, dp=dp, c0=10.0, lo=lo, hi=(1.0, 1.0, 1.0), periodic=periodic)
    ps = sph.ParticleSet(pos, np.zeros_like(pos), np.full(n, 1000.0), np.full(n, 1000 * dp ** dim),
                         np.zeros(n, np.int32), np.full(n, -1, np.int32), 0)
    return sph.make_simulation(st, ps)


@pytest.mark.parametrize("dim,periodic", [(2, (False, False, False)), (3, (False, False, False)),
                                          (2, (True, False, False)), (3, (True, True, False))])
def test_neighbour_search_equals_brute_force(dim, periodic):
    sim = _random_sim(dim, periodic)
    cell = sim.neighbour_counts(False)
    brute = sim.neighbour_counts(True)
    np.testing.assert_array_equal(cell, brute)
    assert cell.sum() > 0


def _dam_break(dim, dp, reuse_lists=True, boundary="dbc", list_skin="auto", half_pairs=True):
    """A small dam break (column 0.1 x 0.2 m, 3D 0.1 m wide) with DBC (or mDBC) walls."""
    a = 0.1
    hi = (6 * a, a if dim == 3 else 0.0, 3 * a)
    st = sph.SolverSettings(dim=dim, dp=dp, c0=20 * math.sqrt(9.81 * 2 * a), lo=(0, 0, 0), hi=hi,
                            reuse_lists=reuse_lists, boundary=boundary, list_skin=list_skin, half_pairs=half_pairs)
    lay = sph.wall_layers(dp, dim)
    fl = sph.lattice((0, 0, 0), (a, hi[1], 2 * a), dp, dim)
    wa = sph.box_walls((0, 0, 0), hi, dp, dim, lay)
    ghosts = sph.box_wall_ghosts(wa, (0, 0, 0), hi, dim) if boundary == "mdbc" else None
    ps = sph.assemble([(fl, 0, -1), (wa, 1, -1) + ((ghosts,) if ghosts is not None else ())], dp, dim, 1000.0,
                      9.81, st.eos_b, 2 * a)
    return sph.make_simulation(st, ps)


@pytest.mark.parametrize("dim", [2, 3])
def test_neighbour_search_after_steps_equals_brute_force(dim):
    # between steps the cell list is a stage old (particles moved since it was built): the
    # searches widen by the largest drift, so they still find exactly the pairs within 2h
    sim = _dam_break(dim, 0.01 if dim == 2 else 0.02)
    for _ in range(30):
        sim.step()
    np.testing.assert_array_equal(sim.neighbour_counts(False), sim.neighbour_counts(True))


@pytest.mark.parametrize("dim,boundary", [(2, "dbc"), (3, "dbc"), (2, "mdbc")])
def test_stored_neighbour_lists_give_the_state_of_fresh_searches(dim, boundary):
    # the lists gathered to 2h + skin serve the following stages and steps while no particle
    # drifted by half the skin (the skin pairs add exact zeros). Against sorting and searching
    # afresh at every stage, only the order of the sums differs (the cell order is kept while
    # the lists serve), so the states after 60 steps of a dam break agree to round-off: 1e-9
    # relative leaves room for its growth over the steps (the first differences are 1e-16)
    runs = []
    for reuse in (True, False):
        sim = _dam_break(dim, 0.005 if dim == 2 else 0.02, reuse_lists=reuse, boundary=boundary)
        for _ in range(60):
            sim.step()
        a = sim.arrays()
        o = np.argsort(a["id"])
        runs.append((sim.list_reuses, {k: a[k][o] for k in ("x", "z", "vx", "vz", "rho")}))
    # of the 120 stages most reuse the lists (117 or 118 when this was written), but not all:
    # the first searches, and the drift check must have called for a fresh search later
    assert 90 < runs[0][0] < 119 and runs[1][0] == 0
    for k, v in runs[0][1].items():
        np.testing.assert_allclose(v, runs[1][1][k], rtol=1e-9, atol=1e-9 * np.abs(runs[1][1][k]).max(),
                                   err_msg=k)


def test_the_auto_skin_widens_in_a_fast_flow_and_keeps_the_state():
    # list_skin = "auto" (the default) picks the skin at each gather from the drift rate the
    # last lists saw, between 0.05 and 0.3 h (Simulation::choose_skin). In the collapsing column
    # (2D, 1500 steps to t = 0.076 s, the front at about 1.4 m/s = 0.035 c0) it chose 0.185 h
    # when this was written: it must be well above the least (0.08 h) and below the cap. The
    # lists are then gathered afresh at most half as often as with the fixed 0.05 h (measured
    # 109 against 304 times), and the state stays that of fresh searches at every stage to
    # round-off (1e-9, as above: only the order of the sums differs).
    sims = {k: _dam_break(2, 0.005, **kw) for k, kw in
            (("auto", {}), ("fixed", {"list_skin": 0.05}), ("fresh", {"reuse_lists": False}))}
    for sim in sims.values():
        for _ in range(1500):
            sim.step()
    assert 0.08 < sims["auto"].list_skin_now < 0.3
    assert sims["fixed"].list_skin_now == pytest.approx(0.05)
    gathers = {k: 2 * s.steps - s.list_reuses for k, s in sims.items()}
    assert gathers["fresh"] == 3000 and 2 * gathers["auto"] <= gathers["fixed"]
    arr = {k: s.arrays() for k, s in sims.items()}
    for k in ("x", "z", "vx", "vz", "rho"):
        ref = arr["fresh"][k][np.argsort(arr["fresh"]["id"])]
        got = arr["auto"][k][np.argsort(arr["auto"]["id"])]
        np.testing.assert_allclose(got, ref, rtol=1e-9, atol=1e-9 * np.abs(ref).max(), err_msg=k)


def _lattice_box(dim, dp, n_side, periodic=(True, True, True)):
    pts = sph.lattice((0, 0, 0), (n_side * dp, n_side * dp, n_side * dp), dp, dim)
    n = len(pts)
    st = sph.SolverSettings(dim=dim, dp=dp, c0=10.0, gravity=0.0, lo=(0, 0, 0),
                            hi=(n_side * dp, n_side * dp, n_side * dp), periodic=periodic)
    return st, pts, n


def test_density_diffusion_sign():
    # a particle denser than its neighbours, everything at rest: only [SPH-5] acts and it
    # must lower that particle's density and raise its neighbours' (Molteni-Colagrossi)
    dp = 0.01
    st, pts, n = _lattice_box(2, dp, 12, periodic=(True, False, True))
    st.diffusion = "molteni"
    rho = np.full(n, 1000.0)
    centre = int(np.argmin(np.sum((pts - pts.mean(axis=0)) ** 2, axis=1)))
    rho[centre] = 1010.0
    ps = sph.ParticleSet(pts, np.zeros_like(pts), rho, np.full(n, 1000 * dp ** 2), np.zeros(n, np.int32),
                         np.full(n, -1, np.int32), 0)
    sim = sph.make_simulation(st, ps)
    sim.compute_rates()
    a = sim.arrays()
    drho = sim.last_density_rate()
    i = int(np.argmax(a["rho"]))
    assert drho[i] < 0
    near = (np.hypot(a["x"] - a["x"][i], a["z"] - a["z"][i]) < 1.5 * dp) & (np.arange(n) != i)
    assert np.all(drho[near] > 0)
    # the pair terms are antisymmetric: sum_a (m_a / rho_a) D_a = 0 to round-off (1e-10)
    vol = a["mass"] / a["rho"]
    assert abs(np.sum(vol * drho)) < 1e-10 * np.sum(np.abs(vol * drho))


def test_momentum_conservation_periodic_box():
    # fluid only, fully periodic, no gravity: total momentum is conserved to round-off
    dp = 0.02
    st, pts, n = _lattice_box(3, dp, 12)
    rng = np.random.default_rng(3)
    vel = rng.normal(0, 0.05, (n, 3))
    rho = 1000.0 + rng.normal(0, 1.0, n)
    ps = sph.ParticleSet(pts + rng.normal(0, 0.05 * dp, pts.shape), vel, rho, np.full(n, 1000 * dp ** 3),
                         np.zeros(n, np.int32), np.full(n, -1, np.int32), 0)
    sim = sph.make_simulation(st, ps)
    p0 = np.array(sim.fluid_momentum())
    scale = np.sum(1000 * dp ** 3 * np.abs(vel))
    for _ in range(50):
        sim.step()
    np.testing.assert_allclose(np.array(sim.fluid_momentum()) - p0, 0.0, atol=1e-12 * scale)


def hydrostatic_tank(dp=0.02, depth=0.5, width=1.0, t_end=1.0):
    dim = 2
    st = sph.SolverSettings(dim=dim, dp=dp, c0=20 * math.sqrt(9.81 * depth), lo=(0, 0, 0), hi=(width, 0, 1.5 * depth))
    lay = sph.wall_layers(dp, dim)
    fl = sph.lattice((0, 0, 0), (width, 0, depth), dp, dim)
    wa = sph.box_walls((0, 0, 0), (width, 0, 1.5 * depth), dp, dim, lay)
    ps = sph.assemble([(fl, 0, -1), (wa, 1, -1)], dp, dim, 1000.0, 9.81, st.eos_b, depth)
    sim = sph.make_simulation(st, ps)
    sph.run(sim, t_end)
    return sim


def test_hydrostatic_tank_2d():
    # after 1 s (about 9 sloshing periods of the start-up transient) the bottom pressure is
    # rho g (d - z_gauge) within 3 %, the water is at rest and no particle is inside a wall
    depth, dp = 0.5, 0.02
    sim = hydrostatic_tank(dp, depth)
    zg = 0.5 * dp
    xs = np.array([0.25, 0.5, 0.75])
    p = sim.probe_pressure(xs, np.zeros(3), np.full(3, zg))
    np.testing.assert_allclose(p, 1000 * 9.81 * (depth - zg), rtol=0.03)
    a = sim.arrays()
    f = a["kind"] == 0
    assert a["z"][f].min() > 0 and a["x"][f].min() > 0 and a["x"][f].max() < 1.0
    assert np.hypot(a["vx"][f], a["vz"][f]).max() < 0.01 * math.sqrt(9.81 * depth)


def test_the_first_step_obeys_the_cfl_rule_and_the_last_meets_the_end():
    # [SPH-7] from the first step on: water at rest has no velocity or viscosity, and the
    # pressure force (about g) limits at CFL sqrt(h / g), 80 times longer here, so the first
    # step is the acoustic CFL h / c0 (not h / c0 itself); no step crosses the end of a run
    sim = _dam_break(2, 0.01)
    h, c0 = sim.arrays()["h"][0], 20 * math.sqrt(9.81 * 0.2)
    sim.step()
    assert sim.dt_last == pytest.approx(0.2 * h / c0, rel=1e-12)
    dt0 = sim.dt_last
    t_end = sim.time + 2.5 * dt0
    sph.run(sim, t_end)
    # two more steps of about dt0 (the flow has barely started: 1 % allowed) and half a one
    assert sim.time == t_end and sim.steps == 4
    assert sim.dt_last == pytest.approx(0.5 * dt0, rel=0.02)


def test_the_run_loop_sizes_its_chunks_to_its_wall_time_without_changing_the_steps():
    # a chunk of steps runs in C++ without the GIL, so a Ctrl-C waits for it to end: a chunk of
    # 50 steps of half a million particles took 28 s. The next chunk aims at CHUNK_WALL (at most
    # doubling), and the chunks never change the step sequence: the states are identical
    from wecpipe.sph import runner
    assert runner._next_chunk(50, 25.0) == 1 and runner._next_chunk(50, 0.01) == 100
    assert runner._next_chunk(40, 2 * runner.CHUNK_WALL) == 20 and runner._next_chunk(10_000, 1e-4) == 10_000
    states = []
    for chunk in (1, 7, 50):
        sim = _dam_break(2, 0.01)
        sph.run(sim, 0.02, chunk_steps=chunk)
        states.append((sim.steps, sim.time, sim.arrays()["x"].tobytes(), sim.arrays()["vz"].tobytes()))
    assert states[0] == states[1] == states[2]


# Martin & Moyce (1952), n^2 = 2, a = 2.25 in (their figure 3, as tabulated with PySPH's
# examples): T = t sqrt(2 g / a), Z = front / a.
MARTIN_MOYCE = np.array([[1.997, 2.292], [2.547, 2.995], [3.345, 4.134]])
# Koshizuka & Oka (1996), the front of their MPS simulation of the same column (n^2 = 2,
# instantaneous release; digitised as in PySPH's examples), a numerical reference.
KO_MPS = np.array([[0.591, 1.205], [0.958, 1.512], [1.381, 1.931], [1.858, 2.480], [2.278, 3.004],
                   [2.451, 3.251]])


def dam_break_front(times, a=0.1, n_across=20):
    dim = 2
    dp = a / n_across
    st = sph.SolverSettings(dim=dim, dp=dp, c0=20 * math.sqrt(9.81 * 2 * a), lo=(0, 0, 0), hi=(6 * a, 0, 3 * a))
    lay = sph.wall_layers(dp, dim)
    fl = sph.lattice((0, 0, 0), (a, 0, 2 * a), dp, dim)
    wa = sph.box_walls((0, 0, 0), (6 * a, 0, 3 * a), dp, dim, lay)
    ps = sph.assemble([(fl, 0, -1), (wa, 1, -1)], dp, dim, 1000.0, 9.81, st.eos_b, 2 * a)
    sim = sph.make_simulation(st, ps)
    scale = math.sqrt(2 * 9.81 / a)
    out = {}
    for t_star in sorted(times):
        sph.run(sim, t_star / scale)
        arr = sim.arrays()
        f = arr["kind"] == 0
        out[t_star] = arr["x"][f].max() / a
    return out


def test_dam_break_front_martin_moyce_and_mps():
    front = dam_break_front(list(MARTIN_MOYCE[:, 0]) + list(KO_MPS[:, 0]))
    # Against the experiment, coarse (20 particles across the column): within 12 % for T >= 2
    # (measured 7-10 %). The experiment's gate takes a finite time to lift, so its front lags any
    # instantaneous-release model early on (13 % at T = 1.2); the benchmark runs finer.
    np.testing.assert_allclose([front[t] for t in MARTIN_MOYCE[:, 0]], MARTIN_MOYCE[:, 1], rtol=0.12)
    # Against another model of the same instantaneous release, raw, from T = 0.6 on: within 7 %.
    # Measured -5.6 to -1.4 % at this resolution, 2.6 % at 40 and 2.1 % at 80 particles across
    # (benchmarks/bench_dambreak2d.json); a front 7 % slow or fast at T = 0.6-2.5 means the
    # collapse itself (gravity, pressure, wall friction) has changed, not the release.
    np.testing.assert_allclose([front[t] for t in KO_MPS[:, 0]], KO_MPS[:, 1], rtol=0.07)


def test_instability_is_reported_with_particle_and_cause():
    dp = 0.02
    st, pts, n = _lattice_box(2, dp, 10, periodic=(True, False, True))

    def sim_with(rho):
        ps = sph.ParticleSet(pts, np.zeros_like(pts), rho, np.full(n, 1000 * dp ** 2), np.zeros(n, np.int32),
                             np.full(n, -1, np.int32), 0)
        return sph.make_simulation(st, ps)
    rho = np.full(n, 1000.0)
    rho[5] = np.nan
    with pytest.raises(RuntimeError, match=r"step 1 .*particle \d+: NaN or infinite state"):
        sim_with(rho).step()
    with pytest.raises(RuntimeError, match=r"particle \d+: density outside \[0.7, 1.3\] rho0"):
        sim_with(np.full(n, 1400.0)).step()


def _floor_gap(boundary, a=0.1, n=20, t_star=2.0):
    """Mean height (in dp) of the lowest fluid particle of each dp-wide column under the
    spreading dam-break flow; the physical value on the lattice is 0.5."""
    dim = 2
    dp = a / n
    st = sph.SolverSettings(dim=dim, dp=dp, c0=20 * math.sqrt(9.81 * 2 * a), lo=(0, 0, 0), hi=(6 * a, 0, 3 * a),
                            boundary=boundary)
    wa = sph.box_walls((0, 0, 0), (6 * a, 0, 3 * a), dp, dim, sph.wall_layers(dp, dim))
    ps = sph.assemble([(sph.lattice((0, 0, 0), (a, 0, 2 * a), dp, dim), 0, -1),
                       (wa, 1, -1, sph.box_wall_ghosts(wa, (0, 0, 0), (6 * a, 0, 3 * a), dim))],
                      dp, dim, 1000.0, 9.81, st.eos_b, 2 * a)
    sim = sph.make_simulation(st, ps)
    sph.run(sim, t_star / math.sqrt(2 * 9.81 / a))
    arr = sim.arrays()
    f = arr["kind"] == 0
    front = arr["x"][f].max()
    sel = f & (arr["x"] > 0.3 * a) & (arr["x"] < front - 2 * dp)
    cols = np.floor(arr["x"][sel] / dp).astype(int)
    lowest = {}
    for c, zz in zip(cols, arr["z"][sel]):
        lowest[c] = min(lowest.get(c, np.inf), zz)
    return np.mean(list(lowest.values())) / dp


def test_mdbc_leaves_smaller_gap_than_dbc():
    # SPEC section 5 / paper fig. 4: DBC holds the flowing water about 1.3 dp above the floor
    # (measured 1.2-1.4), mDBC about 0.6 dp, near the lattice's 0.5
    g_dbc = _floor_gap("dbc")
    g_mdbc = _floor_gap("mdbc")
    assert g_dbc > 1.0
    assert g_mdbc < 0.8
    assert g_mdbc < 0.6 * g_dbc


def test_single_precision_rates_agree_with_double_to_float_accuracy():
    # issue 3 precision study: on a 2D dam break after 100 steps the float evaluation of the
    # pair terms must differ from double (it is a real float path, not a copy of the numbers)
    # and agree to float accuracy amplified by the pressure's cancellation: B ((rho/rho0)^7 - 1)
    # loses about log10(7 / 0.007) = 3 digits of float's 7, so a relative error near 1e-4..1e-3
    # is expected; 1e-2 would mean a wrong term.
    from wecpipe.sph.simulate import build_particles, load_sph_case
    case = load_sph_case("cases/dambreak2d.toml")
    sim = sph.make_simulation(case.settings, build_particles(case))
    for _ in range(100):
        sim.step()
    d = sim.precision_study()
    f = np.asarray(d["kind"]) == sph.FLUID
    ad = np.asarray(d["acc_double"]).reshape(-1, 3)[f]
    af = np.asarray(d["acc_single"]).reshape(-1, 3)[f]
    scale = np.sqrt(np.mean(np.sum((ad - [0, 0, -9.81]) ** 2, axis=1)))
    err = np.sqrt(np.mean(np.sum((af - ad) ** 2, axis=1))) / scale
    assert 1e-7 < err < 1e-2, err
    dd, df = np.asarray(d["drho_double"])[f], np.asarray(d["drho_single"])[f]
    derr = np.sqrt(np.mean((df - dd) ** 2)) / np.sqrt(np.mean(dd ** 2))
    assert 1e-8 < derr < 1e-2, derr
    # the double pass is the solver's own: it matches compute_rates on the same state
    sim.compute_rates()
    np.testing.assert_allclose(np.asarray(sim.last_acceleration()).reshape(-1, 3)[f], ad, rtol=0, atol=1e-12)


_THREADS_SCRIPT = """
import sys, numpy as np
sys.path.insert(0, {tests!r})
from test_sph_core import _dam_break
out = {{}}
for dim, boundary, half in ((2, "mdbc", False), (3, "dbc", False), (2, "dbc", True)):
    sim = _dam_break(dim, 0.005 if dim == 2 else 0.02, boundary=boundary, half_pairs=half)
    for _ in range(40):
        sim.step()
    a = sim.arrays()
    o = np.argsort(a["id"])
    for k in ("x", "z", "vx", "vz", "rho"):
        out[f"{{dim}}{{boundary}}{{half}}{{k}}"] = a[k][o]
np.savez({path!r}, **out)
"""


def test_one_and_two_threads_give_the_same_state(tmp_path):
    # the parallel loops on one and on two threads (child processes, whatever the suite's own
    # OMP_NUM_THREADS): a race (two threads writing one particle's sums) would show as an error of
    # the size of the sums themselves. Each particle's sums run over its own neighbour list in the
    # same order whatever the thread count, so the states after 40 steps of a dam break (2D mDBC,
    # 3D DBC) agree to round-off: measured identical; 1e-9 relative as in
    # test_stored_neighbour_lists_give_the_state_of_fresh_searches. With each fluid pair once
    # (half_pairs, the third run) a particle's partners' ends come from the threads' sums, whose
    # split changes with the thread count: the same bound.
    import os
    import subprocess
    import sys
    states = []
    for threads in (1, 2):
        path = tmp_path / f"t{threads}.npz"
        script = _THREADS_SCRIPT.format(tests=os.path.dirname(__file__), path=str(path))
        env = dict(os.environ, OMP_NUM_THREADS=str(threads))
        subprocess.run([sys.executable, "-c", script], env=env, check=True, timeout=600)
        states.append(dict(np.load(path)))
    for k, v in states[0].items():
        np.testing.assert_allclose(states[1][k], v, rtol=1e-9, atol=1e-9 * np.abs(v).max(), err_msg=k)


def _half_and_gather_rates(make, steps):
    """Rates with each fluid pair once (half_pairs) and from each end, after `steps` steps from
    the same start (the two states differ by round-off only)."""
    out = []
    for half in (True, False):
        sim = make(half)
        for _ in range(steps):
            sim.step()
        sim.compute_rates()
        out.append((np.array(sim.last_acceleration()), np.array(sim.last_density_rate()), np.array(sim.arrays()["id"])))
    return out


def _forced_heave_sim(dim, d_over_dp, tank, half):
    import dataclasses
    from pathlib import Path

    from wecpipe import forced_heave as forced
    from wecpipe.cases import load_case
    case = load_case(Path(__file__).resolve().parents[1] / "cases" / "cylinder2.toml")
    case = dataclasses.replace(case, forced_heave=dataclasses.replace(case.forced_heave, tank_wavelengths=tank,
                                                                      damping_wavelengths=tank / 2))
    fs = forced.setup(case, d_over_dp=d_over_dp, dim=dim)
    sim = sph.make_simulation(dataclasses.replace(fs.settings, half_pairs=half), fs.particles)
    t, z, v = forced.motion_table(fs.omega, fs.amplitude, 10.0)
    zz = np.zeros_like(t)
    sim.set_motion(0, t, zz, zz, z, zz, zz, v, [0.0, 0.0, 0.0])
    return sim


def _periodic_box_sim(half):
    import dataclasses
    dp = 0.02
    st, pts, n = _lattice_box(3, dp, 10)
    rng = np.random.default_rng(5)
    ps = sph.ParticleSet(pts + rng.normal(0, 0.1 * dp, pts.shape), rng.normal(0, 0.05, (n, 3)),
                         1000.0 + rng.normal(0, 1.0, n), np.full(n, 1000 * dp ** 3), np.zeros(n, np.int32),
                         np.full(n, -1, np.int32), 0)
    return sph.make_simulation(dataclasses.replace(st, half_pairs=half), ps)


_HALF_CONFIGS = {
    "dambreak2d_dbc": (lambda half: _dam_break(2, 0.01, boundary="dbc", half_pairs=half), 30),
    "dambreak2d_mdbc": (lambda half: _dam_break(2, 0.01, boundary="mdbc", half_pairs=half), 30),
    "dambreak3d_dbc": (lambda half: _dam_break(3, 0.025, boundary="dbc", half_pairs=half), 20),
    "periodic3d": (_periodic_box_sim, 20),
    "axisymmetric": (lambda half: _forced_heave_sim("axi", 12, 0.5, half), 30),
    "quarter3d": (lambda half: _forced_heave_sim(3, 7, 0.3, half), 3),
}


@pytest.mark.parametrize("config", list(_HALF_CONFIGS))
def test_half_pairs_give_the_rates_of_the_gather_form(config):
    # Each fluid-fluid pair evaluated once for both ends (Params::half_pairs, the default): b's
    # end of [SPH-2]..[SPH-5] (and of [AX-1], [AX-2]: the ring weight r_a / r_b, the hoop vector,
    # the Fourtakas difference at -x) comes from the same evaluation as a's, and for a mirror
    # image b sees a's image with the mirrored components kept. Against every pair from each end
    # only the order of the sums may differ. The pressure terms are large against what they sum
    # to, so round-off shows at about 1e-11 of the largest rate after some steps (measured 3e-11
    # in the axisymmetric tank, 1e-12 in 2D, 8e-13 in the 3D quarter tank); 1e-9 leaves room and
    # still catches a wrong sign or a missing end, which would be of the size of the rates.
    # Configurations: DBC and mDBC walls, a periodic box (wrapped pairs), the axisymmetric forced
    # heave of cylinder2 (mirror images across the axis, a particle's own image) and the 3D
    # quarter tank (two mirror planes), after steps that move the particles off the lattice.
    make, steps = _HALF_CONFIGS[config]
    (acc_h, dr_h, id_h), (acc_g, dr_g, id_g) = _half_and_gather_rates(make, steps)
    np.testing.assert_array_equal(id_h, id_g)
    assert np.abs(dr_g).max() > 0
    assert np.abs(acc_h - acc_g).max() <= 1e-9 * np.abs(acc_g).max()
    assert np.abs(dr_h - dr_g).max() <= 1e-9 * np.abs(dr_g).max()
