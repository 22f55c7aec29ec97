"""Property-based checks of the options of rao, power-sweep, timeseries, decay, waves and simulate
(hypothesis): any value a user might type gives a result (exit 0, valid JSON with --json), or the
one-line error with exit status 2 and nothing written. The frequency domain is solved for real
on the coarse cylinder's cached BEM; the time-domain and SPH runs are replaced by a sentinel, so
what is checked is every option's way to the run, not the run."""
import json
import os

from click.testing import CliRunner
from hypothesis import HealthCheck, given, settings, strategies as st

from wecpipe.cli import cli

from conftest import COARSE_CYLINDER
from test_floating import CASE as FLOAT_CASE

EXAMPLES = int(os.environ.get("WECPIPE_FUZZ_EXAMPLES", 60))
NUMBERS = ["0", "-1", "1e-300", "1e300", "nan", "inf", "-inf", "", "x", "1,2", "  ", "1e400", "10" * 200]
RANGES = ["0.8:2.5:5", "0:30:4", "2.5:0.8:5", "1:2:1", "1:2:0", "1:2:1e9", "x", "", "1:2", "1:2:3:4", "nan:2:3",
          "-1:2:3", "1:inf:3", "0.5:3:100001"]
CDS = ["0", "1.5", "-1", "nan", "table", "x", "", "missing.toml"]


class _WouldRun(Exception):
    """The options were accepted and a simulation would start."""


def _sentinel(*_a, **_k):
    raise _WouldRun


def _options(table):
    """A strategy for 1 to 3 options of `table` ({option: values}), each with one of its values."""
    return st.dictionaries(st.sampled_from(sorted(table)), st.none(), min_size=1, max_size=3).flatmap(
        lambda keys: st.fixed_dictionaries({k: st.sampled_from(table[k]) for k in keys}))


def _check(args, out):
    """Run the command: a sentinel (accepted), exit 0 (and JSON with --json), or the one-line error
    with exit 2 and nothing written into `out`."""
    r = CliRunner().invoke(cli, args)
    if isinstance(r.exception, _WouldRun):
        return "run"
    if r.exit_code == 0:
        if "--json" in args:
            json.loads(r.stdout.strip().splitlines()[-1])
        return "ok"
    assert r.exit_code == 2, (args, r.exit_code, r.output[-2000:], repr(r.exception))
    err = r.stderr.strip()
    assert len(err.splitlines()) == 1 and "Traceback" not in r.output, (args, r.output[-2000:])
    assert not out.exists() or not any(out.iterdir()), (args, sorted(p.name for p in out.iterdir()))
    return "error"


def _no_td(monkeypatch):
    from wecpipe.models import timedomain
    monkeypatch.setattr(timedomain, "simulate", _sentinel)


MODEL_COMMANDS = {
    "rao": {"--height": NUMBERS, "--cd": CDS, "--periods": RANGES, "--b-pto": NUMBERS,
            "--method": ["fd", "td", "fd,td", "x", "", "fd,fd"]},
    "power-sweep": {"--height": NUMBERS, "--period": NUMBERS + ["1.2"], "--pto": ["linear", "coulomb", "x"],
                    "--cd": CDS, "--range": RANGES, "--method": ["fd", "td", "x"]},
    "timeseries": {"--height": NUMBERS, "--period": NUMBERS + ["1.2"], "--pto": ["linear", "coulomb", "x"],
                   "--b-pto": NUMBERS + ["8"], "--cd": CDS, "--periods": ["0", "7", "8", "30", "-1", "x", "1e9",
                                                                          "100000000"]},
}


