"""The benchmarks' JSON bookkeeping (benchmarks/_common.py): rows written by runs side by side.

Benchmarks that take hours are run two at a time on a two-core machine (one thread each). Each
used to write back the rows it had read at its start, so the one that finished last dropped the
other's new rows; two ladder rows of issue 6 were lost that way. `update` rereads the JSON under
a file lock and merges there."""
import multiprocessing as mp
import sys
import time
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))
import _common  # noqa: E402


def _writer(here, i, hold_s):
    _common.HERE = here

    def build(old):
        time.sleep(hold_s)       # a writer that reads, then works, then writes: the race window
        return {"runs": _common.merge_rows(old.get("runs", []), [{"i": i, "value": 10 * i}], lambda r: r["i"])}
    _common.update("table", build)


@pytest.mark.skipif(sys.platform == "win32", reason="fcntl locks")
def test_update_keeps_every_side_by_side_writers_rows(tmp_path, monkeypatch):
    # Six processes each add one row while holding the document 50 ms between read and write;
    # without the lock most of them would read the same old rows and all but one row would be
    # lost. Every row must be there, once, with its own value: the check is exact.
    monkeypatch.setattr(_common, "HERE", tmp_path)
    _common.write("table", {"runs": [{"i": -1, "value": -10}]})    # a row from an earlier run, kept
    ctx = mp.get_context("fork")
    ps = [ctx.Process(target=_writer, args=(tmp_path, i, 0.05)) for i in range(6)]
    for p in ps:
        p.start()
    for p in ps:
        p.join(30)
        assert p.exitcode == 0
    rows = _common.read("table")["runs"]
    assert [(r["i"], r["value"]) for r in rows] == [(i, 10 * i) for i in range(-1, 6)]


def test_update_replaces_a_rerun_row_and_keeps_the_others(tmp_path, monkeypatch):
    monkeypatch.setattr(_common, "HERE", tmp_path)
    key = lambda r: r["i"]
    _common.update("t", lambda old: {"runs": _common.merge_rows(old.get("runs", []), [{"i": 1, "v": "a"}, {"i": 2, "v": "b"}], key)})
    doc = _common.update("t", lambda old: {"runs": _common.merge_rows(old["runs"], [{"i": 2, "v": "c"}], key)})
    assert doc["runs"] == [{"i": 1, "v": "a"}, {"i": 2, "v": "c"}]
    assert _common.read("t")["runs"] == doc["runs"] and "machine" in _common.read("t")


def test_a_corrupt_json_is_refused_not_overwritten(tmp_path, monkeypatch):
    # A table that exists but does not parse must stop the writer: read() used to return {} for
    # it, so update() wrote back only the new rows and every earlier row was gone. The file must
    # be left as it was.
    monkeypatch.setattr(_common, "HERE", tmp_path)
    bad = '{"runs": [{"i": 1}'
    (tmp_path / "t.json").write_text(bad)
    with pytest.raises(_common.CorruptJson, match="t.json"):
        _common.update("t", lambda old: {"runs": _common.merge_rows(old.get("runs", []), [{"i": 2}], lambda r: r["i"])})
    assert (tmp_path / "t.json").read_text() == bad
    assert _common.read("missing") == {}


def _ladder_row(case, d_over_dp, periods, cd, **kw):
    import ladder_axisymmetric as lad
    tank = lad.case_tank(case)
    row = {"case": case, "d_over_dp": d_over_dp, "dp": 0.5 / d_over_dp, "periods": periods, "status": "ok",
           "axi_momentum": "ring", "coefsound": 15.0, "body_refine": 2, "tank_wavelengths": tank[0],
           "damping_wavelengths": tank[1], "drag_coefficient": cd, "spread": {"drag_coefficient": 0.01}}
    row.update(kw)
    return row


def test_ladder_convergence_reads_the_longest_ladder_with_three_resolutions():
    # cylinder1's ladder is its six-period one (its three-period runs measured a start-up
    # transient); convergence() used to read only three-period rows, so the six-period D/dp = 28,
    # 50, 100 runs gave no estimate. Runs of different lengths must not be mixed: with only two
    # six-period resolutions the three-period ladder is read. The Cd values are built to converge
    # at order 2 in dp (1.2 + 20 dp^2 at D/dp 25, 50, 100 with D = 0.5 m), so the extrapolation
    # must return 1.2 to roundoff (1e-9) and the order 2 (1e-6).
    import ladder_axisymmetric as lad
    cd = lambda n: 1.2 + 20.0 * (0.5 / n) ** 2
    three = [_ladder_row("cylinder1", n, 3, 9.0 + n) for n in (28.0, 50.0, 60.0)]
    six = [_ladder_row("cylinder1", n, 6, cd(n)) for n in (25.0, 50.0)]
    other_tank = _ladder_row("cylinder1", 100.0, 6, 5.0, tank_wavelengths=1.0, damping_wavelengths=0.5)
    e = lad.convergence(three + six + [other_tank])["cylinder1"]
    assert e["periods"] == 3 and sorted(e["drag_coefficient"]) == [37.0, 59.0, 69.0]
    e = lad.convergence(three + six + [other_tank, _ladder_row("cylinder1", 100.0, 6, cd(100.0))])["cylinder1"]
    assert e["periods"] == 6 and e["d_over_dp"] == pytest.approx([100.0, 50.0, 25.0])
    assert e["order"] == pytest.approx(2.0, abs=1e-6) and e["extrapolated"] == pytest.approx(1.2, abs=1e-9)
    assert lad.convergence(six)["cylinder1"] is None and lad.ladder_rows(six, "cylinder1") == (None, {})


@pytest.mark.skipif(sys.platform == "win32", reason="POSIX signals")
@pytest.mark.parametrize("body, raised", [("kill -KILL $$", KeyboardInterrupt), ("exit 130", KeyboardInterrupt),
                                          ("echo 'Error: dp = 0: must be > 0' >&2; exit 2", _common.CliFailed)])
def test_cli_json_tells_a_stopped_command_from_a_failed_one(tmp_path, monkeypatch, body, raised):
    # A benchmark records a failed command as a row with its error, which marks the point done;
    # a command stopped by a signal (the machine's end, kill -9) or by Ctrl-C (exit 130, its
    # state in a checkpoint) has not failed and must leave no row: cli_json raises
    # KeyboardInterrupt for it. A stand-in interpreter (a shell script) plays the command.
    fake = tmp_path / "python"
    fake.write_text(f"#!/bin/sh\n{body}\n")
    fake.chmod(0o755)
    monkeypatch.setattr(_common.sys, "executable", str(fake))
    with pytest.raises(raised) as info:
        _common.cli_json(["forced-heave", "case.toml"], capture_stderr=True)
    if raised is _common.CliFailed:
        assert str(info.value) == "Error: dp = 0: must be > 0"
