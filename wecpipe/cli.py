"""wecpipe command line. Each command parses options, calls the library in
order and prints or writes what comes back; no physics lives here."""
from __future__ import annotations

import functools
import json
import logging
import sys
from pathlib import Path

import click

from .errors import ConvergenceError, InputError, SimulationError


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


def output_options(f):
    f = click.option("--json", "as_json", is_flag=True, help="Print one JSON object on stdout.")(f)
    f = click.option("--out", type=click.Path(file_okay=False, path_type=Path), default=None,
                     help="Folder for HDF5, CSV and PNG results.")(f)
    f = click.option("-v", "--verbose", is_flag=True, help="More progress output on stderr.")(f)
    return f


def bem_option(f):
    return click.option("--bem-file", type=click.Path(path_type=Path), default=None,
                        help="Import coefficients (Capytaine .nc, or a NEMOH folder / .tec file) instead of solving.")(f)


def _say(msg, as_json):
    click.echo(msg, err=as_json)


def _load(case_path):
    from .cases import load_case
    return load_case(case_path)


def _coeffs(case, bem_file, verbose, as_json):
    from .bem import hydro
    if verbose or bem_file is None:
        from .bem.hydro import cache_path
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
    from .io import to_jsonable
    click.echo(json.dumps(to_jsonable(obj)))


@cli.command()
@case_argument
@click.option("--periods", default=None, help="START:STOP:N [s]: show the coefficients at these periods (cubic spline).")
@click.option("--export", type=click.Path(dir_okay=False, path_type=Path), default=None,
              help="Write the coefficients as a Capytaine-compatible NetCDF file.")
@click.option("--no-cache", is_flag=True, help="Solve again even if cached.")
@bem_option
@output_options
def bem(case, periods, export, no_cache, bem_file, out, as_json, verbose):
    """Solve (or show the cached) heave coefficients A33, B33, Fe, K33.

    Example: wecpipe bem cases/cylinder2.toml --periods 0.8:2.5:10 --json
    """
    import numpy as np
    from .bem import hydro
    from .cases import parse_range
    c = _load(case)
    rng = parse_range(periods, "--periods", unit="s", positive=True) if periods else None
    if no_cache and not bem_file:
        coeffs, info = hydro.bem(c, use_cache=False, progress=verbose)
    else:
        coeffs = _coeffs(c, bem_file, verbose, as_json)
    if rng:
        t = np.linspace(*rng[:2], rng[2])
        w = 2 * np.pi / t
        a, b, fe = coeffs.at(w)
    else:
        w, a, b, fe = coeffs.omega, coeffs.added_mass, coeffs.radiation_damping, coeffs.excitation
    result = {"case": c.name, "omega": w, "period": 2 * np.pi / w, "added_mass": a, "radiation_damping": b,
              "excitation_re": fe.real, "excitation_im": fe.imag,
              "hydrostatic_stiffness": coeffs.hydrostatic_stiffness, "mass": coeffs.mass,
              "source": coeffs.source, "convention": "exp(+i omega t), per unit wave amplitude"}
    if export:
        hydro.write_capytaine(coeffs, export, name=c.name)
        _say(f"wrote {export}", as_json)
    if out:
        from . import io
        io.write_csv(out / f"{c.name}_bem.csv", {"omega [rad/s]": w, "period [s]": 2 * np.pi / w,
                                                 "A33 [kg]": a, "B33 [N s/m]": b,
                                                 "Re Fe [N/m]": fe.real, "Im Fe [N/m]": fe.imag})
        _say(f"wrote {out / f'{c.name}_bem.csv'}", as_json)
    if as_json:
        _emit_json(result)
    else:
        click.echo(f"{c.name}: mass = {coeffs.mass:.6g} kg, K33 = {coeffs.hydrostatic_stiffness:.6g} N/m "
                   f"(source: {coeffs.source})")
        click.echo(f"{'T [s]':>9} {'omega':>9} {'A33 [kg]':>12} {'B33 [Ns/m]':>12} {'|Fe| [N/m]':>12} {'arg Fe [deg]':>12}")
        for i in range(len(w)):
            click.echo(f"{2 * np.pi / w[i]:9.4f} {w[i]:9.4f} {a[i]:12.5g} {b[i]:12.5g} {abs(fe[i]):12.5g} "
                       f"{np.degrees(np.angle(fe[i])):12.3f}")


