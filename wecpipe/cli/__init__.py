"""wecpipe command line. Each command parses options, calls the library in
order and prints or writes what comes back; no physics lives here. The group and the shared
options live here, the commands in `models` (bem, rao, power-sweep, timeseries) and `sph`
(simulate, forced-heave, decay)."""
from __future__ import annotations

import json
import logging
import sys
import tempfile
from pathlib import Path

import click

from ..errors import ConvergenceError, InputError, SimulationError


class _Group(click.Group):
    """Turns our errors into one-line messages: input errors exit 2, failed solves exit 1."""

    def invoke(self, ctx):
        try:
            return super().invoke(ctx)
        except InputError as exc:
            click.echo(f"Error: {exc}", err=True)
            ctx.exit(2)
        except click.UsageError as exc:
            # a bad option value (a choice, a range, a type): the same one line, without click's
            # usage lines
            click.echo(f"Error: {exc.format_message()}", err=True)
            ctx.exit(2)
        except (ConvergenceError, SimulationError) as exc:
            click.echo(f"Error: {exc}", err=True)
            ctx.exit(1)
        except OSError as exc:   # the file system refused a write mid-run (full, removed, read-only)
            where = f"{exc.filename}: " if exc.filename else ""
            click.echo(f"Error: {where}{exc.strerror or exc}", err=True)
            ctx.exit(1)
        except KeyboardInterrupt:
            click.echo("Interrupted: finished results are on disk, nothing half-written.", err=True)
            ctx.exit(130)


class _StderrHandler(logging.StreamHandler):
    """A log handler that writes to the sys.stderr of the moment (click's test runner swaps it)."""

    def __init__(self):
        super().__init__(sys.stderr)

    @property
    def stream(self):
        return sys.stderr

    @stream.setter
    def stream(self, _value):
        pass


def _log_to_stderr():
    """Keep stdout for --json alone: other libraries' log records go to stderr, warnings and up.

    Capytaine's import puts a handler on the root logger that prints to stdout when the root has
    none, so a BEM solve's mesh warning landed in front of the JSON object (as would any other
    library's warning, matplotlib's on a new machine, say). With a root handler of ours in place
    first, Capytaine leaves the root alone. A process that set up its own logging keeps it."""
    root = logging.getLogger()
    if not root.handlers:
        handler = _StderrHandler()
        handler.setFormatter(logging.Formatter("%(levelname)s (%(name)s): %(message)s"))
        root.addHandler(handler)
        root.setLevel(logging.WARNING)


@click.group(cls=_Group, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(package_name="wecpipe")
def cli():
    """wecpipe: heaving wave-energy converters from BEM, frequency and time domain, and SPH.

    Example: wecpipe power-sweep cases/cylinder2.toml --pto linear --out results/cyl2
    """
    _log_to_stderr()


def case_argument(f):
    return click.argument("case", type=click.Path(dir_okay=False, path_type=Path))(f)


def out_path(ctx, param, value):
    """--out: a folder that exists or can be made; an empty value is refused (it would write into
    the current folder). Nothing is created here: a folder is tried in the nearest existing one."""
    if value is None:
        return None
    if not str(value).strip():
        raise click.BadParameter("an empty path: give the folder for the results", param=param)
    path = Path(value)
    base = next((p for p in (path, *path.parents) if p.exists()), Path("."))
    if not base.is_dir():
        raise click.BadParameter(f"{value!r} cannot be made here: {base} is not a folder", param=param)
    try:
        Path(tempfile.mkdtemp(prefix=".wecpipe-", dir=base)).rmdir()
    except OSError as exc:
        raise click.BadParameter(f"{value!r} cannot be made here: {exc.strerror}", param=param) from None
    return path


def output_options(f):
    f = click.option("--json", "as_json", is_flag=True, help="Print one JSON object on stdout.")(f)
    f = click.option("--out", type=click.Path(file_okay=False), default=None, callback=out_path,
                     help="Folder for HDF5, CSV and PNG results.")(f)
    f = click.option("-v", "--verbose", is_flag=True, help="More progress output on stderr.")(f)
    return f


def sweep_options(f):
    """--workers and --scheduler of a command that runs several independent simulations."""
    f = click.option("--scheduler", default=None, metavar="ADDRESS",
                     help="Run the points on the Dask scheduler at ADDRESS (tcp://host:8786); the case file and "
                          "--out must be on a file system its workers share (docs/scale.md).")(f)
    f = click.option("--workers", default="1", show_default=True, metavar="N|auto",
                     help="Run the points on N local worker processes (auto: one per core), the cores shared "
                          "among them; 1 runs them here one after another.")(f)
    return f


def sweep_settings(workers, scheduler):
    """The runs.SweepSettings of --workers and --scheduler (checked)."""
    from ..runs import SweepSettings, parse_workers
    n = parse_workers(workers)
    if scheduler is not None:
        if not scheduler.strip():
            raise InputError("--scheduler = '': give the scheduler's address, e.g. tcp://host:8786")
        if str(workers).strip() != "1":
            raise InputError(f"--workers = {workers} with --scheduler: the scheduler's cluster has its own "
                             "workers; give one of them")
    return SweepSettings(n, scheduler)


def bem_option(f):
    return click.option("--bem-file", type=click.Path(path_type=Path), default=None,
                        help="Import coefficients (Capytaine .nc, or a NEMOH folder / .tec file) instead of solving.")(f)


def _say(msg, as_json):
    click.echo(msg, err=as_json)


def _load(case_path):
    from ..cases import load_case
    return load_case(case_path)


def _coeffs(case, bem_file, verbose, as_json):
    from ..bem import hydro
    if verbose or bem_file is None:
        from ..bem.hydro import cache_path
        if bem_file is None:
            p = cache_path(case)
            if not p.exists():
                click.echo(f"solving BEM for {case.name} ({case.bem.n_omega} frequencies; cached afterwards)...",
                           err=True)
    coeffs, info = hydro.load_coefficients(case, bem_file, progress=verbose)
    if verbose:
        click.echo(f"BEM coefficients: {info['path']} ({'cached' if info['cached'] else 'solved'})", err=True)
    return coeffs


def _emit_json(obj):
    from ..io import to_jsonable
    click.echo(json.dumps(to_jsonable(obj)))


def _terminate(signum, frame):
    raise KeyboardInterrupt


from . import models, runs, sph  # noqa: E402,F401  (the commands register on the group)


def main():
    import signal
    # a kill or a batch scheduler's stop is handled as Ctrl-C: a run saves its state first
    signal.signal(signal.SIGTERM, _terminate)
    cli(prog_name="wecpipe")


if __name__ == "__main__":
    main()
