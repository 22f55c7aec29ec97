"""The Cd(KC) table of a forced-heave amplitude (and period) study: the table file that a case's
[drag] section names (SPEC [DC-2]), the power-law fit, the figure and the printed table."""
from __future__ import annotations

import math
import os

from .. import io
from ..models import drag
from .output import echo

# SPEC section 1: published Cd at the paper's forced-heave amplitude, by body
# (shape, diameter, draft): (amplitude, [(Cd, what)])
PUBLISHED = {("cylinder", 0.3, 0.28): (0.1, [(1.50, "cylinder2, SPH (Quartier et al. 2021)"),
                                             (1.4, "cylinder2, experiment")]),
             ("cylinder", 0.5, 0.11): (0.045, [(1.65, "cylinder1, SPH (Quartier et al. 2021)"),
                                               (1.5, "cylinder1, reference")]),
             ("sphere", 5.0, 2.5): (1.5, [(0.78, "sphere, SPH, converged"), (0.45, "sphere, CFD reference")])}


def published_points(case):
    """[(KC, Cd, label)] of SPEC section 1 for a body of that shape and size (whatever the case's
    name); [] otherwise."""
    b = case.body
    for (shape, d, draft), (a, refs) in PUBLISHED.items():
        if shape == b.shape and math.isclose(d, b.diameter, rel_tol=1e-6) and math.isclose(draft, b.draft, rel_tol=1e-6):
            return [(2 * math.pi * a / d, cd, what) for cd, what in refs]
    return []


def table_points(groups, ladders):
    """One point per (amplitude, period): Cd of the finest resolution, its per-period spread and,
    where a ladder exists, its resolution uncertainty (the Richardson band with three or more
    resolutions, else the change between the two finest)."""
    points = []
    for (a, t), rows in groups.items():
        rows = sorted(rows, key=lambda r: r["dp"])
        fine = rows[0]
        if fine.get("drag_coefficient") is None:
            continue
        res_unc = None
        rich = (ladders.get((a, t)) or {}).get("drag_coefficient")
        if rich is not None:
            res_unc = rich["band"]
        elif len(rows) > 1 and rows[1].get("drag_coefficient") is not None:
            res_unc = abs(fine["drag_coefficient"] - rows[1]["drag_coefficient"])
        points.append({"amplitude": a, "period": t, "kc": fine["kc"], "cd": fine["drag_coefficient"],
                       "spread": fine["spread"]["drag_coefficient"], "resolution_uncertainty": res_unc,
                       "d_over_dp": fine["d_over_dp"], "resolutions": [r["d_over_dp"] for r in rows]})
    return sorted(points, key=lambda p: (p["period"], p["kc"]))


def fits(points):
    """Cd = a KC^-b fitted at each period with two or more points ({period: fit or None})."""
    out = {}
    for t in sorted({p["period"] for p in points}):
        sel = [p for p in points if p["period"] == t]
        out[t] = drag.fit_power_law([p["kc"] for p in sel], [p["cd"] for p in sel])
    return out


def report(case, groups, ladders, out, as_json, command_line="", case_dir="."):
    """Print the table and the fit; with out, write NAME_drag.toml (a [drag] table file), .json and
    .png. Returns the JSON dict."""
    points = table_points(groups, ladders)
    if not points:
        echo(f"{case.name}: no Cd in the study (inviscid runs?): no drag table", as_json)
        return None
    echo(f"{case.name}: Cd(KC) table ([DC-2]), the finest resolution of each point:", as_json)
    echo(f"  {'KC':>7} {'Cd':>7} {'spread':>7} {'resol.':>7} {'a [m]':>8} {'T [s]':>7} {'D/dp':>6}", as_json)
    for p in points:
        ru = "-" if p["resolution_uncertainty"] is None else f"{p['resolution_uncertainty']:.3f}"
        echo(f"  {p['kc']:7.3f} {p['cd']:7.3f} {p['spread']:7.3f} {ru:>7} {p['amplitude']:8.4g} "
             f"{p['period']:7.4g} {p['d_over_dp']:6.3g}", as_json)
    fitted = fits(points)
    for t, f in fitted.items():
        if f is not None:
            echo(f"  fit at T = {t:.4g} s: Cd = {f['a']:.3g} KC^-{f['b']:.3g} over KC {f['kc_range'][0]:.3g} to "
                 f"{f['kc_range'][1]:.3g} (R^2 of log Cd {f['r2']:.3f}, largest residual "
                 f"{100 * f['max_relative_residual']:.1f} %)", as_json)
    negative = [p for p in points if p["cd"] < 0]
    for p in negative:
        echo(f"  warning: Cd = {p['cd']:.3g} < 0 at KC {p['kc']:.3g} (a = {p['amplitude']:g} m): below the "
             "force's resolution at this amplitude; the table file holds 0 there", as_json)
    doc = {"points": points, "fits": [{"period": t, **(f or {})} for t, f in fitted.items()],
           "published": [{"kc": k, "cd": c, "what": w} for k, c, w in published_points(case)]}
    if out:
        stem = out / f"{case.name}_drag"
        one_period = len({p["period"] for p in points}) == 1
        text = drag.table_text([p["kc"] for p in points], [max(p["cd"], 0.0) for p in points],
                               period=points[0]["period"] if one_period else [p["period"] for p in points],
                               cd_spread=[p["spread"] for p in points],
                               comment=f"Cd(KC) of {case.name} from wecpipe forced-heave {command_line}\n"
                                       f"case hash {case.hash}; the finest D/dp of each point; "
                                       "cd_spread: per-period spread\n"
                                       "use it from a case: [drag] file = \"<this file>\", or --cd <this file>")
        with io.atomic_path(stem.with_suffix(".toml")) as tmp:
            tmp.write_text(text)
        io.write_json(stem.with_suffix(".json"), doc)
        from .. import plots
        fig = plots.drag_figure(case.name, points, fitted, doc["published"])
        io.save_figure(fig, stem.with_suffix(".png"))
        plots.close(fig)
        doc["file"] = str(stem.with_suffix(".toml"))
        for ext in (".toml", ".json", ".png"):
            echo(f"wrote {stem.with_suffix(ext)}", as_json)
        rel = os.path.relpath(stem.with_suffix(".toml"), case_dir)
        echo(f"  {case.name}'s case file reads it with [drag] file = \"{rel}\"; rao, power-sweep and timeseries "
             f"with --cd {stem.with_suffix('.toml')}", as_json)
    return doc

