"""Property-based checks of the forced-heave command's options (hypothesis): any value a user
might type for any of them gives the one-line error with exit status 2 and nothing written, or
a set-up that reaches the run (replaced here by a sentinel, so no SPH is run)."""
import os

from click.testing import CliRunner
from hypothesis import HealthCheck, given, settings, strategies as st

from wecpipe.cli import cli
from wecpipe.forced_heave import experiment

from test_forced_heave import SECTION


class _WouldRun(Exception):
    """The set-up was accepted and the run would start."""


TYPED = ["0", "-1", "1e-300", "1e300", "nan", "inf", "-inf", "", "x", "1,2", "1:2:3", "10" * 200, "0.5", "2",
         "0.02", "0.05", "3", "1e-9", "  ", "1e400"]
OPTIONS = {"--amplitude": TYPED, "--period": TYPED, "--dp": ["0", "-1", "1e-300", "nan", "inf", "x", "", "0.02",
                                                              "0.05", "0.03"],
           "--d-over-dp": ["0", "-3", "nan", "inf", "x", "", "10", "12", "1e-300", "1e400", "7"],
           "--alpha": TYPED, "--periods": TYPED, "--body-refine": TYPED, "--boundary": ["mdbc", "dbc", "x", ""],
           "--dim": ["2", "4", ""], "--checkpoint-every": TYPED,
           "--d-over-dp-sweep": ["10,12", "", "10,x", "0,10", "nan", "10,,12", "1e400"],
           "--amplitudes": ["0.01,0.02", "", "x", "-1", "0.5", "inf"],
           "--forcing-periods": ["0.8,1.0", "", "0", "nan", "x"], "--workers": ["0", "-1", "x", ""]}   # valid counts start Dask workers, beyond the sentinel
# the 3D and axisymmetric geometries are left out: a 3D set-up takes seconds, an axisymmetric
# one a BEM solve of the body (tens of seconds), and the option checks they pass through are
# the 2D section's
FLAGS = ["--inviscid", "--refine", "--no-refine", "--remesh", "-q", "--json"]


@settings(max_examples=int(os.environ.get("WECPIPE_FUZZ_EXAMPLES", 200)), deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(opts=st.dictionaries(st.sampled_from(sorted(OPTIONS)), st.none(), min_size=1, max_size=3).flatmap(
    lambda keys: st.fixed_dictionaries({k: st.sampled_from(OPTIONS[k]) for k in keys})),
       flags=st.lists(st.sampled_from(FLAGS), max_size=2, unique=True))
def test_forced_heave_options_give_a_run_or_a_one_line_error(opts, flags, tmp_path_factory, monkeypatch):
    tmp = tmp_path_factory.mktemp("opts")
    case = tmp / "section2d.toml"
    case.write_text(SECTION.format(period=0.8, periods=3, analysis=2, tank=0.75, damp=0.35))

    def sentinel(*a, **k):
        raise _WouldRun
    monkeypatch.setattr(experiment, "run", sentinel)
    args = ["forced-heave", str(case)] + [x for k, v in opts.items() for x in (k, v)] + flags
    if "--dim" not in opts:
        args += ["--dim", "2"]   # the 2D section (a 3D default tank would be large)
    args += ["--b33", "inviscid"]   # B33 from the inviscid run, not a BEM solve at each period tried
    out = tmp / "out"
    r = CliRunner().invoke(cli, args + ["--out", str(out)])
    if isinstance(r.exception, _WouldRun):
        return
    assert r.exit_code == 2, (args, r.exit_code, r.output, repr(r.exception))
    err = r.stderr.strip()
    assert len(err.splitlines()) == 1 and "Traceback" not in r.output, (args, r.output)
    assert not out.exists() or not any(out.iterdir()), (args, sorted(p.name for p in out.iterdir()))


def test_the_sentinel_is_reached_by_a_valid_command(tmp_path, monkeypatch):
    # the property above is not vacuous: valid options reach the run
    case = tmp_path / "section2d.toml"
    case.write_text(SECTION.format(period=0.8, periods=3, analysis=2, tank=0.75, damp=0.35))
    monkeypatch.setattr(experiment, "run", lambda *a, **k: (_ for _ in ()).throw(_WouldRun()))
    r = CliRunner().invoke(cli, ["forced-heave", str(case), "--dim", "2", "--inviscid", "--out", str(tmp_path / "o")])
    assert isinstance(r.exception, _WouldRun), r.output


def test_a_3d_tank_at_a_tiny_dp_is_refused_by_its_size_not_an_overflow():
    # the 3D set-up is left out of the property test (seconds each); its size check is what a
    # tiny --dp meets first, and (2 half / dp) ** 2 raised OverflowError at dp = 1e-300
    import pytest
    from wecpipe.casefields import CaseError
    from wecpipe.forced_heave import geometry
    for dim, quarter in ((3, False), (3, True), (2, False)):
        with pytest.raises(CaseError, match="would hold about inf particles"):
            geometry._check_size(quarter, 4.6, 1.0, 1e-300, dim)
