"""The `timeseries` command's models at one wave: linear theory, the drag-corrected frequency
domain ([FD-1]..[FD-9]) as harmonic series over the time-domain run's clock, and the Cummins
time domain (method.md section 4) itself, with the mean power of each."""
from __future__ import annotations

import numpy as np

from . import freqdomain as fd
from . import sweeps
from . import timedomain as td


def _harmonic(label, style, sol, w, tt, kind, b):
    """A frequency-domain solution as series over the times tt."""
    xi = sol.xi[0]
    z = np.real(xi * np.exp(1j * w * tt))
    v = np.real(1j * w * xi * np.exp(1j * w * tt))
    f = -b * v if kind == "linear" else -b * np.sign(v)
    return {"label": label, "style": style, "time": tt, "heave": z, "velocity": v, "pto_force": f,
            "power": -f * v, "mean_power": float(sol.power[0])}


def timeseries(case, coeffs, *, height, period, pto, setting, cd, table=None, periods=None):
    """The three models at one regular wave (cd: the constant Cd; table: a Cd(KC) table, which
    then sets each model's Cd at its own KC). Returns (result dict, models list, td.TimeSeries);
    each model is a dict of label, style, series and mean_power, with warnings in result."""
    w = 2 * np.pi / period
    drag_info, warnings, fd_model = {}, [], cd
    if table is not None:   # Cd from the table at each model's own KC ([DC-2])
        fd_model = table
        cd, drag_info, warnings = sweeps.table_point(case, coeffs, w, height, table, pto, setting)
    ts = td.simulate(case, coeffs, w, height, cd, pto=pto, setting=setting, periods=periods)
    fd_label = (f"frequency domain, Cd(KC) table (Cd = {drag_info['cd_fd']:.3g} at KC {drag_info['kc_fd']:.3g})"
                if table is not None else f"frequency domain, Cd = {cd:g}")
    models = []
    for label, style, cdm in (("linear theory (Cd = 0)", "linear", 0.0), (fd_label, "fd", fd_model)):
        hy = sweeps.hydro_at(case, coeffs, np.array([w]), height, cdm)
        sol = (fd.solve_linear(hy, setting) if not hy.has_drag and pto == "linear" else
               fd.solve_drag(hy, setting) if pto == "linear" else fd.solve_coulomb(hy, setting))
        models.append(_harmonic(label, style, sol, w, ts.time, pto, setting))
    n = td.analysis_periods(case)
    sl = ts.last_periods(n)
    td_label = (f"time domain, Cd(KC) table (Cd = {cd:.3g} at KC {drag_info['kc_td']:.3g})" if table is not None
                else f"time domain, Cd = {cd:g}")
    models.append({"label": td_label, "style": "td", "time": ts.time, "heave": ts.heave,
                   "velocity": ts.velocity, "pto_force": ts.pto_force, "power": ts.power,
                   "mean_power": float(np.mean(ts.power[sl])),
                   "latched_fraction": float(np.mean(ts.velocity[sl] == 0.0))})
    result = {"case": case.name, "height": height, "period": period, "pto": pto, "setting": setting, "cd": cd,
              "mean_power": {m["style"]: m["mean_power"] for m in models},
              "heave_amplitude_td": float(abs(td.first_harmonic(ts, ts.heave, n))),
              "latched_fraction_td": models[-1]["latched_fraction"], "added_mass_inf": ts.added_mass_inf,
              **drag_info, "warnings": warnings}
    return result, models, ts
