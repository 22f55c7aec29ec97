"""Discretisation uncertainty of a resolution study: Richardson extrapolation and the grid
convergence index (GCI) from three resolutions.

A forced-heave coefficient phi (A33, B33, Cd) computed at particle spacings h1 < h2 < h3 is
modelled as phi(h) = phi_0 + C h^p. Three runs fix phi_0, C and the apparent order p; the
fine-run uncertainty is the GCI, a safety factor times the relative change to phi_0. The
procedure is the one of Celik et al. (2008), which allows unequal refinement ratios.

References
----------
Roache, P. J. (1998). Verification and Validation in Computational Science and Engineering.
    Hermosa, section 5.6 (the GCI, safety factor 1.25 for three grids).
Celik, I. B., Ghia, U., Roache, P. J., Freitas, C. J., Coleman, H., Raad, P. E. (2008).
    Procedure for estimation and reporting of uncertainty due to discretization in CFD
    applications. J. Fluids Eng. 130, 078001, eqs. (3)-(10).
"""
from __future__ import annotations

from dataclasses import dataclass

from scipy.optimize import brentq

SAFETY = 1.25   # Roache's factor for a three-run study with its order measured


@dataclass(frozen=True)
class Richardson:
    """Three-resolution estimate, finest run first.

    spacings : (h1, h2, h3), h1 the finest [m or any length unit]
    values : (phi1, phi2, phi3) at those spacings
    monotonic : the two changes have the same sign (oscillatory convergence otherwise)
    order : apparent order p; None where the runs do not converge as a power law (oscillatory,
        or changes that do not shrink with the spacing), and then extrapolated and gci are None
    extrapolated : phi_0 = phi(h -> 0) from the two finest runs with order p
    gci : fine-run grid convergence index, relative (multiply by |phi1| for a band)
    half_range : half the range of the three values: the band Roache proposes when the
        convergence is oscillatory, and a sanity bound in any case
    """
    spacings: tuple
    values: tuple
    monotonic: bool
    order: float | None
    extrapolated: float | None
    gci: float | None
    half_range: float

    @property
    def band(self) -> float:
        """Absolute uncertainty of the finest value: gci |phi1|, or the half range where the
        convergence is oscillatory or the order is not measured."""
        if self.gci is None:
            return self.half_range
        return self.gci * abs(self.values[0])


def _order(h, e21, e32):
    """Apparent order p > 0 of phi = phi_0 + C h^p through three runs: the root of
    (h3^p - h2^p) / (h2^p - h1^p) = e32 / e21 (Celik et al. 2008, eqs. (5a)-(5c), solved
    without their absolute values, so that a divergent set is told apart). The left side rises
    from ln(h3/h2) / ln(h2/h1) at p -> 0 to infinity, so there is a root exactly when e32 / e21
    exceeds that limit; None otherwise (the changes do not shrink with h: no convergence)."""
    h1, h2, h3 = h
    target = e32 / e21

    def f(p):
        return (h3 ** p - h2 ** p) / (h2 ** p - h1 ** p) - target

    lo, hi = 1e-6, 1.0
    if f(lo) >= 0:
        return None
    while f(hi) < 0:
        hi *= 2.0
        if hi > 64:
            return None   # an order above 64: the runs agree to round-off, not a power law
    return brentq(f, lo, hi, xtol=1e-12)


def richardson(spacings, values) -> Richardson:
    """Richardson extrapolation and GCI from the three finest of a set of runs.

    spacings : particle spacings (or any length proportional to them) of the runs, in any order
    values : the coefficient at each spacing

    Returns the estimate on the three smallest spacings. Raises ValueError with fewer than three
    distinct spacings.
    """
    pairs = sorted({float(h): float(v) for h, v in zip(spacings, values)}.items())
    if len(pairs) < 3:
        raise ValueError(f"richardson: {len(pairs)} distinct spacings; three are needed")
    (h1, f1), (h2, f2), (h3, f3) = pairs[:3]
    half_range = 0.5 * (max(f1, f2, f3) - min(f1, f2, f3))
    e21, e32 = f2 - f1, f3 - f2
    base = dict(spacings=(h1, h2, h3), values=(f1, f2, f3), half_range=half_range)
    if e21 == 0.0 or e32 == 0.0 or (e32 / e21) < 0:
        # oscillatory (or unchanged) between runs: no order can be measured
        return Richardson(monotonic=e21 * e32 >= 0, order=None, extrapolated=None, gci=None, **base)
    p = _order((h1, h2, h3), e21, e32)
    if p is None:   # monotonic, but the change does not shrink with the spacing
        return Richardson(monotonic=True, order=None, extrapolated=None, gci=None, **base)
    rp = (h2 / h1) ** p
    phi0 = (rp * f1 - f2) / (rp - 1.0)                                  # eq. (6)
    gci = SAFETY * abs((f1 - f2) / f1) / (rp - 1.0) if f1 != 0 else None   # eq. (8)
    return Richardson(monotonic=True, order=p, extrapolated=phi0, gci=gci, **base)
