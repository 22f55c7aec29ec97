"""Richardson extrapolation and GCI of a resolution study (wecpipe.analysis.convergence)."""
import numpy as np
import pytest

from wecpipe.analysis.convergence import SAFETY, richardson


@pytest.mark.parametrize("h, p", [((0.01, 0.02, 0.04), 2.0),          # refinement ratio 2
                                  ((1 / 100, 1 / 50, 1 / 30), 1.3),    # unequal ratios (D/dp 30, 50, 100)
                                  ((0.2, 0.25, 0.4), 0.7)])
def test_a_power_law_is_recovered(h, p):
    # phi = phi_0 + C h^p exactly: the three-run fit must return p and phi_0 to round-off
    # (1e-8: brentq's xtol of 1e-12 on p, amplified by the extrapolation's 1/(r^p - 1))
    phi0, c = 1.27, -3.0
    vals = [phi0 + c * x ** p for x in h]
    r = richardson(h, vals)
    assert r.monotonic
    np.testing.assert_allclose(r.order, p, rtol=1e-8)
    np.testing.assert_allclose(r.extrapolated, phi0, rtol=1e-8)
    # for an exact power law the estimated error is the true one, so the GCI band is it times
    # Roache's safety factor
    np.testing.assert_allclose(r.band, SAFETY * abs(vals[0] - phi0), rtol=1e-8)


def test_input_order_and_extra_runs():
    # the three finest of any number of runs, given in any order
    h = [0.04, 0.01, 0.08, 0.02]
    vals = [2 + x ** 2 for x in h]
    r = richardson(h, vals)
    assert r.spacings == (0.01, 0.02, 0.04)
    np.testing.assert_allclose(r.extrapolated, 2.0, rtol=1e-8)


def test_oscillatory_and_divergent_sets_have_no_order():
    osc = richardson((1, 2, 4), (1.5, 1.25, 1.7))
    assert not osc.monotonic and osc.order is None and osc.extrapolated is None
    np.testing.assert_allclose(osc.band, 0.5 * (1.7 - 1.25))   # Roache: half the range
    # changes that grow as h shrinks (1.15 -> 1.1 -> 1.0) are no convergence either
    div = richardson((1, 2, 4), (1.0, 1.1, 1.15))
    assert div.monotonic and div.order is None and div.gci is None
    np.testing.assert_allclose(div.band, 0.075)


def test_fewer_than_three_spacings_is_refused():
    with pytest.raises(ValueError, match="three are needed"):
        richardson((0.01, 0.01, 0.02), (1.0, 1.1, 1.2))
