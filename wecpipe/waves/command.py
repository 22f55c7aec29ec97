"""`wecpipe waves`: the empty 2D flume of a case (the CLI only parses options). The wave height
and period at every gauge against the target, and the beach's reflection coefficient.

The finished run is OUT/NAME_waves_TAG.h5 (atomically) with CSV and PNG; a repeated command
reads it back, keyed by every input that changes it. A run in progress saves its state beside
it (OUT/.NAME_waves_TAG.checkpoint.h5, every --checkpoint-every seconds and on Ctrl-C), and
the same command continues from there.
"""
from __future__ import annotations

import hashlib
import json
import math
import sys
import time as _time

import click
import numpy as np

from .. import io
from ..cases import load_case
from ..errors import InputError, SimulationError
from ..forced_heave.experiment import STATE_FIELDS
from ..forced_heave.output import echo
from . import flume, tank

KEY_VERSION = 1
CHECKPOINT_EVERY = 600.0


def run_key(case, fl, t_end):
    fields = {"v": KEY_VERSION, "case": case.hash, "dp": fl.dp, "H": fl.height, "T": fl.period, "t_end": t_end,
              "ramp": fl.ramp_periods}
    return hashlib.sha256(json.dumps(fields, sort_keys=True).encode()).hexdigest()[:16]


def _save_checkpoint(path, key, st):
    import h5py
    with io.atomic_path(path) as tmp:
        with h5py.File(tmp, "w") as f:
            f.attrs["run_key"] = key
            for k in ("time", "steps", "wall_time"):
                f.attrs[k] = st[k]
            for k in STATE_FIELDS + ("gauge_time", "elevation"):
                f.create_dataset(k, data=np.asarray(st[k]))


def _load_checkpoint(path, key, n):
    import h5py
    if not path.exists():
        return None
    try:
        with h5py.File(path, "r") as f:
            if f.attrs.get("run_key") != key or f["x"].shape[0] != n:
                return None
            st = {k: f[k][:] for k in STATE_FIELDS + ("gauge_time", "elevation")}
            st.update(time=float(f.attrs["time"]), steps=int(f.attrs["steps"]), wall_time=float(f.attrs["wall_time"]))
            return st
    except (OSError, KeyError):
        return None


def _cached(path, key, names):
    import h5py
    if not path.exists():
        return None
    try:
        with h5py.File(path, "r") as f:
            if "result" not in f or f["result"].attrs.get("run_key") != key:
                return None
            eta = np.column_stack([f["series"][f"eta_{n}"][:] for n in names])
            return (flume.FlumeRun(f["series"]["time"][:], eta, float(f["result"].attrs["wall_time_s"]),
                                   int(f["result"].attrs["steps"]), False))
    except (OSError, KeyError):
        return None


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
    r = _cached(path, key, list(fl.gauges)) if path is not None else None
    if r is not None:
        echo(f"  finished run found in {path}, not repeated", as_json)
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
    ckpt = path.with_name(f".{path.stem}.checkpoint.h5") if path is not None else None
    resume = _load_checkpoint(ckpt, key, fl.particles.n) if ckpt is not None else None
    if resume is not None:
        echo(f"  continuing from the checkpoint at t = {resume['time']:.4g} s ({ckpt})", as_json)
    t_start, t0, tty = (resume["time"] if resume is not None else 0.0), _time.perf_counter(), sys.stderr.isatty()

    def progress(sim, rate, _eta):
        eta = (t_end - sim.time) * (_time.perf_counter() - t0) / max(sim.time - t_start, 1e-12)
        line = f"  t = {sim.time:.3f} / {t_end:.3f} s, {rate:.0f} steps/s, ETA {eta:.0f} s"
        click.echo(f"\r{line}   " if tty else line, err=True, nl=not tty)
    saver = (lambda st: _save_checkpoint(ckpt, key, st)) if ckpt is not None else None
    try:
        r = flume.run(fl, t_end, progress=None if quiet else progress, resume=resume, checkpoint=saver,
                      checkpoint_every=CHECKPOINT_EVERY if checkpoint_every is None else checkpoint_every)
    except RuntimeError as exc:
        kept = f"; the last checkpoint stays in {ckpt}" if ckpt is not None and ckpt.exists() else ""
        raise SimulationError(f"waves: {exc}; no result was written{kept}") from None
    if not quiet and tty:
        click.echo("", err=True)
    if r.interrupted:
        if ckpt is not None:
            echo(f"  stopped at t = {r.time[-1] if len(r.time) else 0.0:.4g} s; the state is saved in {ckpt} and "
                 "the same command continues from it", as_json)
        raise KeyboardInterrupt
    return r


def _write(case, fl, r, res, path, as_json):
    from .. import plots
    series = {"time": r.time, **{f"eta_{n}": r.elevation[:, j] for j, n in enumerate(fl.gauges)}}
    io.write_hdf5(path, case, res, series=series, units={k: ("s" if k == "time" else "m") for k in series},
                  meta={"dim": 2, "dp": fl.dp, "particles": fl.particles.n})
    path.with_name(f".{path.stem}.checkpoint.h5").unlink(missing_ok=True)
    echo(f"wrote {path}", as_json)
    csv = path.with_suffix(".csv")
    io.write_csv(csv, {f"{k} [{'s' if k == 'time' else 'm'}]": v for k, v in series.items()})
    echo(f"wrote {csv}", as_json)
    fig = plots.waves_figure(r.time, r.elevation, fl.gauges, res,
                             f"{case.name}: flume, H = {fl.height:g} m, T = {fl.period:g} s, H/dp = {fl.height / fl.dp:.3g}")
    png = path.with_suffix(".png")
    io.save_figure(fig, png)
    plots.close(fig)
    echo(f"wrote {png}", as_json)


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
