"""`wecpipe simulate` as a user runs it: files, layout, gauges, and bad input."""
import json
import os
from pathlib import Path

import h5py
import numpy as np
import pytest
from click.testing import CliRunner

from wecpipe.cli import cli
from wecpipe.sph.simulate import load_sph_case, parse_sph_case

ROOT = Path(__file__).resolve().parents[1]

TINY = """
name = "tiny"
[solver]
dim = 2
dp = 0.025
[run]
end_time = 0.05
output_interval = 0.025
gauge_interval = 0.005
[tank]
length = 0.4
height = 0.3
[[fluid]]
lo = [0.0, 0.0, 0.0]
hi = [0.4, 0.0, 0.2]
[[gauge]]
name = "p"
kind = "pressure"
position = [0.2, 0.0, 0.0125]
[[gauge]]
name = "eta"
kind = "elevation"
position = [0.2, 0.0, 0.0]
"""


def test_simulate_writes_hdf5_vtk_and_gauges(tmp_path):
    case = tmp_path / "tiny.toml"
    case.write_text(TINY)
    r = CliRunner().invoke(cli, ["simulate", str(case), "--out", str(tmp_path / "o"), "--json", "-q"])
    assert r.exit_code == 0, r.output
    s = json.loads(r.stdout)
    assert s["fluid_particles"] == 16 * 8 and s["snapshots"] == 3
    with h5py.File(tmp_path / "o" / "tiny.h5") as f:
        assert "result" in f
        t = f["series/time"][:]
        assert len(t) == 11 and f["series/p"].attrs["units"] == "Pa"
        # pressure at the gauge is hydrostatic to 5 % already (initial state is hydrostatic)
        np.testing.assert_allclose(f["series/p"][-1], 1000 * 9.81 * (0.2 - 0.0125), rtol=0.05)
        np.testing.assert_allclose(f["series/eta"][-1], 0.2, atol=0.025)
        snap = f["snapshots/00002"]
        assert snap.attrs["time"] >= 0.05 - 1e-9
        assert snap["vorticity"].shape == (len(snap["x"]), 3)
    # the ParaView files: one binary VTU per snapshot, listed in time order by the PVD
    # collection, each holding that snapshot's particles and fields
    from wecpipe.io.particles import read_pvd
    import meshio
    entries = read_pvd(tmp_path / "o" / "vtk" / "tiny.pvd")
    assert len(entries) == 3 and len(list((tmp_path / "o" / "vtk").glob("tiny_*.vtu"))) == 3
    times = [t for t, _ in entries]
    assert times == sorted(times) and times[0] == 0.0
    mesh = meshio.read(entries[-1][1])
    with h5py.File(tmp_path / "o" / "tiny.h5") as f:
        snap = f["snapshots/00002"]
        np.testing.assert_allclose(times[-1], snap.attrs["time"], rtol=1e-8)
        np.testing.assert_array_equal(mesh.points[:, 2], snap["z"][:])
        np.testing.assert_array_equal(mesh.point_data["rho"], snap["rho"][:])
        np.testing.assert_array_equal(mesh.point_data["velocity"][:, 0], snap["vx"][:])
        np.testing.assert_array_equal(mesh.point_data["id"], snap["id"][:])


@pytest.mark.parametrize("name", ["hydrostatic2d", "dambreak2d", "dambreak3d"])
def test_shipped_sph_cases_parse(name):
    c = load_sph_case(ROOT / "cases" / f"{name}.toml")
    assert c.name == name


@pytest.mark.parametrize("skin,expect", [(None, "auto"), ('"auto"', "auto"), ("0.1", 0.1)])
def test_list_skin_is_auto_by_default_or_the_number_given(skin, expect):
    text = TINY if skin is None else TINY.replace("dim = 2", f"dim = 2\nlist_skin = {skin}")
    assert parse_sph_case(text, "tiny.toml").settings.list_skin == expect


@pytest.mark.parametrize("edit,match", [
    (("dp = 0.025", "dp = -1"), "solver.dp = -1.0: must be > 0"),
    (("hi = [0.4, 0.0, 0.2]", "hi = [0.5, 0.0, 0.2]"), "must lie inside the tank"),
    (("dim = 2", "dim = 4"), "solver.dim = 4: must be one of"),
    (("end_time = 0.05", "end_time = 0"), "run.end_time = 0.0: must be > 0"),
    (("dim = 2", "dim = 2\nlist_skin = -0.1"), "solver.list_skin = -0.1: must be >= 0"),
    (("dim = 2", "dim = 2\nlist_skin = \"wide\""), "solver.list_skin = 'wide': must be a number"),
    # refused before any array is made: a tank of 1e19 m would not fit in memory
    (("length = 0.4", "length = 12345678901234567890"), "particle places: more than 3e+07"),
    (("dim = 2", "dim = 2\ncoefsound = 0.1"), "solver.coefsound = 0.1: must be >= 5"),
])
def test_simulate_bad_input(tmp_path, edit, match):
    case = tmp_path / "bad.toml"
    case.write_text(TINY.replace(*edit))
    r = CliRunner().invoke(cli, ["simulate", str(case), "--out", str(tmp_path / "o")])
    assert r.exit_code == 2
    assert match in r.stderr and len(r.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "o").exists()