@cli.command()
@case_argument
@click.option("--height", type=float, default=None, help="Wave height H [m] (default: case waves.height).")
@click.option("--cd", type=float, default=None, help="Drag coefficient (default: case body.drag_coefficient).")
@click.option("--periods", default=None, help="START:STOP:N wave periods [s] (default: from the case).")
@click.option("--b-pto", type=float, default=None, help="Linear PTO damping [N s/m] (default: case pto.damping).")
@click.option("--method", "methods", default="fd", show_default=True, help="fd, td or fd,td.")
@bem_option
@output_options
def rao(case, height, cd, periods, b_pto, methods, bem_file, out, as_json, verbose):
    """Heave RAO |xi|/(H/2) against wave period, for Cd = 0 and the given Cd.

    Example: wecpipe rao cases/cylinder2.toml --height 0.08 --cd 1.5 --periods 0.6:3:60 --out results/rao
    """
    import numpy as np
    from .models import sweeps
    from .cases import parse_range
    c = _load(case)
    h = c.waves.height if height is None else height
    if not h > 0:
        raise InputError(f"--height = {h:g}: must be > 0 [m]")
    b = c.pto.damping if b_pto is None else b_pto
    if b < 0:
        raise InputError(f"--b-pto = {b:g}: must be >= 0 [N s/m]")
    if periods:
        t0, t1, n = parse_range(periods, "--periods", unit="s", positive=True)
    else:
        t0, t1, n = c.waves.rao_period_start, c.waves.rao_period_stop, c.waves.rao_n
    ms = sweeps.parse_methods(methods)
    cds = sweeps.cd_list(c, cd)
    coeffs = _coeffs(c, bem_file, verbose, as_json)
    coeffs.check_band(2 * np.pi / np.array([t0, t1]))
    result = sweeps.rao(c, coeffs, height=h, periods=np.linspace(t0, t1, n), pto_damping=b, cds=cds, methods=ms)
    if out:
        _write_rao(c, result, out, as_json)
    if as_json:
        _emit_json(result)
    else:
        for cv in result["curves"]:
            i = int(np.argmax(cv["rao"]))
            click.echo(f"{cv['method']} Cd = {cv['cd']:g}: peak RAO {cv['rao'][i]:.4g} at T = "
                       f"{result['period'][i]:.4g} s (heave amplitude {cv['amplitude'][i]:.4g} m)")


def _write_rao(c, result, out, as_json):
    from . import io, plots
    stem = out / f"{c.name}_rao"
    cols = {"period [s]": result["period"]}
    for cv in result["curves"]:
        tag = f"{cv['method']}_cd{cv['cd']:g}"
        cols[f"rao_{tag} [-]"] = cv["rao"]
        cols[f"amplitude_{tag} [m]"] = cv["amplitude"]
        cols[f"phase_{tag} [deg]"] = cv["phase_deg"]
    io.write_csv(stem.with_suffix(".csv"), cols)
    io.write_hdf5(stem.with_suffix(".h5"), c, result, units={"period": "s", "amplitude": "m", "phase_deg": "deg",
                                                             "rao": "-", "height": "m", "damping": "N s/m"})
    fig = plots.rao_figure(result)
    io.save_figure(fig, stem.with_suffix(".png"))
    plots.close(fig)
    for ext in (".h5", ".csv", ".png"):
        _say(f"wrote {stem.with_suffix(ext)}", as_json)


