"""The runs' progress display (wecpipe/io/progress.py): plain lines in a log, a bar on a
terminal, the ETA from the simulated rate since the run (or its resume) began."""
import pytest

from wecpipe.io import progress as prog


class _Sim:
    def __init__(self, t):
        self.time = t


def test_a_log_gets_a_first_line_and_then_one_every_log_every_seconds(capsys, monkeypatch):
    bar = prog.RunProgress(2.0, label="run1", tty=False)
    for t in (0.1, 0.2, 0.3):
        bar(_Sim(t), 500.0)
    bar.finish()
    lines = capsys.readouterr().err.strip().splitlines()
    assert lines == [lines[0]] and "run1: t = 0.1 / 2 s, 500 steps/s, ETA" in lines[0]
    monkeypatch.setattr(prog, "LOG_EVERY", 0.0)
    for t in (0.4, 0.5):
        bar(_Sim(t), 500.0)
    assert len(capsys.readouterr().err.strip().splitlines()) == 2


def test_the_eta_counts_the_simulated_rate_since_the_start(monkeypatch):
    # 10 s of wall time for 1 s simulated from a resume at t = 3 s: 6 s left take 60 s
    clock = [100.0]
    monkeypatch.setattr(prog._time, "perf_counter", lambda: clock[0])
    bar = prog.RunProgress(10.0, t_start=3.0, tty=False)
    clock[0] = 110.0
    assert bar.eta(4.0) == pytest.approx(60.0)


def test_a_terminal_gets_a_bar_that_stops_with_the_run(capsys):
    bar = prog.RunProgress(1.0, label="run2", tty=True)
    bar(_Sim(0.5), 100.0)
    assert bar.bar is not None
    bar(_Sim(1.2), 100.0)   # past the end: drawn at the end
    assert bar.bar.tasks[0].completed == 1.0
    bar.finish()
    assert bar.bar is None
    bar.finish()   # twice is harmless (finally blocks and error paths)
    assert "run2" in capsys.readouterr().err