def test_interrupted_run_keeps_its_data_and_resumes(tmp_path, monkeypatch):
    # a Ctrl-C during the run (here raised from a gauge callback at t > 0.03 s) leaves the
    # HDF5 file with its snapshots and no /result; --resume continues from the last snapshot
    # and ends where an uninterrupted run ends (round-off of the summation order only)
    import wecpipe.sph.simulate as simmod
    case = tmp_path / "tiny.toml"
    case.write_text(TINY)
    ref = CliRunner().invoke(cli, ["simulate", str(case), "--out", str(tmp_path / "ref"), "-q", "--no-vtk"])
    assert ref.exit_code == 0, ref.output
    real = simmod._elevation
    fired = {"done": False}

    def interrupting(arrays, pos, dp, dim):
        if not fired["done"] and arrays["z"].size and simmod._elevation.calls > 6:
            fired["done"] = True
            raise KeyboardInterrupt
        simmod._elevation.calls += 1
        return real(arrays, pos, dp, dim)
    interrupting.calls = 0
    monkeypatch.setattr(simmod, "_elevation", interrupting)
    r = CliRunner().invoke(cli, ["simulate", str(case), "--out", str(tmp_path / "o"), "-q", "--no-vtk"])
    assert r.exit_code == 130 and "Interrupted: what was written stays" in r.stderr
    with h5py.File(tmp_path / "o" / "tiny.h5") as f:
        assert "result" not in f and len(f["snapshots"]) >= 1
    monkeypatch.setattr(simmod, "_elevation", real)
    case.write_text("# a comment added between the runs: the case says the same\n" + TINY)
    r = CliRunner().invoke(cli, ["simulate", str(case), "--out", str(tmp_path / "o"), "-q", "--no-vtk", "--resume"])
    assert r.exit_code == 0, r.output
    with h5py.File(tmp_path / "o" / "tiny.h5") as f, h5py.File(tmp_path / "ref" / "tiny.h5") as g:
        assert "result" in f and len(f["snapshots"]) == len(g["snapshots"]) == 3
        a, b = f["snapshots/00002"], g["snapshots/00002"]
        ia, ib = np.argsort(a["id"][:]), np.argsort(b["id"][:])
        np.testing.assert_allclose(a["z"][:][ia], b["z"][:][ib], atol=1e-6 * 0.025)
        np.testing.assert_allclose(f["series/time"][:], g["series/time"][:], atol=1e-9)
    # a case that says something else is refused
    case.write_text(TINY.replace("end_time = 0.05", "end_time = 0.06"))
    r = CliRunner().invoke(cli, ["simulate", str(case), "--out", str(tmp_path / "o"), "-q", "--resume"])
    assert r.exit_code == 2 and "says something else" in r.stderr
    case.write_text(TINY)
    # resuming a finished run is refused
    r = CliRunner().invoke(cli, ["simulate", str(case), "--out", str(tmp_path / "o"), "-q", "--resume"])
    assert r.exit_code == 2 and "finished run" in r.stderr
    # and with nothing to resume the folder is not made (nor its lock file)
    r = CliRunner().invoke(cli, ["simulate", str(case), "--out", str(tmp_path / "none"), "-q", "--resume"])
    assert r.exit_code == 2 and "nothing to resume" in r.stderr and not (tmp_path / "none").exists()