@cli.command("power-sweep")
@case_argument
@click.option("--height", type=float, default=None, help="Wave height H [m] (default: case waves.height).")
@click.option("--period", type=float, default=None, help="Wave period T [s] (default: case waves.period).")
@click.option("--pto", type=click.Choice(["linear", "coulomb"]), default=None,
              help="PTO kind (default: case pto.kind).")
@click.option("--cd", type=float, default=None, help="Drag coefficient (default: case body.drag_coefficient).")
@click.option("--range", "rng", default=None,
              help="START:STOP:N of the PTO setting: damping [N s/m] (linear) or force [N] (Coulomb).")
@click.option("--method", "methods", default="fd", show_default=True, help="fd, td or fd,td.")
@bem_option
@output_options
def power_sweep(case, height, period, pto, cd, rng, methods, bem_file, out, as_json, verbose):
    """Mean absorbed power and heave amplitude against PTO damping, with both optima.

    Example: wecpipe power-sweep cases/cylinder2.toml --pto coulomb --range 0:16:161 --out results/p
    """
    import numpy as np
    from .models import sweeps
    from .cases import parse_range
    c = _load(case)
    h = c.waves.height if height is None else height
    t = c.waves.period if period is None else period
    if not h > 0:
        raise InputError(f"--height = {h:g}: must be > 0 [m]")
    if not t > 0:
        raise InputError(f"--period = {t:g}: must be > 0 [s]")
    kind = pto or c.pto.kind
    unit = "N s/m" if kind == "linear" else "N"
    if rng:
        a, b, n = parse_range(rng, "--range", unit=unit)
    elif kind == "linear":
        a, b, n = c.pto.linear_start, c.pto.linear_stop, c.pto.n
    else:
        a, b, n = c.pto.coulomb_start, c.pto.coulomb_stop, c.pto.n
    ms = sweeps.parse_methods(methods)
    cds = sweeps.cd_list(c, cd)
    coeffs = _coeffs(c, bem_file, verbose, as_json)
    coeffs.check_band(2 * np.pi / t)
    result = sweeps.power_sweep(c, coeffs, height=h, period=t, pto=kind, settings=np.linspace(a, b, n),
                                cds=cds, methods=ms)
    if out:
        _write_power(c, result, out, as_json)
    if as_json:
        _emit_json(result)
    else:
        b33 = result["radiation_damping"]
        click.echo(f"{c.name}: {kind} PTO, H = {h:g} m, T = {t:g} s, B33 = {b33:.4g} N s/m")
        for cv in result["curves"]:
            click.echo(f"  {cv['method']} Cd = {cv['cd']:g}: P_max = {cv['power_max']:.4g} W at {cv['damping_opt_argmax']:.4g} {unit}"
                       f" (curve argmax); formula {cv['damping_opt_formula_eq']}: {cv['damping_opt_formula']:.4g} {unit}"
                       f" giving {cv['power_at_formula']:.4g} W")


def _write_power(c, result, out, as_json):
    from . import io, plots
    stem = out / f"{c.name}_power_{result['pto']}"
    unit = result["damping_units"]
    cols = {f"setting [{unit}]": result["damping"]}
    for cv in result["curves"]:
        tag = f"{cv['method']}_cd{cv['cd']:g}"
        cols[f"power_{tag} [W]"] = cv["power"]
        cols[f"amplitude_{tag} [m]"] = cv["amplitude"]
    opt = "; ".join(f"{cv['method']} Cd={cv['cd']:g}: formula {cv['damping_opt_formula']:.6g}, argmax "
                    f"{cv['damping_opt_argmax']:.6g} {unit}" for cv in result["curves"])
    io.write_csv(stem.with_suffix(".csv"), cols, header_comment=f"optima: {opt}")
    io.write_hdf5(stem.with_suffix(".h5"), c, result, units={"damping": unit, "power": "W", "amplitude": "m",
                                                             "height": "m", "period": "s"})
    fig = plots.power_figure(result)
    io.save_figure(fig, stem.with_suffix(".png"))
    plots.close(fig)
    for ext in (".h5", ".csv", ".png"):
        _say(f"wrote {stem.with_suffix(ext)}", as_json)


