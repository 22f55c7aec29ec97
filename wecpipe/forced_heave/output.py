"""Forced-heave output: the Richardson extrapolation of a resolution study as printed lines
and JSON, and each run's HDF5, CSV and PNG files.
"""
from __future__ import annotations

import click
import numpy as np

from ..analysis import fourier
from .. import io
from ..io import records
from .store import checkpoint_path, run_key


def echo(msg, as_json):
    """A line for the user: on stdout, or on stderr when stdout carries JSON."""
    click.echo(msg, err=as_json)


def richardson_lines(rows, diameter, per, as_json):
    """Richardson extrapolation and GCI (wecpipe.analysis.convergence) of A33, B33 and Cd over the three
    finest runs of a sweep of at least three resolutions; None for fewer. Printed one line per
    coefficient, and returned for the JSON."""
    from ..analysis.convergence import richardson
    spacings = {r["dp"] for r in rows}
    if len(spacings) < 3:
        return None
    out = {}
    for key, label, unit in (("added_mass", "A33", " kg" + per), ("radiation_damping", "B33", " N s/m" + per),
                             ("drag_coefficient", "Cd", "")):
        use = [r for r in rows if r.get(key) is not None]
        if len({r["dp"] for r in use}) < 3:
            continue
        est = richardson([r["dp"] for r in use], [r[key] for r in use])
        by_dp = {r["dp"]: r for r in use}
        fine, next_ = by_dp[est.spacings[0]], by_dp[est.spacings[1]]
        spread = max(fine["spread"].get(key, 0.0), next_["spread"].get(key, 0.0))
        out[key] = {"d_over_dp": [diameter / h for h in est.spacings], "values": list(est.values),
                    "monotonic": est.monotonic, "order": est.order, "extrapolated": est.extrapolated,
                    "gci": est.gci, "band": est.band, "half_range": est.half_range,
                    # the last change against the per-period spread of its two runs: a change
                    # smaller than the spread says little about the order
                    "last_change_within_spread": abs(est.values[0] - est.values[1]) <= spread}
        d = ", ".join(f"{v:.3g}" for v in out[key]["d_over_dp"])
        if est.order is not None:
            how = (f"order {est.order:.2f}, dp -> 0: {est.extrapolated:.4g}{unit}; finest {est.values[0]:.4g} "
                   f"+- {est.band:.2g}{unit} (GCI {100 * est.gci:.1f} %)")
        else:
            how = (f"{'oscillatory' if not est.monotonic else 'not converging'}: no order; finest "
                   f"{est.values[0]:.4g} +- {est.band:.2g}{unit} (half the range)")
        note = "; the last change is within the per-period spread" if out[key]["last_change_within_spread"] else ""
        echo(f"  Richardson over D/dp {d}: {label}: {how}{note}", as_json)
    return out or None


def write_run(case, fs, series, snap, co, fit, alpha, periods, n_analysis, row, out, tag, as_json, a33_bem, b33_bem):
    from .. import plots
    key = run_key(case, fs, alpha, periods)
    result = row or {"added_mass": co.added_mass, "radiation_damping": co.radiation_damping, "spread": co.spread}
    result = {**result, "run_key": key, "wall_time_s": series["wall_time"], "steps": series["steps"],
              "b1": fit.b1, "a1": fit.a1, "particle_area_range": list(series["area_range"])}
    path = out / f"{case.name}_fh_{tag}.h5"
    units = {"time": "s", "force": "N" if fs.three_dimensional_force else "N/m", "heave": "m", "velocity": "m/s"}
    io.write_hdf5(path, case, result, series={k: series[k] for k in units}, units=units,
                  meta={"dim": fs.dim, "geometry": fs.geometry, "dp": fs.dp, "particles": fs.counts["total"],
                        "alpha": alpha})
    checkpoint_path(path).unlink(missing_ok=True)   # the run is on disk: its checkpoint has served
    records.mark_finished(path)                     # and its status records
    echo(f"wrote {path}", as_json)
    io.write_csv(path.with_suffix(".csv"), {f"{k} [{u}]": series[k] for k, u in units.items()})
    echo(f"wrote {path.with_suffix('.csv')}", as_json)
    t = series["time"]
    w = fs.omega
    first = fourier.reconstruct(t, fit, w)
    window = t > t[-1] - n_analysis * 2 * np.pi / w
    rec = first + np.mean(series["force"][window] - first[window])   # plus the mean (buoyancy) of the window
    lin = None
    if a33_bem is not None and fs.three_dimensional_force:
        k33 = case.water.density * case.water.gravity * fs.waterplane
        z, v = series["heave"], series["velocity"]
        acc = np.gradient(v, t)
        lin = np.mean(rec) + (-k33 * z - a33_bem * acc - b33_bem * v)
    fig = plots.forced_heave_figure({"time": t, "force": series["force"], "reconstructed": rec, "linear": lin,
                                     "added_mass": co.added_mass, "radiation_damping": co.radiation_damping,
                                     "analysis_start": t[-1] - n_analysis * 2 * np.pi / w,
                                     "dim": 3 if fs.three_dimensional_force else 2,
                                     "title": f"{case.name} forced heave, a = {fs.amplitude:g} m, "
                                              f"T = {2 * np.pi / w:.3g} s, D/dp = {case.body.diameter / fs.dp:.3g}"})
    p = out / f"{case.name}_fh_{tag}_force.png"
    io.save_figure(fig, p)
    plots.close(fig)
    echo(f"wrote {p}", as_json)
    if snap is not None:
        vort = np.asarray(snap["vorticity"])
        # the particles of the slice through the axis (in 2D and (r, z): all of them)
        in_slice = (np.abs(snap["y"] - (0.5 * fs.dp if fs.quarter else 0.0)) < 0.51 * fs.dp if fs.dim == 3
                    else np.ones(len(snap["kind"]), bool))
        sel = (snap["kind"] == 0) & in_slice
        wy = vort[:, 1]
        wmax = float(np.percentile(np.abs(wy[sel]), 99)) if np.any(sel) else 1.0
        body = (snap["kind"] == 2) & in_slice
        fig = plots.vorticity_figure({"x": snap["x"], "z": snap["z"], "w": wy, "slice": sel, "body": body,
                                      "wmax": max(wmax, 1e-9)},
                                     f"{case.name}: vorticity through the axis, t = {t[-1]:.3g} s (end of the run)")
        p = out / f"{case.name}_fh_{tag}_vorticity.png"
        io.save_figure(fig, p)
        plots.close(fig)
        echo(f"wrote {p}", as_json)
        from ..io.particles import write_vtu
        vp = write_vtu(out / f"{case.name}_fh_{tag}_final.vtu", snap, vort)
        echo(f"wrote {vp}", as_json)