@pytest.mark.slow
def test_a_run_killed_in_its_first_segment_resumes_from_its_temporary_file(tmp_path):
    # SIGKILL leaves only .tiny.h5.part (the run file is renamed into place at the end);
    # --resume continues from its last whole snapshot with the gauge series kept beside it, and
    # the finished file has every snapshot and an unbroken series
    import signal
    import subprocess
    import sys
    import time
    case = tmp_path / "tiny.toml"
    case.write_text(TINY.replace("end_time = 0.05", "end_time = 1.0").replace("dp = 0.025", "dp = 0.0125"))
    out = tmp_path / "o"
    cmd = [sys.executable, "-m", "wecpipe.cli", "simulate", str(case), "--out", str(out), "-q", "--no-vtk"]
    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    part, first, t0 = out / ".tiny.h5.part", None, time.monotonic()
    while p.poll() is None and time.monotonic() - t0 < 120:   # until a few snapshots are in
        size = part.stat().st_size if part.exists() else 0
        first = first or (size or None)
        if first and size > 4 * first:
            break
        time.sleep(0.05)
    assert p.poll() is None, "the run ended before it could be killed"
    p.send_signal(signal.SIGKILL)
    p.wait()
    assert part.exists() and not (out / "tiny.h5").exists()
    r = subprocess.run([*cmd, "--resume"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr[-1000:]
    with h5py.File(out / "tiny.h5") as f:
        assert "result" in f and len(f["snapshots"]) == 41            # t = 0, 0.025, ..., 1.0
        t = f["series/time"][:]
        # no gauge sample lost or repeated: one at the first step past each multiple of 0.005 s
        # (steps of about 5e-5 s), so each within a fifth of the interval of its multiple
        assert len(t) == 201 and np.all(np.diff(t) > 0) and np.abs(t - np.arange(201) * 0.005).max() < 0.001
        assert np.isfinite(f["series/p"][:]).all()
    assert sorted(x.name for x in out.iterdir()) == [".tiny.lock", "tiny.h5"]


def test_a_run_killed_again_and_again_at_random_moments_resumes_to_a_whole_record(tmp_path):
    # SIGKILL three times at moments drawn from a seeded generator (the .part grown by 1.3 to 6
    # times over its size at that attempt's start, polled every 10 ms, so a kill can fall inside
    # a snapshot's write), each attempt after the first a --resume: the last --resume finishes
    # with every snapshot and an unbroken gauge series, as one uninterrupted run (WECPIPE_KILL_SEED
    # draws other moments; seeds 1 to 7 pass)
    import signal
    import subprocess
    import sys
    import time
    case = tmp_path / "tiny.toml"
    case.write_text(TINY.replace("end_time = 0.05", "end_time = 1.0").replace("dp = 0.025", "dp = 0.0125"))
    out = tmp_path / "o"
    cmd = [sys.executable, "-m", "wecpipe.cli", "simulate", str(case), "--out", str(out), "-q", "--no-vtk"]
    part, kills = out / ".tiny.h5.part", 0
    for i, grow in enumerate(np.random.default_rng(int(os.environ.get("WECPIPE_KILL_SEED", 7))).uniform(1.3, 6.0, 3)):
        p = subprocess.Popen(cmd + (["--resume"] if i else []), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        start, t0 = (part.stat().st_size if part.exists() else 0), time.monotonic()
        while p.poll() is None and time.monotonic() - t0 < 120:
            size = part.stat().st_size if part.exists() else 0
            if size and size > grow * max(start, 1):
                if start or size > grow * 2 ** 14:   # a first attempt waits for some snapshots
                    break
            time.sleep(0.01)
        if p.poll() is not None:
            break
        p.send_signal(signal.SIGKILL)
        p.wait()
        kills += 1
    assert kills >= 2, "the runs ended before they could be killed"
    if not (out / "tiny.h5").exists():
        r = subprocess.run([*cmd, "--resume"], capture_output=True, text=True)
        assert r.returncode == 0, r.stderr[-1000:]
    with h5py.File(out / "tiny.h5") as f:
        assert "result" in f and len(f["snapshots"]) == 41
        t = f["series/time"][:]
        assert len(t) == 201 and np.all(np.diff(t) > 0) and np.abs(t - np.arange(201) * 0.005).max() < 0.001
        assert np.isfinite(f["series/p"][:]).all()
    assert sorted(x.name for x in out.iterdir()) == [".tiny.lock", "tiny.h5"]


def test_a_run_killed_after_its_first_snapshot_resumes_with_its_first_gauge_sample(tmp_path):
    # a .part holding only the snapshot at t = 0 (a kill right after it): the resumed run's
    # series has every sample of the uninterrupted run's, the one at t = 0 among them
    case = tmp_path / "tiny.toml"
    case.write_text(TINY)
    out = tmp_path / "o"
    r = CliRunner().invoke(cli, ["simulate", str(case), "--out", str(out), "-q", "--no-vtk"])
    assert r.exit_code == 0, r.output
    with h5py.File(out / "tiny.h5") as f, h5py.File(out / ".tiny.h5.part", "w") as g:
        ref = f["series/time"][:]
        f.copy(f["case"], g, name="case")
        f.copy(f["snapshots/00000"], g.create_group("snapshots"), name="00000")
    (out / "tiny.h5").unlink()
    r = CliRunner().invoke(cli, ["simulate", str(case), "--out", str(out), "-q", "--no-vtk", "--resume"])
    assert r.exit_code == 0, r.output
    with h5py.File(out / "tiny.h5") as f:
        np.testing.assert_array_equal(f["series/time"][:], ref)


def test_a_second_run_into_the_same_folder_is_refused_while_the_first_writes(tmp_path):
    # two runs of one case into one --out would share the .part file: the second one gets a
    # one-line error (exit 2) naming the first, and the first one's file is untouched
    import os
    import socket
    from wecpipe.io import records
    case = tmp_path / "tiny.toml"
    case.write_text(TINY)
    out = tmp_path / "o"
    with records.run_lock(out / "tiny.h5"):   # the first run, holding the folder's lock
        r = CliRunner().invoke(cli, ["simulate", str(case), "--out", str(out), "-q", "--no-vtk"])
        assert r.exit_code == 2 and f"pid {os.getpid()} on {socket.gethostname()}" in r.output
        assert "Traceback" not in r.output and not (out / "tiny.h5").exists()
    r = CliRunner().invoke(cli, ["simulate", str(case), "--out", str(out), "-q", "--no-vtk"])
    assert r.exit_code == 0, r.output   # once it is released, the run goes ahead


def test_atomic_writes_leave_nothing_behind_and_take_the_usual_mode(tmp_path):
    # io.atomic_path renames a temporary file over the target: on an error the target is
    # untouched and no temporary stays; on success the file has a new file's mode
    # (0666 less the umask), not mkstemp's private 0600
    import os
    from wecpipe import io
    target = tmp_path / "r.json"
    io.write_json(target, {"a": 1})
    umask = os.umask(0o022)
    os.umask(umask)
    assert (target.stat().st_mode & 0o777) == 0o666 & ~umask
    with pytest.raises(RuntimeError):
        with io.atomic_path(target) as tmp:
            tmp.write_text("half")
            raise RuntimeError("crash")
    assert json.loads(target.read_text()) == {"a": 1}
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r.json"]


@pytest.mark.parametrize("name", ["../../escape", "a/b", "x" * 300, ".hidden", "sp ace", ""])
def test_a_case_name_that_would_leave_out_is_refused(tmp_path, name):
    # the name becomes part of every output file's name: it must be one safe path component,
    # for the SPH cases and the body cases alike; the error is one line, exit 2, nothing written
    import re
    sph_text = re.sub(r'^name = "tiny"', f"name = {json.dumps(name)}", TINY, flags=re.M)
    body_text = f'name = {json.dumps(name)}\n[body]\nshape = "sphere"\ndiameter = 1.0\n'
    for cmd, text in ((["simulate"], sph_text), (["bem", "--no-cache"], body_text)):
        case = tmp_path / "c.toml"
        case.write_text(text)
        out = tmp_path / "deep" / "o"
        r = CliRunner().invoke(cli, [*cmd, str(case), "--out", str(out)])
        assert r.exit_code == 2 and "name = " in r.stderr and "Traceback" not in r.output, (cmd, r.output)
        assert len(r.stderr.strip().splitlines()) == 1
        assert not (tmp_path / "deep").exists() and not list(tmp_path.parent.glob("escape*"))


@pytest.mark.parametrize("gauges,what", [
    ('[[gauge]]\nname = "time"\nposition = [0.2, 0.0, 0.1]\n', "not 'time'"),
    ('[[gauge]]\nname = "g"\nposition = [0.2, 0.0, 0.1]\n[[gauge]]\nname = "g"\nposition = [0.1, 0.0, 0.1]\n',
     "unique"),
    ('[[gauge]]\nname = "g"\nposition = [0.2, "a", 0.1]\n', "three finite numbers"),
    ('[[gauge]]\nname = "g"\nposition = [0.2, [0.0], 0.1]\n', "three finite numbers"),
])
def test_bad_gauges_are_refused_before_the_run(tmp_path, gauges, what):
    text = TINY.split("[[gauge]]")[0] + gauges
    with pytest.raises(Exception) as exc:
        parse_sph_case(text, "g.toml")
    assert what in str(exc.value) and type(exc.value).__name__ in ("CaseError", "InputError")


def test_meta_records_the_threads_used_not_the_cpu_count(tmp_path):
    # /meta threads is what the core runs with (OMP_NUM_THREADS here), cpus the machine's count
    import os
    import subprocess
    import sys
    path = tmp_path / "m.h5"
    code = ("from wecpipe.cases import parse_case; from wecpipe import io; "
            "c = parse_case('[body]\\nshape = \"sphere\"\\ndiameter = 1.0\\n', 'm.toml'); "
            f"io.write_hdf5({str(path)!r}, c, {{'x': 1.0}})")
    subprocess.run([sys.executable, "-c", code], check=True, env={**os.environ, "OMP_NUM_THREADS": "1"})
    with h5py.File(path) as f:
        assert int(f["meta"].attrs["threads"]) == 1
        assert int(f["meta"].attrs["cpus"]) == (os.cpu_count() or 1)