@cli.command()
@case_argument
@click.option("--height", type=float, default=None, help="Wave height H [m] (default: case waves.height).")
@click.option("--period", type=float, default=None, help="Wave period T [s] (default: case waves.period).")
@click.option("--pto", type=click.Choice(["linear", "coulomb"]), default=None, help="PTO kind (default: case pto.kind).")
@click.option("--b-pto", type=float, default=None,
              help="PTO damping [N s/m] (linear) or Coulomb force [N] (default: case pto.damping).")
@click.option("--cd", type=float, default=None, help="Drag coefficient (default: case body.drag_coefficient).")
@click.option("--periods", "n_periods", type=int, default=None, help="Wave periods simulated (default: case).")
@bem_option
@output_options
def timeseries(case, height, period, pto, b_pto, cd, n_periods, bem_file, out, as_json, verbose):
    """Heave, velocity, PTO force and power against time: linear theory, drag-corrected
    frequency domain and the time-domain model on one plot.

    Example: wecpipe timeseries cases/cylinder2.toml --pto coulomb --b-pto 8 --out results/ts
    """
    import numpy as np
    from .models import timedomain as td
    from .models import sweeps, freqdomain as fd
    c = _load(case)
    h = c.waves.height if height is None else height
    t = c.waves.period if period is None else period
    kind = pto or c.pto.kind
    b = c.pto.damping if b_pto is None else b_pto
    cdv = c.body.drag_coefficient if cd is None else cd
    for name, val, lo in (("--height", h, 0.0), ("--period", t, 0.0)):
        if not val > lo:
            raise InputError(f"{name} = {val:g}: must be > 0")
    if b < 0 or cdv < 0:
        raise InputError(f"--b-pto = {b:g} / --cd = {cdv:g}: must be >= 0")
    if n_periods is not None and n_periods <= c.time_domain.ramp_periods + 2:
        raise InputError(f"--periods = {n_periods}: must exceed time_domain.ramp_periods + 2 = "
                         f"{c.time_domain.ramp_periods + 2}")
    coeffs = _coeffs(c, bem_file, verbose, as_json)
    w = 2 * np.pi / t
    coeffs.check_band(w)
    ts = td.simulate(c, coeffs, w, h, cdv, pto=kind, setting=b, periods=n_periods)
    models = []
    tt = ts.time
    for label, style, cdm in (("linear theory (Cd = 0)", "linear", 0.0), (f"frequency domain, Cd = {cdv:g}", "fd", cdv)):
        hy = sweeps.hydro_at(c, coeffs, np.array([w]), h, cdm)
        sol = (fd.solve_linear(hy, b) if cdm == 0 and kind == "linear" else
               fd.solve_drag(hy, b) if kind == "linear" else fd.solve_coulomb(hy, b))
        xi = sol.xi[0]
        z = np.real(xi * np.exp(1j * w * tt))
        v = np.real(1j * w * xi * np.exp(1j * w * tt))
        f = -b * v if kind == "linear" else -b * np.sign(v)
        models.append({"label": label, "style": style, "time": tt, "heave": z, "velocity": v,
                       "pto_force": f, "power": -f * v, "mean_power": float(sol.power[0])})
    n = td._analysis_periods(c)
    sl = ts.last_periods(n)
    models.append({"label": f"time domain, Cd = {cdv:g}", "style": "td", "time": tt, "heave": ts.heave,
                   "velocity": ts.velocity, "pto_force": ts.pto_force, "power": ts.power,
                   "mean_power": float(np.mean(ts.power[sl])),
                   "latched_fraction": float(np.mean(ts.velocity[sl] == 0.0))})
    result = {"case": c.name, "height": h, "period": t, "pto": kind, "setting": b, "cd": cdv,
              "mean_power": {m["style"]: m["mean_power"] for m in models},
              "heave_amplitude_td": float(abs(td.first_harmonic(ts, ts.heave, n))),
              "latched_fraction_td": models[-1]["latched_fraction"], "added_mass_inf": ts.added_mass_inf}
    if out:
        from . import io, plots
        stem = out / f"{c.name}_timeseries_{kind}"
        series = {"time": tt, "heave": ts.heave, "velocity": ts.velocity, "pto_force": ts.pto_force,
                  "power": ts.power, "excitation": ts.excitation, "radiation": ts.radiation, "drag": ts.drag,
                  "elevation": ts.elevation}
        units = {"time": "s", "heave": "m", "velocity": "m/s", "pto_force": "N", "power": "W", "excitation": "N",
                 "radiation": "N", "drag": "N", "elevation": "m"}
        io.write_hdf5(stem.with_suffix(".h5"), c, result, series=series, units=units)
        io.write_csv(stem.with_suffix(".csv"), {f"{k} [{units[k]}]": v for k, v in series.items()})
        last = tt >= tt[-1] - 3 * t
        view = {"title": f"{c.name}: {kind} PTO {b:g} {'N s/m' if kind == 'linear' else 'N'}, H = {h:g} m, T = {t:g} s",
                "models": [{**m, **{k: np.asarray(m[k])[last] for k in ("time", "heave", "velocity", "pto_force", "power")}}
                           for m in models]}
        fig = plots.timeseries_figure(view)
        io.save_figure(fig, stem.with_suffix(".png"))
        plots.close(fig)
        for ext in (".h5", ".csv", ".png"):
            _say(f"wrote {stem.with_suffix(ext)}", as_json)
    if as_json:
        _emit_json(result)
    else:
        for m in models:
            click.echo(f"{m['label']}: mean power {m['mean_power']:.4g} W")
        click.echo(f"time domain: heave amplitude {result['heave_amplitude_td']:.4g} m, "
                   f"held at rest {100 * result['latched_fraction_td']:.1f} % of the time")


