"""`wecpipe waves`: the empty 2D flume of a case (the CLI only parses options). The wave height
and period at every gauge against the target, and the beach's reflection coefficient.

The finished run is OUT/NAME_waves_TAG.h5 (atomically) with CSV and PNG; a repeated command
reads it back, keyed by every input that changes it. A run in progress saves its state beside
it (OUT/.NAME_waves_TAG.checkpoint.h5, every --checkpoint-every seconds and on Ctrl-C), and
the same command continues from there.
"""
from __future__ import annotations

import json
import math

import click
import numpy as np

from .. import io
from ..io import runstate
from ..cases import load_case
from ..errors import InputError
from ..forced_heave.output import echo
from . import flume, tank

KEY_VERSION = 2   # 2: the tank's own smoothing length and artificial viscosity
CHECKPOINT_EVERY = 600.0


def run_key(case, fl, t_end):
    fields = {"v": KEY_VERSION, "case": case.hash, "dp": fl.dp, "H": fl.height, "T": fl.period, "t_end": t_end,
              "ramp": fl.ramp_periods,
              "coefh": fl.settings.coefh, "alpha": fl.settings.alpha}
    return runstate.run_key(fields)


def command(case_path, *, height, period, dp, h_over_dp, n_periods, checkpoint_every, out, as_json, quiet):
    case = load_case(case_path)
    if dp is not None and h_over_dp is not None:
        raise InputError("--dp and --h-over-dp: give one of them, not both")
    if not 4 <= n_periods <= 200:
        raise InputError(f"--periods = {n_periods}: must be an integer from 4 to 200")
    if checkpoint_every is not None and not (math.isfinite(checkpoint_every) and checkpoint_every >= 1.0):
        raise InputError(f"--checkpoint-every = {checkpoint_every!r}: must be a number of seconds >= 1")
    fl = tank.setup(case, height=height, period=period, dp=dp, h_over_dp=h_over_dp, periods=n_periods)
    t_end = n_periods * fl.period
    key = run_key(case, fl, t_end)
    tag = f"H{fl.height:g}_T{fl.period:g}_hodp{fl.height / fl.dp:.3g}"
    echo(f"{case.name}: flume {fl.length:.3g} m x {fl.depth:.3g} m, H = {fl.height:g} m, T = {fl.period:g} s "
         f"(wavelength {fl.wavelength:.3g} m, stroke {fl.stroke:.3g} m), dp = {fl.dp:.3g} m, "
         f"{fl.particles.n} particles, {t_end:.3g} s", as_json)
    path = out / f"{case.name}_waves_{tag}.h5" if out else None
    got = runstate.finished(path, key, ["time"] + [f"eta_{n}" for n in fl.gauges])
    if got is not None:
        echo(f"  finished run found in {path}, not repeated", as_json)
        series, wall, steps = got
        eta = np.column_stack([series[f"eta_{n}"] for n in fl.gauges])
        r = flume.FlumeRun(series["time"], eta, wall, steps, False)
    else:
        r = _run(fl, t_end, path, key, checkpoint_every, as_json, quiet)
    res = flume.analyse(fl, r.time, r.elevation)
    res.update(case=case.name, run_key=key, height_target=fl.height, period_target=fl.period, dp=fl.dp,
               depth=fl.depth, wavelength=fl.wavelength, stroke=fl.stroke, length=fl.length,
               particles=fl.particles.n, steps=r.steps, wall_time_s=r.wall_time)
    if out is not None:
        _write(case, fl, r, res, path, as_json)
    _report(res, as_json)
    return res


def _run(fl, t_end, path, key, checkpoint_every, as_json, quiet):
    def run(**kw):
        return flume.run(fl, t_end, **kw)
    return runstate.checkpointed(run, path=path, key=key, n=fl.particles.n, t_end=t_end,
                                 every=CHECKPOINT_EVERY if checkpoint_every is None else checkpoint_every,
                                 quiet=quiet, say=lambda m: echo(m, as_json), what="waves")


def _write(case, fl, r, res, path, as_json):
    from .. import plots
    series = {"time": r.time, **{f"eta_{n}": r.elevation[:, j] for j, n in enumerate(fl.gauges)}}
    fig = plots.waves_figure(r.time, r.elevation, fl.gauges, res,
                             f"{case.name}: flume, H = {fl.height:g} m, T = {fl.period:g} s, H/dp = {fl.height / fl.dp:.3g}")
    runstate.write_run(path, case, res, series, {k: ("s" if k == "time" else "m") for k in series},
                       {"dim": 2, "dp": fl.dp, "particles": fl.particles.n}, fig, lambda m: echo(m, as_json))


def _report(res, as_json):
    if as_json:
        click.echo(json.dumps(io.to_jsonable(res)))
        return
    for name, g in res["gauges"].items():
        if g["height"] is None:
            click.echo(f"{name} (x = {g['x']:.3g} m): record too short after the wave's arrival at {g['t_on']:.3g} s")
            continue
        click.echo(f"{name} (x = {g['x']:.3g} m): H = {g['height']:.4g} m ({100 * (g['height_ratio'] - 1):+.1f} % of "
                   f"the target), zero up-crossing H = {g['height_zero_crossing']:.4g} m, T = {g['period']:.4g} s")
    rf = res["reflection"]
    if rf:
        click.echo(f"reflection: incident H = {rf['incident_height']:.4g} m, reflected {rf['reflected_height']:.3g} m, "
                   f"K_r = {rf['coefficient']:.3f}")
    click.echo(f"wall time {res['wall_time_s']:.0f} s")