@settings(max_examples=EXAMPLES, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(command=st.sampled_from(sorted(MODEL_COMMANDS)), data=st.data(), as_json=st.booleans())
def test_model_command_options_give_a_result_or_a_one_line_error(command, data, as_json, cyl_coeffs,
                                                                  tmp_path_factory, monkeypatch):
    opts = data.draw(_options(MODEL_COMMANDS[command]))
    tmp = tmp_path_factory.mktemp("m")
    case = tmp / "coarse_cylinder.toml"
    case.write_text(COARSE_CYLINDER)
    _no_td(monkeypatch)
    out = tmp / "out"
    args = [command, str(case)] + [x for k, v in opts.items() for x in (k, v)] + (["--json"] if as_json else [])
    _check(args + ["--out", str(out)], out)


SPH_COMMANDS = {
    "decay": {"--dim": ["2", "3", "axi", "4"], "--offset": NUMBERS + ["0.05", "-0.05"],
              "--offsets": ["0.03,0.06", "", "x", "0", "0.03,nan", "0.03,0.2", "1e400"],
              "--dp": NUMBERS + ["0.03"], "--d-over-dp": NUMBERS + ["10"], "--periods": ["0", "1", "6", "201", "x"],
              "--b-pto": NUMBERS, "--coulomb": NUMBERS, "--spring": NUMBERS, "--mass": NUMBERS + ["20"],
              "--hold": NUMBERS + ["0.1"], "--checkpoint-every": NUMBERS + ["60"], "--workers": ["0", "x", ""]},
    "waves": {"--height": NUMBERS + ["0.02"], "--period": NUMBERS + ["0.53"], "--dp": NUMBERS + ["0.01"],
              "--h-over-dp": NUMBERS + ["2"], "--periods": ["0", "1", "7", "-3", "x", "100000"],
              "--checkpoint-every": NUMBERS, "--b-pto": NUMBERS, "--coulomb": NUMBERS, "--mass": NUMBERS},
}


def _no_sph(monkeypatch):
    from wecpipe.floating import decay
    from wecpipe.waves import flume
    monkeypatch.setattr(decay, "run", _sentinel)
    monkeypatch.setattr(flume, "run", _sentinel)


@settings(max_examples=EXAMPLES, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(command=st.sampled_from(sorted(SPH_COMMANDS)), data=st.data())
def test_sph_command_options_reach_the_run_or_give_a_one_line_error(command, data, tmp_path_factory, monkeypatch):
    from test_waves import FLUME
    opts = data.draw(_options(SPH_COMMANDS[command]))
    flags = data.draw(st.lists(st.sampled_from(["--json", "-q", "--no-bem" if command == "decay" else "--body"]),
                               max_size=2, unique=True))
    tmp = tmp_path_factory.mktemp("s")
    case = tmp / "case.toml"
    case.write_text(FLOAT_CASE if command == "decay" else FLUME)
    if command == "decay" and "--dim" not in opts:
        opts["--dim"] = "2"   # the 2D section: a set-up in well under a second
    _no_sph(monkeypatch)
    out = tmp / "out"
    args = [command, str(case)] + [x for k, v in opts.items() for x in (k, v)] + flags
    _check(args + ["--out", str(out)], out)


def test_the_sentinels_are_reached_by_valid_commands(cyl_coeffs, tmp_path, monkeypatch):
    # the properties above are not vacuous: valid options reach the time-domain and SPH runs
    from test_waves import FLUME
    case = tmp_path / "c.toml"
    case.write_text(COARSE_CYLINDER)
    _no_td(monkeypatch)
    _no_sph(monkeypatch)
    assert _check(["power-sweep", str(case), "--method", "td", "--range", "0:30:4"], tmp_path / "o") == "run"
    assert _check(["rao", str(case), "--json"], tmp_path / "o") == "ok"
    (tmp_path / "f.toml").write_text(FLOAT_CASE)
    assert _check(["decay", str(tmp_path / "f.toml"), "--dim", "2", "--no-bem"], tmp_path / "o") == "run"
    (tmp_path / "w.toml").write_text(FLUME)
    assert _check(["waves", str(tmp_path / "w.toml"), "--h-over-dp", "2"], tmp_path / "o") == "run"