@cli.command()
@click.argument("case", type=click.Path(dir_okay=False, path_type=Path))
@click.option("--out", type=click.Path(file_okay=False, path_type=Path), required=True, help="Output folder.")
@click.option("--no-vtk", is_flag=True, help="Skip the ParaView snapshot files (binary VTU and a PVD collection).")
@click.option("--json", "as_json", is_flag=True, help="Print the run summary as JSON on stdout.")
@click.option("-q", "--quiet", is_flag=True, help="No progress line.")
@click.option("--resume", is_flag=True, help="Continue an interrupted run in OUT from its last snapshot.")
def simulate(case, out, no_vtk, as_json, quiet, resume):
    """Run a general SPH case (tank, water blocks, obstacles, gauges) described in TOML.

    Writes OUT/<name>.h5 (case, meta, gauge series, particle snapshots with vorticity) and
    OUT/vtk/<name>_NNNN.vtu with OUT/vtk/<name>.pvd, which ParaView opens as one animation.

    Example: wecpipe simulate cases/dambreak2d.toml --out results/dambreak2d
    """
    from .sph.simulate import load_sph_case, run_case
    c = load_sph_case(case)

    import time as _t
    t0 = _t.perf_counter()

    def progress(sim, rate, _eta):
        el = _t.perf_counter() - t0
        eta = (c.end_time - sim.time) * el / max(sim.time, 1e-12)
        click.echo(f"\r  t = {sim.time:.4f} / {c.end_time:g} s, {rate:.0f} steps/s, ETA {eta:.0f} s   ",
                   err=True, nl=False)
    path, summary = run_case(c, out, progress=None if quiet else progress, vtk=not no_vtk, resume=resume)
    if not quiet:
        click.echo("", err=True)
    _say(f"wrote {path}", as_json)
    if not no_vtk:
        _say(f"wrote {out / 'vtk'}/{c.name}_*.vtu and {out / 'vtk' / (c.name + '.pvd')}", as_json)
    if as_json:
        _emit_json(summary)
    else:
        click.echo(f"{c.name}: {summary['particles']} particles, {summary['steps']} steps, "
                   f"{summary['wall_time_s']:.1f} s wall, {summary['particle_steps_per_s']:.3g} particle-steps/s")
    if "error" in summary:
        click.echo(f"Error: {summary['error']} (what was written stays in {path}, without /result; "
                   "--resume continues it)", err=True)
        sys.exit(1)


