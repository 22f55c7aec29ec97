"""Checks of a forced-heave set-up that return warnings (strings, or None): the sound speed
against the body's motion, and a reduced sound speed on a body whose radiation damping weighs.
"""
from __future__ import annotations

import math

from ..cases import ForcedHeave

# the fastest fluid near the body's edge over the body's speed amplitude a omega (1.4 measured
# for cylinder2, docs/axisymmetric.md, "A Cd in under an hour"), with a margin for sharper edges
MACH_EDGE_FACTOR = 2.0
# below the default sound speed a run warns when B33 exceeds this share of the drag's equivalent
# linear damping: run-to-run scatter of the total damping weighs in Cd in proportion to the share
# (docs/axisymmetric.md, "A Cd in under an hour")
RADIATION_SHARE_LOW_C0 = 0.5


def sound_speed_warning(case, fs):
    """Why c0 is too low for this body's motion, or None: weak compressibility ([SPH-6], SPEC
    section 5) keeps density errors near 1 % only while c0 >= 10 |v|max, and the fastest fluid
    is at the body's edge, about MACH_EDGE_FACTOR a omega."""
    v_edge = MACH_EDGE_FACTOR * fs.amplitude * fs.omega
    if fs.settings.c0 >= 10.0 * v_edge:
        return None
    return (f"c0 = {fs.settings.c0:.3g} m/s (forced_heave.coefsound = {case.forced_heave.coefsound:g}) is below "
            f"10 |v|max = {10.0 * v_edge:.3g} m/s, |v|max being about {MACH_EDGE_FACTOR:g} a omega = {v_edge:.3g} m/s "
            "at the body's edge: density errors grow past 1 %; raise forced_heave.coefsound (docs/axisymmetric.md, 'A Cd in under "
            "an hour')")


def low_c0_radiation_warning(case, share):
    """Why this body's Cd should not be taken from a run below the default sound speed, or None:
    the reduced c0 of cases/cylinder2_axi.toml was validated on a drag-dominated body only
    (RADIATION_SHARE_LOW_C0)."""
    cs = case.forced_heave.coefsound
    if cs >= ForcedHeave.coefsound or share is None or share <= RADIATION_SHARE_LOW_C0:
        return None
    return (f"forced_heave.coefsound = {cs:g} is below {ForcedHeave.coefsound:g} and the radiation damping weighs "
            f"{share:.2g} times the drag's equivalent linear damping (B33 (BEM) over (4/3 pi) rho Cd_case A omega a): "
            f"above {RADIATION_SHARE_LOW_C0:g} the reduced sound speed is not validated, and Cd scatters with the run's "
            "settings (cylinder1, 1.7: 1.17, 1.47, 1.37 at coefsound 5, 7.5, 15; cylinder2, 0.17: within 0.02); "
            f"take this body's Cd at coefsound = {ForcedHeave.coefsound:g}, over several periods (docs/axisymmetric.md, "
            "'A Cd in under an hour')")


def radiation_share(case, fs, b33_bem):
    """B33 over the equivalent linear damping of the drag ([FD-4], [FH-4]) at the case's Cd, (4 / 3 pi) rho
    Cd A omega a: the weight of the radiated wave (and of what a tank reflects of it) in the
    part of the force the drag fit reads. None where it is unknown (2D, no BEM, Cd = 0)."""
    cd = case.body.drag_coefficient
    if b33_bem is None or not cd > 0 or not fs.three_dimensional_force:
        return None
    b_drag = 4 / (3 * math.pi) * case.water.density * cd * case.body.waterplane_area * fs.omega * fs.amplitude
    return b33_bem / b_drag

