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