@cli.command("forced-heave")
@case_argument
@click.option("--amplitude", type=float, default=None, help="Heave amplitude a [m] (default: case).")
@click.option("--period", type=float, default=None, help="Forcing period T [s] (default: case).")
@click.option("--dp", type=float, default=None, help="Particle spacing [m].")
@click.option("--d-over-dp", type=float, default=None, help="Resolution D/dp (default: case forced_heave.d_over_dp).")
@click.option("--alpha", type=float, default=None, help="Artificial viscosity of the viscous run (default: case).")
@click.option("--inviscid", is_flag=True, help="alpha = 0: added mass and radiation damping only.")
@click.option("--b33", "b33_source", type=click.Choice(["bem", "inviscid"]), default=None,
              help="B33 used for Cd (docs/method.md [FH-4]): BEM (3D default, as the paper) or an extra inviscid SPH run (2D default).")
@click.option("--periods", "n_periods", type=int, default=None, help="Periods simulated (default: case).")
@click.option("--boundary", type=click.Choice(["mdbc", "dbc"]), default=None, help="Wall treatment (default: case).")
@click.option("--body-refine", type=click.IntRange(1, 4), default=None,
              help="Body particles at spacing dp/K, K = 1-4: a smoother wall (default: case forced_heave.body_refine).")
@click.option("--remesh/--no-remesh", default=None,
              help="Axisymmetric: split and merge fluid rings whose area V/dp^2 leaves [0.6, 1.7] "
                   "(default: case forced_heave.axi_remesh; docs/axisymmetric.md).")
@click.option("--quarter/--full", default=True, show_default=True,
              help="3D: a quarter tank with two symmetry planes (2D: a half); --full: the whole tank.")
@click.option("--dim", type=click.Choice(["2", "3", "axi"]), default=None,
              help="3: the body itself; 2: a rectangular (or circular) section of width D per unit length; "
                   "axi: the body of revolution in the meridian plane (same as --axisymmetric) "
                   "(default: case forced_heave.dim, which defaults to 3).")
@click.option("--axisymmetric", is_flag=True,
              help="Axisymmetric (r, z) SPH (docs/method.md section 5b): a body of revolution at about 2D cost.")
@click.option("--dp-sweep", default=None, help="D1,D2,...: convergence study over these dp [m].")
@click.option("--d-over-dp-sweep", default=None,
              help="N1,N2,...: convergence study over these D/dp (with three or more: Richardson "
                   "extrapolation and GCI band of A33, B33, Cd over the three finest).")
@click.option("--checkpoint-every", type=float, default=None, metavar="SECONDS",
              help="Wall time between checkpoints of a run in progress, with --out (default 600: a crash "
                   "loses at most ten minutes; shorter on a machine that may be stopped without warning).")
