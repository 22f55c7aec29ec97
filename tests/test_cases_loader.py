"""Case files: defaults, shipped cases, and every error path names file, key, value, rule."""
import math
from pathlib import Path

import pytest

from wecpipe.casefields import parse_range
from wecpipe.cases import CaseError, load_case, parse_case

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.parametrize("name", ["sphere", "cylinder1", "cylinder2", "cylinder2_axi"])
def test_shipped_cases_load(name):
    c = load_case(ROOT / "cases" / f"{name}.toml")
    assert c.name == name
    # free floating: mass = displaced mass (SPEC section 1)
    assert math.isclose(c.body.mass, c.water.density * c.body.volume, rel_tol=1e-12)


def test_the_one_command_cd_case_is_cylinder2_with_the_same_dissipation():
    # cases/cylinder2_axi.toml runs cylinder2's axisymmetric forced heave at half the sound speed
    # with alpha, delta and the near-axis floor scaled so that every h c0 term is that of
    # coefsound 15, the sound speed of cylinder2's ladder (docs/axisymmetric.md). So it must
    # be cylinder2 in everything but [forced_heave], and alpha c0 must be cylinder2's (to round-off).
    from dataclasses import asdict
    fast, ref = load_case(ROOT / "cases" / "cylinder2_axi.toml"), load_case(ROOT / "cases" / "cylinder2.toml")
    for part in ("body", "water", "bem", "waves", "pto", "time_domain"):
        assert asdict(getattr(fast, part)) == asdict(getattr(ref, part)), part
    f, r = fast.forced_heave, ref.forced_heave
    assert (f.amplitude, f.period, f.body_refine, f.axi_momentum) == (r.amplitude, r.period, r.body_refine, r.axi_momentum)
    assert f.dim == "axi" and f.d_over_dp >= 50 and f.coefsound < r.coefsound
    assert math.isclose(f.alpha * f.dissipation_scale * f.coefsound, r.alpha * r.coefsound, rel_tol=1e-12)
    assert math.isclose(f.axi_axis_alpha * f.dissipation_scale * f.coefsound, r.axi_axis_alpha * r.coefsound, rel_tol=1e-12)


def test_minimal_case_defaults():
    c = parse_case('[body]\nshape = "cylinder"\ndiameter = 0.5\ndraft = 0.11\n', "m.toml")
    assert math.isinf(c.water.depth) and c.water.density == 1000.0 and c.water.gravity == 9.81
    assert math.isclose(c.hydrostatic_stiffness, 1000 * 9.81 * math.pi * 0.25 ** 2 / 4 * 4, rel_tol=1e-12)
    assert c.body.drag_coefficient == 0.0


@pytest.mark.parametrize("text,match", [
    ('[body]\nshape = "cylinder"\ndiameter = -0.3\ndraft = 0.28\n', r"x.toml: body.diameter = -0.3: must be >= 0.001 \[m\]"),
    ('[body]\nshape = "cone"\ndiameter = 0.3\n', r'body.shape = .cone.: must be one of "cylinder", "sphere"'),
    ('[body]\nshape = "cylinder"\ndiameter = 0.3\n', r"body.draft is missing"),
    ('[body]\nshape = "cylinder"\ndiameter = "big"\ndraft = 0.2\n', r"body.diameter = 'big': must be a number"),
    ('[body]\nshape = "cylinder"\ndiameter = 0.3\ndraft = 0.2\ncolour = 1\n', r"body.colour = 1: unknown key"),
    ('[body]\nshape = "cylinder"\ndiameter = 0.3\ndraft = 2.0\n[water]\ndepth = 1.0\n', r"body.draft = 2.0: must be < water.depth"),
    ('[body]\nshape = "sphere"\ndiameter = 2.0\ndraft = 0.5\n', r"body.draft = 0.5: a sphere"),
    ('[body]\nshape = "cylinder"\ndiameter = 0.3\ndraft = 0.2\n[water]\ndepth = "shallow"\n', r"water.depth = 'shallow': must be a number or \"inf\""),
    ('[body]\nshape = "cylinder"\ndiameter = 0.3\ndraft = 0.2\n[forced_heave]\namplitude = 0.3\n', r"forced_heave.amplitude = 0.3: must be < body.draft"),
    ('[body]\nshape = "cylinder"\ndiameter = 0.3\ndraft = 0.2\n[bem]\nn_omega = 1.5\n', r"bem.n_omega = 1.5: must be an integer"),
    ('[body]\nshape = "cylinder"\ndiameter = 0.3\ndraft = 0.2\n[forced_heave]\ndim = "4d"\n',
     r'forced_heave.dim = .4d.: must be one of "3", "2", "axi"'),
    ('[body]\nshape = "cylinder"\ndiameter = 0.3\ndraft = 0.2\n[waves]\nsph_coefh = 0.8\n', r"waves.sph_coefh = 0.8: must be >= 1"),
    ('[body]\nshape = "cylinder"\ndiameter = 0.3\ndraft = 0.2\n[waves]\nsph_alpha = -0.01\n', r"waves.sph_alpha = -0.01: must be >= 0"),
    ('[body]\nshape = "cylinder"\ndiameter = 0.3\ndraft = 0.2\n[forced_heave]\naxi_axis_alpha = -0.01\n',
     r"forced_heave.axi_axis_alpha = -0.01: must be >= 0"),
    ('[bodyy]\nshape = "cylinder"\n', r"bodyy = .*unknown key"),
    ('[body\n', r"not valid TOML"),
])
def test_errors_name_key_value_and_rule(text, match):
    with pytest.raises(CaseError, match=match):
        parse_case(text, "x.toml")


def test_missing_file():
    with pytest.raises(CaseError, match="no such case file"):
        load_case("/nonexistent/case.toml")


def test_parse_range():
    assert parse_range("0:10:11", "--range") == (0.0, 10.0, 11)
    for bad, m in (("1:2", "START:STOP:N"), ("2:1:5", "STOP must be > START"), ("0:1:1", "N must be from 2 to 100000"), ("0:1:100001", "N must be from 2 to 100000"),
                   ("-1:1:3", "START must be >= 0")):
        with pytest.raises(CaseError, match=m):
            parse_range(bad, "--range")
    with pytest.raises(CaseError, match="START must be > 0"):
        parse_range("0:1:3", "--periods", positive=True)
