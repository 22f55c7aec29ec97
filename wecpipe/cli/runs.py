"""`wecpipe status`: the runs in an output folder, done, running, stopped and failed."""
from __future__ import annotations

import time
from pathlib import Path

import click

from ..errors import InputError
from . import _emit_json, cli


def _when(seconds):
    if seconds is None:
        return ""
    s = int(round(seconds))
    return f"{s // 3600}h{s % 3600 // 60:02d}m" if s >= 3600 else f"{s // 60}m{s % 60:02d}s"


def _line(r):
    """One run's row of the table: name, status, then what is known of it."""
    extra = ""
    if r.get("time") is not None and r.get("t_end"):
        extra = f"t = {r['time']:.4g} / {r['t_end']:.4g} s ({100 * r['time'] / r['t_end']:.0f} %)"
        if r.get("eta_s") is not None:
            extra += f", ETA {_when(r['eta_s'])}"
        if r.get("host"):
            extra += f" on {r['host']}"
    elif r["status"] == "done":
        extra = ", ".join(x for x in (f"{_when(r['wall_time'])} wall" if r.get("wall_time") is not None else "",
                                      f"{r['particles']} particles" if r.get("particles") else "",
                                      f"written {r['written']}" if r.get("written") else "") if x)
    if r["status"] == "failed":
        extra = r.get("error") or ""
    elif r["status"] == "stopped":
        extra = (extra + "; " if extra else "") + "the same command continues it"
    elif r["status"] == "incomplete":
        extra = "no result in the file: the same command runs it again"
    return f"{r['name']:<48s} {r['status']:<10s} {extra}"


@cli.command()
@click.argument("folder", type=click.Path(path_type=Path))
@click.option("--json", "as_json", is_flag=True, help="Print the runs as one JSON object on stdout.")
def status(folder, as_json):
    """The runs in an output folder (an --out of forced-heave, decay or waves): done, running
    (with simulated time and ETA), stopped (resumable), failed (with the error) and incomplete.

    Example: wecpipe status results/fh
    """
    from ..io import records
    if not folder.is_dir():
        raise InputError(f"FOLDER = {str(folder)!r}: not a folder (give an --out folder of an SPH command)")
    runs = records.scan(folder)
    counts = {s: sum(r["status"] == s for r in runs) for s in ("done", "running", "stopped", "failed", "incomplete")}
    if as_json:
        _emit_json({"folder": str(folder), "checked": time.time(), "counts": counts, "runs": runs})
        return
    if not runs:
        click.echo(f"{folder}: no runs")
        return
    for r in runs:
        click.echo(_line(r))
    click.echo(", ".join(f"{n} {s}" for s, n in counts.items() if n) + f" ({len(runs)} runs in {folder})")