@bem_option
@output_options
def forced_heave(case, amplitude, period, dp, d_over_dp, alpha, inviscid, b33_source, n_periods, boundary, body_refine, remesh, quarter,
                 dim, axisymmetric, dp_sweep, d_over_dp_sweep, checkpoint_every, bem_file, out, as_json, verbose):
    """SPH forced-heave test: added mass A33, radiation damping B33 and drag coefficient Cd
    from the Fourier analysis of the fluid force (docs/method.md section 6), with per-period spread.

    Example: wecpipe forced-heave cases/cylinder2.toml --d-over-dp 50 --axisymmetric --out results/fh
    """
    from .forced_heave import study
    if axisymmetric:
        if dim not in (None, "3", "axi"):
            raise InputError(f"--dim = {dim} with --axisymmetric: the axisymmetric model is its own geometry; "
                             "give one of --dim 2 and --axisymmetric")
        dim = "axi"
    study.command(case, amplitude=amplitude, period=period, dp=dp, d_over_dp=d_over_dp, alpha=alpha,
                  inviscid=inviscid, b33_source=b33_source, n_periods=n_periods, boundary=boundary,
                  body_refine=body_refine, remesh=remesh, quarter=quarter, dim=dim, dp_sweep=dp_sweep,
                  d_over_dp_sweep=d_over_dp_sweep, checkpoint_every=checkpoint_every, bem_file=bem_file, out=out,
                  as_json=as_json, verbose=verbose)


@cli.command()
@case_argument
@click.option("--dim", type=click.Choice(["2", "3", "axi"]), default=None,
              help="Geometry as forced-heave's --dim (default: case forced_heave.dim).")
@click.option("--offset", type=float, default=None,
              help="Initial heave above equilibrium [m], rounded to whole dp (default: a quarter of the draft).")
@click.option("--dp", type=float, default=None, help="Particle spacing [m].")
@click.option("--d-over-dp", type=float, default=None, help="Resolution D/dp (default: case forced_heave.d_over_dp).")
@click.option("--periods", "n_periods", type=int, default=6, show_default=True,
              help="Natural periods simulated after the release.")
@click.option("--b-pto", type=float, default=0.0, show_default=True, help="Linear PTO damping [N s/m].")
@click.option("--coulomb", type=float, default=0.0, show_default=True, help="Coulomb PTO friction force [N].")
@click.option("--spring", type=float, default=0.0, show_default=True, help="PTO spring [N/m].")
@click.option("--mass", type=float, default=None, help="Body mass [kg] (default: case body.mass).")
@click.option("--hold", type=float, default=None,
              help="Seconds the body is held at its offset while the water settles (default: a quarter period).")
@click.option("--bem/--no-bem", "use_bem", default=True, show_default=True,
              help="Compare the natural period with 2 pi sqrt((m + A33) / K33) from the BEM (3D and axi).")
@click.option("--checkpoint-every", type=float, default=None, metavar="SECONDS",
              help="Wall time between checkpoints of the run, with --out (default 600).")
@click.option("-q", "--quiet", is_flag=True, help="No progress line.")
@bem_option
@output_options
def decay(case, dim, offset, dp, d_over_dp, n_periods, b_pto, coulomb, spring, mass, hold, use_bem,
          checkpoint_every, quiet, bem_file, out, as_json, verbose):
    """SPH free heave decay of the floating body (docs/floating.md): natural period, linear and
    quadratic damping, and a Cd from the decay; PTO as in the time-domain model.

    Example: wecpipe decay cases/cylinder2.toml --dim axi --out results/decay
    """
    from .floating import command
    command.command(case, dim=dim, offset=offset, d_over_dp=d_over_dp, dp=dp, n_periods=n_periods, b_pto=b_pto,
                    coulomb=coulomb, spring=spring, mass=mass, hold=hold, checkpoint_every=checkpoint_every,
                    use_bem=use_bem, bem_file=bem_file, out=out, as_json=as_json, quiet=quiet)


def _terminate(signum, frame):
    raise KeyboardInterrupt


def main():
    import signal
    # a kill or a batch scheduler's stop is handled as Ctrl-C: a run saves its state first
    signal.signal(signal.SIGTERM, _terminate)
    cli(prog_name="wecpipe")


if __name__ == "__main__":
    main()
