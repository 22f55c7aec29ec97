"""RAO and power sweeps: coefficients + case -> result dicts (the --json contract).

Each curve is one method ("fd": frequency domain [FD-1..9], "td": time domain,
SPEC section 4) at one drag coefficient. Field names are a contract for batch
scripts: add fields freely, rename none.
"""
from __future__ import annotations

import numpy as np

from . import freqdomain as fd
from ..cases import Case
from ..errors import InputError
from ..bem.hydro import HydroCoefficients

METHODS = ("fd", "td")


def parse_methods(text: str):
    ms = [m.strip() for m in str(text).split(",") if m.strip()]
    if not ms or any(m not in METHODS for m in ms):
        raise InputError(f"--method = {text!r}: must be a comma-separated list of " + ", ".join(METHODS))
    return list(dict.fromkeys(ms))


def hydro_at(case: Case, coeffs: HydroCoefficients, omega, height, cd) -> fd.Hydro:
    """Everything [FD-1..9] needs at the given frequencies for a wave of height H."""
    a, b, fe = coeffs.at(omega)
    v0 = fd.wave_vertical_velocity(omega, height, case.water.depth, case.body.drag_depth, case.water.gravity)
    return fd.Hydro(omega=np.asarray(omega, float), mass=case.body.mass, added_mass=a, radiation_damping=b,
                    stiffness=coeffs.hydrostatic_stiffness, excitation=fe * (0.5 * height), wave_velocity=v0,
                    drag_factor=fd.drag_factor(case.water.density, case.body.waterplane_area, cd))


def cd_list(case: Case, cd):
    """Cd = 0 (linear theory) and the given Cd (default: the case's), without duplicates."""
    c = case.body.drag_coefficient if cd is None else float(cd)
    if c < 0:
        raise InputError(f"--cd = {c:g}: must be >= 0")
    return [0.0] if c == 0 else [0.0, c]


def rao(case: Case, coeffs: HydroCoefficients, *, height, periods, pto_damping, cds, methods=("fd",)):
    """RAO |xi|/(H/2) against period for each method and Cd, linear PTO of damping pto_damping."""
    periods = np.asarray(periods, float)
    omega = 2 * np.pi / periods
    coeffs.check_band(omega)
    curves = []
    for method in methods:
        for cd in cds:
            h = hydro_at(case, coeffs, omega, height, cd)
            if method == "fd":
                sol = fd.solve_drag(h, pto_damping)
                xi = sol.xi
            else:
                from . import timedomain as td
                xi = td.steady_amplitudes(case, coeffs, omega, height, cd, pto="linear",
                                          setting=np.full(omega.shape, float(pto_damping)))
            curves.append({"method": method, "cd": cd, "rao": np.abs(xi) / (0.5 * height),
                           "amplitude": np.abs(xi), "phase_deg": np.degrees(np.angle(xi))})
    return {"case": case.name, "height": height, "damping": float(pto_damping), "period": periods,
            "curves": curves, "interpolation": coeffs.interpolation, "bem_source": coeffs.source}


def power_sweep(case: Case, coeffs: HydroCoefficients, *, height, period, pto, settings, cds, methods=("fd",)):
    """Mean absorbed power and heave amplitude against PTO setting (N s/m or N)."""
    settings = np.asarray(settings, float)
    omega = 2 * np.pi / float(period)
    coeffs.check_band(omega)
    curves = []
    for method in methods:
        for cd in cds:
            h = hydro_at(case, coeffs, np.full(settings.shape, omega), height, cd)
            h1 = hydro_at(case, coeffs, np.array([omega]), height, cd)
            b_opt, sol_opt = fd.optimal_linear_damping(h1)
            if pto == "linear":
                formula = float(b_opt[0])
                formula_name = "[FD-3]" if cd == 0 else "[FD-6]"
            else:
                formula = float(np.pi / 4.0 * omega * np.abs(sol_opt.xi[0]) * b_opt[0])   # [FD-9]
                formula_name = "[FD-9]"
            if method == "fd":
                solve = fd.solve_drag if pto == "linear" else fd.solve_coulomb
                sol = solve(h, settings)
                power, amp, stuck = sol.power, np.abs(sol.xi), sol.stuck

                def pfun(x, solve=solve, h1=h1):
                    return solve(h1, np.asarray(x, float)).power
                x_max, p_max = fd.refine_argmax(pfun, settings, power)
                p_formula = float(pfun(np.array([formula]))[0])
            else:
                from . import timedomain as td
                res = td.steady_power(case, coeffs, omega, height, cd, pto=pto, settings=settings)
                power, amp, stuck = res["power"], res["amplitude"], res["stuck"]
                i = int(np.nanargmax(power))
                x_max, p_max = float(settings[i]), float(power[i])
                p_formula = float(td.steady_power(case, coeffs, omega, height, cd, pto=pto,
                                                  settings=np.array([formula]))["power"][0])
            curves.append({
                "method": method, "cd": cd, "power": power, "amplitude": amp,
                "damping_opt_formula": formula, "damping_opt_formula_eq": formula_name,
                "power_at_formula": p_formula,
                "damping_opt_argmax": x_max, "power_max": p_max,
                "argmax_over_formula": x_max / formula if formula > 0 else None,
                "stuck": stuck,
            })
    return {"case": case.name, "height": height, "period": float(period), "pto": pto,
            "damping": settings, "damping_units": "N s/m" if pto == "linear" else "N",
            "radiation_damping": float(coeffs.at(omega)[1]), "curves": curves,
            "interpolation": coeffs.interpolation, "bem_source": coeffs.source}
