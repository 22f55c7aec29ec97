"""Property-based checks of both case loaders (hypothesis): a shipped case with one field
replaced by an arbitrary TOML value, an unknown key added, or a key taken out either loads or
gives the one-line CaseError, never another exception."""
import sys
import tomllib
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from wecpipe.cases import parse_case
from wecpipe.errors import InputError
from wecpipe.sph import simulate

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))
from _fuzz_inputs import toml_text  # noqa: E402  (the campaign's writer: one TOML writer for both)


# the values a user might type or a script might write: huge and tiny numbers, signs, strings,
# booleans, arrays (nested) and tables
scalars = st.one_of(st.integers(min_value=-10 ** 30, max_value=10 ** 30), st.sampled_from([10 ** 400, -10 ** 400]),
                    st.floats(allow_nan=True, allow_infinity=True), st.sampled_from([5e-324, 1e300, -0.0, 0.0]),
                    st.text(max_size=12), st.booleans())
values = st.recursive(scalars, lambda inner: st.one_of(st.lists(inner, max_size=3),
                                                       st.dictionaries(st.text("abc", min_size=1, max_size=3), inner,
                                                                       max_size=2)), max_leaves=6)


def mutations(doc):
    """A strategy of one-field mutations of the parsed case `doc` (a dict of tables)."""
    fields = [(t, k) for t, tab in doc.items() if isinstance(tab, dict) for k in tab] + \
             [(k, None) for k, v in doc.items() if not isinstance(v, dict)]
    tables = [t for t, tab in doc.items() if isinstance(tab, dict)]

    @st.composite
    def mutate(draw):
        new = {t: dict(tab) if isinstance(tab, dict) else tab for t, tab in doc.items()}
        how = draw(st.sampled_from(["replace", "replace", "replace", "drop", "add", "table"]))
        table, key = draw(st.sampled_from(fields))
        if how == "replace":
            if key is None:
                new[table] = draw(values)
            else:
                new[table][key] = draw(values)
        elif how == "drop":
            if key is None:
                del new[table]
            else:
                del new[table][key]
        elif how == "add":
            new[draw(st.sampled_from(tables))][draw(st.text("xyz_", min_size=1, max_size=5))] = draw(values)
        else:   # a whole table replaced by a value
            new[draw(st.sampled_from(tables))] = draw(values)
        return new
    return mutate()


def _one_line_error_or_ok(load, text):
    try:
        load(text)
    except InputError as exc:   # CaseError and the name checks: the CLI's exit 2
        msg = str(exc)
        assert msg and "\n" not in msg.strip(), msg
    # any other exception fails the test with its traceback


BODY = tomllib.loads((ROOT / "cases" / "cylinder2.toml").read_text())
SPH = tomllib.loads((ROOT / "cases" / "dambreak2d.toml").read_text())


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(doc=mutations(BODY))
def test_the_body_case_loader_gives_a_case_or_a_one_line_error(doc):
    _one_line_error_or_ok(lambda t: parse_case(t, "fuzz.toml"), toml_text(doc))


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(doc=mutations(SPH))
def test_the_sph_case_loader_gives_a_case_or_a_one_line_error(doc, tmp_path_factory):
    path = tmp_path_factory.mktemp("fuzz") / "fuzz.toml"

    def load(text):
        path.write_text(text)
        return simulate.load_sph_case(path)   # the checks; building the particles is the run's
    _one_line_error_or_ok(load, toml_text(doc))


def test_the_writer_round_trips_the_shipped_cases():
    # the mutations are only as good as the TOML they become
    assert tomllib.loads(toml_text(BODY)) == BODY and tomllib.loads(toml_text(SPH)) == SPH


def test_both_loaders_refuse_a_file_that_is_not_utf8_in_one_line(tmp_path):
    # TOML is UTF-8: a stray Latin-1 byte in a comment (or a truncated multi-byte character) is
    # the file's fault, so the CaseError names the file and the byte, whatever the locale
    from wecpipe.cases import load_case
    for src, load in (("cylinder2.toml", load_case), ("dambreak2d.toml", simulate.load_sph_case)):
        data = (ROOT / "cases" / src).read_bytes()
        path = tmp_path / src
        path.write_bytes(data[:40] + b"\n# caf\xe9 \xc3(\n" + data[40:])
        with pytest.raises(InputError, match=r"not UTF-8 text \(byte \d+"):
            load(path)
