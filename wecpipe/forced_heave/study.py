"""`wecpipe forced-heave`: the study of one case over its resolutions (the CLI only parses options).

Each SPH run is written to its own HDF5 file when it finishes (atomically); a
repeated command (a sweep interrupted by Ctrl-C, say) reads the finished runs
back instead of repeating them, keyed by the case hash and the run settings.
A run in progress saves its state to a checkpoint file beside it (OUT/.NAME.checkpoint.h5,
atomically, every store.CHECKPOINT_EVERY seconds or --checkpoint-every, and on Ctrl-C); the repeated command
continues an unfinished run from there. The checkpoint goes once the run's file is written.
"""
from __future__ import annotations

import dataclasses
import json
import math
import os

import click
import numpy as np

from .. import io
from ..casefields import number_list, shown_int
from ..cases import ForcedHeave, Refinement, load_case
from ..errors import InputError, SimulationError
from . import checks, experiment, geometry, output, refined, store
from .analysis import analyse_series
from .output import echo

MAX_PERIODS = 1000   # as the case's forced_heave.periods

# published values of SPEC section 1 (for plots and the note, not used in any computation)
PUBLISHED_CD = {"sphere": 0.78, "cylinder1": 1.65, "cylinder2": 1.50}


def one_run(case, fs, alpha, periods, out, tag, as_json, verbose, checkpoint_every=None, live=True):
    """Run (or read back) one SPH forced-heave run; returns (series dict, from_cache). live: a
    progress line on stderr (not on a sweep's workers, whose output is shown when they finish)."""
    key = store.run_key(case, fs, alpha, periods)
    path = out / f"{case.name}_fh_{tag}.h5" if out else None
    if path is not None:
        cached = store.cached_run(path, key)
        if cached is not None:
            echo(f"  {tag}: finished run found in {path}, not repeated", as_json)
            return cached, None, path
    t_end = periods * 2 * math.pi / fs.omega

    ckpt = store.checkpoint_path(path) if path is not None else None
    # a run that splits and merges rings changes its particle count: the key alone identifies it
    resume = store.load_checkpoint(ckpt, key, None if fs.remesh else fs.particles.n) if ckpt is not None else None
    if resume is not None:
        echo(f"  {tag}: continuing from the checkpoint at t = {resume['time']:.4g} s ({ckpt})", as_json)
    elif ckpt is not None and ckpt.exists():   # another run's (the case or the settings changed)
        echo(f"  {tag}: warning: {ckpt} holds the state of a run with other inputs (the case file or the "
             "settings changed); this run starts from t = 0 and its checkpoints replace that one", as_json)
    t_start = resume["time"] if resume is not None else 0.0   # the ETA counts from here

    from ..io.progress import RunProgress
    bar = RunProgress(t_end, t_start, label=tag)
    live_progress = bar if live else None
    if path is not None:   # its progress beside the result, for `wecpipe status`
        from ..io import records as run_store
        inputs = {"case": case.name, "dim": fs.dim_label, "dp": fs.dp, "d_over_dp": case.body.diameter / fs.dp,
                  "amplitude": fs.amplitude, "period": 2 * math.pi / fs.omega, "alpha": alpha, "periods": periods}
        live_progress = run_store.heartbeat(path, t_end, inputs, inner=live_progress)
    fs_run = dataclasses.replace(fs, settings=dataclasses.replace(fs.settings, alpha=store.applied_alpha(case, alpha)))
    saver = (lambda st: store.save_checkpoint(ckpt, key, st)) if ckpt is not None else None
    try:
        r = experiment.run(fs_run, periods, progress=live_progress, resume=resume, checkpoint=saver,
                           checkpoint_every=store.CHECKPOINT_EVERY if checkpoint_every is None else checkpoint_every)
    except RuntimeError as exc:
        bar.finish()
        kept = f"; the last checkpoint stays in {ckpt}" if ckpt is not None and ckpt.exists() else ""
        if path is not None:
            run_store.mark_failed(path, exc, inputs)
        raise SimulationError(f"{tag}: {exc}; no result was written for this run{kept}"
                              + (" (earlier runs of a sweep stay)" if out else "")) from None
    bar.finish()
    if r.interrupted:
        if ckpt is not None:
            echo(f"  {tag}: stopped at t = {r.time[-1] if len(r.time) else 0.0:.4g} s; the state is saved in {ckpt} "
                 "and the same command continues from it", as_json)
        raise KeyboardInterrupt
    series = {"time": r.time, "force": r.force, "heave": r.heave, "velocity": r.velocity,
              "wall_time": r.wall_time, "steps": r.steps, "area_range": tuple(r.area_range),
              "split": r.split, "merged": r.merged, "particles_end": r.particles_end}
    if fs.axisymmetric and not 0.5 <= r.area_range[0] <= r.area_range[1] <= 2.0:
        echo(f"  {tag}: warning: fluid particle areas V/dp^2 reached [{r.area_range[0]:.2f}, {r.area_range[1]:.2f}], "
             "outside [0.5, 2] (radial drift of rings, docs/method.md section 5b): results near the axis are suspect"
              + ("" if fs.remesh else "; --remesh splits and merges rings to hold them in the band"), as_json)
    return series, r.snapshot, path




def point_tag(case, fs):
    """_a{a}_T{T} for an amplitude or period other than the case's forced_heave ones, so that a run
    at another amplitude or period never takes the file of the case's own."""
    fh = case.forced_heave
    t = 2 * math.pi / fs.omega
    return ((f"_a{fs.amplitude:g}" if not math.isclose(fs.amplitude, fh.amplitude, rel_tol=1e-9) else "")
            + (f"_T{t:g}" if not math.isclose(t, fh.period, rel_tol=1e-9) else ""))


def _announce(case, fs, periods, b33_bem, as_json):
    """The point's set-up line and its warnings (lattice offsets, experimental mode, a short
    damping zone, a low sound speed); returns the tank's return times."""
    d_dp = case.body.diameter / fs.dp
    kind = ("axisymmetric (r, z)" if fs.axisymmetric else
            f"{fs.dim}D {'quarter' if fs.quarter and fs.dim == 3 else ('half' if fs.quarter else 'full')}")
    echo(f"{case.name}: a = {fs.amplitude:g} m, T = {2 * math.pi / fs.omega:.4g} s (KC {fs.kc:.3g}), {kind} tank, "
         f"dp = {fs.dp:.4g} m (D/dp = {d_dp:.3g}), {fs.counts['total']} particles "
         f"({fs.counts['fluid']} fluid, {fs.counts['body']} body); tank {'radius' if fs.axisymmetric else 'half-width'} "
         f"{fs.half_width:.3g} m "
         f"(wavelength {fs.wavelength:.3g} m), depth {fs.depth:.3g} m; body volume on the lattice "
         f"{fs.body_volume:.4g} vs exact {fs.body_volume_exact:.4g} "
         f"({100 * (fs.body_volume / fs.body_volume_exact - 1):+.1f} %)", as_json)
    if fs.refinement:
        echo("  " + refined.describe(fs), as_json)
        echo("  warning: two resolution levels are experimental (docs/refinement.md): on cylinder2's "
             "axisymmetric run at D/dp 24 B33 came within 1 % and A33 within 5 % of the uniform fine run, "
             "but at D/dp 50 Cd came 18 % high with seven times the per-period spread (5 % high with an "
             "overlap band, the MLS velocity and no shift); a wave that "
             "crosses the box's edges is carried less well than on one level", as_json)
        if fs.refinement.get("overlap", 0.0) > 0 and fs.refinement["shift"] > 0:
            echo("  warning: an overlap band with the passive shifting on (refinement.shift > 0) drained the fine "
                 "level out of the box in cylinder2's axisymmetric run; with shift = 0 it ran through "
                 "(docs/refinement.md, 'An overlap band')", as_json)
    bad = {k: v for k, v in fs.offsets.items() if v > 0.25}
    if bad:
        what = " and ".join(f"its {k} {v:.2f} dp" for k, v in bad.items())
        echo(f"  warning: the body is off the lattice: {what} from midway between lattice lines (0 is "
             "aligned, 0.5 puts fluid on the surface; whole R/dp, (depth - draft)/dp and depth/dp align them): "
             "A33, B33 and Cd carry that offset (docs/forced-heave.md, 'Resolution')", as_json)
    if fs.cleared:
        echo(f"  {fs.cleared} fluid lattice points on a flat face of the body left out (they would start among "
             "the finer body's particles; docs/validation.md, 'Wall roughness')", as_json)
    if fs.axisymmetric:
        echo("  warning: the axisymmetric mode is experimental (docs/axisymmetric.md): checked on the "
             "inviscid hemisphere (A33, B33 within 2 % of Capytaine at D/dp = 50) and on cylinder2, whose Cd "
             "converged at order about 2 to 1.20 +- 0.05, with D/dp = 50 about 7 % above the limit "
             "(the default tank's differs from the earlier tank's by 0.01 at D/dp = 50, 0.02 at 40, 0.04 at 30; cylinder1's, at KC 0.57, "
             "moved by a third with the tank: not yet converged; docs/validation.md, 'Tank size'); particle areas drift "
             "without --remesh; --d-over-dp-sweep estimates the discretisation error of your body's Cd; "
             "cases/cylinder2_axi.toml's [forced_heave] runs D/dp = 50 in about a third of the steps, for bodies "
             "whose Cd outweighs the radiation damping (docs/axisymmetric.md, 'A Cd in under an hour')", as_json)
    back = geometry.return_times(fs, case.body.radius)
    zone_wl = fs.damping_length / fs.wavelength
    share = checks.radiation_share(case, fs, b33_bem)   # weighs both the short zone and a low c0
    if zone_wl < 0.99 and back["zone"] < periods:
        how = ("" if share is None else
               f"; how far it moves Cd scales with B33 (BEM) over the drag's equivalent linear damping "
               f"(4/3 pi) rho Cd_case A omega a, here {share:.2g}: with half a wavelength cylinder2's Cd (0.17) "
               "moved by 0.01 to 0.04, cylinder1's (1.7) by a third")
        echo(f"  warning: the damping zone is {zone_wl:.2g} wavelengths long: the part of the radiated wave it "
             f"reflects is back at the body after {back['zone']:.1f} periods, within the {periods} simulated, and "
             f"moves the analysed force{how}; "
             "forced_heave.damping_wavelengths >= 1 is the default (docs/validation.md, 'Tank size')", as_json)
    slow = checks.sound_speed_warning(case, fs)
    if slow:
        echo("  warning: " + slow, as_json)
    radiating = checks.low_c0_radiation_warning(case, share)
    if radiating:
        echo("  warning: " + radiating, as_json)
    return back


def _run_point(case, fs, *, visc_alpha, b33_source, bem_at, periods, n_analysis, out, as_json, verbose,
               checkpoint_every, live=True):
    """One forced-heave point (one resolution, amplitude and period): its runs, analysis and files."""
    a33_bem, b33_bem = bem_at.get(round(fs.omega, 12), (None, None))
    d_dp = case.body.diameter / fs.dp
    back = _announce(case, fs, periods, b33_bem, as_json)
    tag = (f"axi_dodp{d_dp:.4g}" if fs.axisymmetric else f"{fs.dim}d_dodp{d_dp:.4g}_{'q' if fs.quarter else 'f'}")
    if fs.body_refine != ForcedHeave.body_refine:   # a body lattice other than the default's
        tag += f"_body{fs.body_refine}"
    if fs.remesh:
        tag += "_remesh"
    if fs.settings.boundary != ForcedHeave.boundary:   # DBC beside mDBC: two files, not one overwritten
        tag += f"_{fs.settings.boundary}"
    if fs.refinement:   # two levels: the coarse level's D/dp
        tag += f"_coarse{fs.refinement['d_over_dp_coarse']:.4g}"
        if fs.refinement.get("overlap", 0.0) > 0:   # the band's runs beside those without it
            tag += f"_ov{fs.refinement['overlap']:g}"
    point = point_tag(case, fs)
    tag += point
    main_tag = tag + ("_inviscid" if visc_alpha == 0 else f"_alpha{visc_alpha:g}")
    series, snap, path = one_run(case, fs, visc_alpha, periods, out, main_tag, as_json, verbose,
                                  checkpoint_every, live)
    b33_for_cd = None
    inv_series = None
    if visc_alpha > 0:
        if b33_source == "bem":
            b33_for_cd = b33_bem
        else:
            inv_series, _, inv_path = one_run(case, fs, 0.0, periods, out, tag + "_inviscid", as_json, verbose,
                                              checkpoint_every, live)
            fit_inv, co_inv = analyse_series(case, fs, inv_series, n_analysis, None)
            b33_for_cd = co_inv.radiation_damping
            if out:
                output.write_run(case, fs, inv_series, None, co_inv, fit_inv,
                           0.0, periods, n_analysis, None, out, tag + "_inviscid", as_json, a33_bem, b33_bem)
    fit, co = analyse_series(case, fs, series, n_analysis, b33_for_cd)
    row = {"case": case.name, "amplitude": fs.amplitude, "period": 2 * math.pi / fs.omega, "dp": fs.dp,
           "point_tag": point,
           "d_over_dp": d_dp, "dim": fs.dim_label, "quarter": fs.quarter,
           "axisymmetric": fs.axisymmetric, "alpha": visc_alpha,
           "added_mass": co.added_mass, "radiation_damping": co.radiation_damping,
           "drag_coefficient": co.drag_coefficient, "b33_for_cd": b33_for_cd,
           "b33_source": b33_source if visc_alpha > 0 else None,
           "kc": fs.kc, "spread": co.spread,
           "per_period": co.per_period, "particles": fs.counts["total"], "wall_time_s": series["wall_time"],
           "steps": series["steps"], "periods": periods, "analysis_periods": n_analysis,
           "particle_area_range": list(series["area_range"]),
           "body_volume": fs.body_volume, "body_volume_exact": fs.body_volume_exact,
           "tank": {"half_width": fs.half_width, "depth": fs.depth, "wavelength": fs.wavelength,
                    "damping_length": fs.damping_length, "return_periods": back},
           "lattice_offsets": fs.offsets, "fluid_left_out": fs.cleared, "wall_force": fs.settings.wall_force,
           "body_refine": fs.body_refine, "remesh": fs.remesh, "refinement": fs.refinement or None,
           "axis_alpha": fs.settings.axis_alpha if fs.axisymmetric else None,
           "c0": fs.settings.c0, "delta": fs.settings.delta,
           "alpha_applied": store.applied_alpha(case, visc_alpha),
           "rings_split": series["split"], "rings_merged": series["merged"],
           "particles_end": series["particles_end"],
           "bem_added_mass": a33_bem, "bem_radiation_damping": b33_bem,
           # the published Cd is the 3D body's: a 2D section's Cd is another quantity
           "published_cd": PUBLISHED_CD.get(case.name) if fs.three_dimensional_force else None}
    if inv_series is not None:
        row["inviscid"] = {"added_mass": co_inv.added_mass, "radiation_damping": co_inv.radiation_damping,
                           "spread": co_inv.spread, "wall_time_s": inv_series["wall_time"]}
    if out:
        # where the run's series lie, for scripts that chain this command through its JSON
        row["files"] = {"hdf5": str(path), "csv": str(path.with_suffix(".csv"))}
        output.write_run(case, fs, series, snap, co, fit, visc_alpha, periods, n_analysis, row, out, main_tag, as_json,
                   a33_bem, b33_bem)
    if not as_json:
        cd = "" if co.drag_coefficient is None else (
            f", Cd = {co.drag_coefficient:.4g} +- {co.spread['drag_coefficient']:.2g} (B33 from {b33_source} "
            f"= {b33_for_cd:.4g} N s/m)")
        unit = "" if fs.three_dimensional_force else " per m"
        click.echo(f"  A33 = {co.added_mass:.4g} +- {co.spread['added_mass']:.2g} kg{unit}, "
                   f"B33 = {co.radiation_damping:.4g} +- {co.spread['radiation_damping']:.2g} N s/m{unit}{cd}, "
                   f"KC = {row['kc']:.3g}; {series['wall_time']:.0f} s wall")
        if a33_bem is not None:
            click.echo(f"  BEM: A33 = {a33_bem:.4g} kg, B33 = {b33_bem:.4g} N s/m")
    return row


def _point_task(case_path, setup_kw, run_kw):
    """One point of a sweep on a Dask worker: the case read and the point set up there (the same
    deterministic set-up as here), then run as _run_point, without the live progress line."""
    case = load_case(case_path)
    return _run_point(case, refined.setup(case, **setup_kw), **{**run_kw, "live": False})


def _run_all(case_path, case, setups, run_kw, sweep):
    """Every point of the study (sweep: runs.SweepSettings), in order; the rows of those that
    finished, and a SimulationError naming the others once the rows' files are written."""
    from .. import runs
    from ..io import records
    points = []
    for kw, fs in setups:
        label = f"D/dp {case.body.diameter / fs.dp:.4g}{point_tag(case, fs)}"
        cost = fs.counts["total"] * run_kw["periods"] * 2 * math.pi / fs.omega / fs.dp   # particles x steps, dt ~ dp
        if sweep.in_process:
            points.append(runs.Point(label, _run_point, (case, fs), run_kw, cost=cost))
        else:
            points.append(runs.Point(label, _point_task, (os.path.abspath(case_path), kw, run_kw), cost=cost))
    outcomes = runs.run_points(points, workers=sweep.workers, scheduler=sweep.scheduler,
                               watch=(lambda: records.running_lines(run_kw["out"])) if run_kw["out"] else None)
    failed = [o for o in outcomes if not o.ok]
    error = None
    if failed:
        error = SimulationError(f"{len(failed)} of {len(outcomes)} points failed ("
                                + "; ".join(f"{o.label}: {o.error}" for o in failed) + ")"
                                + ("; the others' results are written" if len(failed) < len(outcomes) else ""))
    return [o.value for o in outcomes if o.ok], error


def command(case_path, *, amplitude, period, dp, d_over_dp, alpha, inviscid, b33_source, n_periods, boundary,
            body_refine=None, remesh=None, checkpoint_every=None, amplitudes=None, forcing_periods=None,
            quarter, dim, dp_sweep, d_over_dp_sweep, bem_file, out, as_json, verbose, sweep=None, refine=None,
            quiet=False):
    case = load_case(case_path)
    # two levels: --refine / --no-refine, else the case's [refinement] (its settings either way)
    refinement = case.refinement if refine is None else ((case.refinement or Refinement()) if refine else None)
    fh = case.forced_heave
    for many, many_v, one, one_v in (("--amplitudes", amplitudes, "--amplitude", amplitude),
                                     ("--forcing-periods", forcing_periods, "--period", period)):
        if many_v is not None and one_v is not None:
            raise InputError(f"{many} and {one}: give one of them, not both")
    amps = number_list(amplitudes, "--amplitudes") if amplitudes is not None else [amplitude]
    pers = number_list(forcing_periods, "--forcing-periods") if forcing_periods is not None else [period]
    # several amplitudes or periods: a Cd(KC) table study when viscous; inviscid, the added mass
    # and radiation damping at each point (against frequency, beside BEM), with no table
    table = not inviscid and (amplitudes is not None or forcing_periods is not None)
    # the geometry: --dim / --axisymmetric, else the case's forced_heave.dim ("2", "3" or "axi")
    dim = fh.dim if dim is None else dim
    dim = dim if dim == "axi" else int(dim)
    periods, n_analysis = _check_options(fh, dim=dim, dp=dp, d_over_dp=d_over_dp, alpha=alpha, n_periods=n_periods,
                                         remesh=remesh, checkpoint_every=checkpoint_every, out=out)
    resolutions = _resolutions(fh, dp, d_over_dp, dp_sweep, d_over_dp_sweep)
    visc_alpha = 0.0 if inviscid else (fh.alpha if alpha is None else alpha)
    if b33_source is None:
        b33_source = "inviscid" if dim == 2 else "bem"
    if dim == 2 and b33_source == "bem" and not inviscid:
        raise InputError("--b33 = bem: BEM coefficients are three-dimensional; a 2D section needs --b33 inviscid")
    # validate every point before running any (nothing half-done on bad input)
    setups = []
    for a in amps:
        for t in pers:
            for kind, v in resolutions:
                kw = dict(dim=dim, quarter=quarter, amplitude=a, period=t, boundary=boundary,
                          body_refine=body_refine, remesh=remesh, refinement=refinement,
                          **({"dp": v} if kind == "dp" else {"d_over_dp": v}))
                setups.append((kw, refined.setup(case, **kw)))
    bem_at = _bem_at(case, [fs for _, fs in setups], dim, bem_file, needed=b33_source == "bem" and not inviscid)
    run_kw = dict(visc_alpha=visc_alpha, b33_source=b33_source, bem_at=bem_at, periods=periods,
                  n_analysis=n_analysis, out=out, as_json=as_json, verbose=verbose, checkpoint_every=checkpoint_every,
                  live=not quiet)
    from ..runs import SweepSettings
    rows, failed = _run_all(case_path, case, setups, run_kw, sweep or SweepSettings())
    if not rows:
        raise failed
    per = "" if setups[0][1].three_dimensional_force else " per m"
    if n_analysis < fh.analysis_periods:
        echo(f"warning: {periods} periods simulated: the analysis takes the last {n_analysis} (the case's "
             f"forced_heave.analysis_periods = {fh.analysis_periods}; the first period is the ramp)"
             + ("; with one period there is no per-period spread (shown as 0)" if n_analysis == 1 else ""), as_json)
    table_line = _command_line(amplitudes, forcing_periods, resolutions, dim) if table else None
    _report(case_path, case, rows, per, bem_at, table_line, out, as_json,
            listed=amplitudes is not None or forcing_periods is not None)
    if failed:
        raise failed


def _check_options(fh, *, dim, dp, d_over_dp, alpha, n_periods, remesh, checkpoint_every, out):
    """The options that do not depend on one another's values; returns (periods, analysis periods)."""
    if dp is not None and d_over_dp is not None:
        raise InputError("--dp and --d-over-dp: give one of them, not both")
    if checkpoint_every is not None and not (math.isfinite(checkpoint_every) and checkpoint_every >= 1.0):
        raise InputError(f"--checkpoint-every = {checkpoint_every:g}: must be a number of seconds >= 1")
    if checkpoint_every is not None and out is None:
        raise InputError(f"--checkpoint-every = {checkpoint_every:g} without --out: a run saves its state only "
                         "in its output folder; add --out DIR")
    if remesh and dim != "axi":
        raise InputError(f"--remesh with --dim {dim}: splitting and merging of rings is for --axisymmetric only "
                         "(2D and 3D particles keep their area)")
    for option, v in (("--dp", dp), ("--d-over-dp", d_over_dp)):
        if v is not None and not v > 0:   # also catches NaN
            raise InputError(f"{option} = {v:g}: must be > 0")
    if alpha is not None and not 0 <= alpha <= 1:
        raise InputError(f"--alpha = {alpha:g}: must be in [0, 1]")
    periods = fh.periods if n_periods is None else n_periods
    if not 2 <= periods <= MAX_PERIODS:
        raise InputError(f"--periods = {shown_int(periods)}: must be from 2 (the first period is the ramp) to {MAX_PERIODS}")
    return periods, min(fh.analysis_periods, periods - 1)


def _resolutions(fh, dp, d_over_dp, dp_sweep, d_over_dp_sweep):
    """The study's resolutions as ("dp" | "d_over_dp", value) pairs, from the options or the case."""
    if dp_sweep is not None and d_over_dp_sweep is not None:
        raise InputError("--dp-sweep and --d-over-dp-sweep: give one of them, not both")
    if dp_sweep is not None:
        return [("dp", v) for v in number_list(dp_sweep, "--dp-sweep")]
    if d_over_dp_sweep is not None:
        return [("d_over_dp", v) for v in number_list(d_over_dp_sweep, "--d-over-dp-sweep")]
    if dp is not None:
        return [("dp", dp)]
    return [("d_over_dp", d_over_dp if d_over_dp is not None else fh.d_over_dp)]


def _report(case_path, case, rows, per, bem_at, table_line, out, as_json, listed=False):
    """The study's summary: a Richardson ladder (lines, figure, JSON) per amplitude and period,
    the Cd(KC) table of an amplitude study (table_line: its options, None otherwise), and the
    JSON document on stdout with --json: one run's row, or {"runs": [...]} for a ladder or a list
    of points (listed: --amplitudes or --forcing-periods given)."""
    groups = {}
    for r in rows:   # one resolution ladder per amplitude and period
        groups.setdefault((r["amplitude"], r["period"]), []).append(r)
    ladders = {}
    for (a, t), grp in groups.items():
        if len(groups) > 1 and len(grp) > 1:
            echo(f"{case.name}: a = {a:g} m, T = {t:g} s:", as_json)
        ladders[(a, t)] = output.richardson_lines(grp, case.body.diameter, per, as_json)
        if out and len(grp) > 1:
            _write_ladder(case, grp, ladders[(a, t)], bem_at, out, "" if len(groups) == 1 else grp[0]["point_tag"],
                          as_json)
    drag_table = None
    if table_line is not None:
        from . import dragtable
        drag_table = dragtable.report(case, groups, ladders, out, as_json, command_line=table_line,
                                      case_dir=os.path.dirname(os.path.abspath(case_path)))
    if not as_json:
        return
    if len(rows) == 1 and not listed:
        doc = rows[0]
    else:
        doc = {"runs": rows}
        rich = ladders[next(iter(ladders))] if len(ladders) == 1 else None
        if rich:
            doc["richardson"] = rich
        if drag_table is not None:
            doc["drag_table"] = drag_table
    click.echo(json.dumps(io.to_jsonable(doc)))


def _bem_at(case, setups, dim, bem_file, needed):
    """BEM A33 and B33 at each forcing frequency of the study ({round(omega, 12): (A33, B33)}); empty in 2D."""
    if dim == 2:   # the BEM is 3D: a 2D section has no BEM reference
        return {}
    from ..bem import hydro
    coeffs, _ = hydro.load_coefficients(case, bem_file)
    out = {}
    for w in sorted({round(fs.omega, 12) for fs in setups}):
        try:
            a33, b33, _fe = coeffs.at(np.array([w]))
        except InputError:
            if needed:
                raise
            continue
        out[w] = (float(a33[0]), float(b33[0]))
    return out


def _write_ladder(case, rows, extrapolation, bem_at, out, suffix, as_json):
    """The convergence figure and JSON of one resolution ladder."""
    from .. import plots
    a33_bem, b33_bem = bem_at.get(round(2 * math.pi / rows[0]["period"], 12), (None, None))
    fig = plots.convergence_figure(rows, {"added_mass": a33_bem, "radiation_damping": b33_bem,
                                          "drag_coefficient": rows[0]["published_cd"]},
                                   {k: v["extrapolated"] for k, v in (extrapolation or {}).items()})
    p = out / f"{case.name}_fh{suffix}_convergence.png"
    io.save_figure(fig, p)
    plots.close(fig)
    io.write_json(p.with_suffix(".json"), {"runs": rows, **({"richardson": extrapolation} if extrapolation else {})})
    echo(f"wrote {p}", as_json)
    echo(f"wrote {p.with_suffix('.json')}", as_json)


def _command_line(amplitudes, forcing_periods, resolutions, dim):
    """The study's options, for the table file's header."""
    parts = [f"--dim {dim}"]
    if amplitudes:
        parts.append(f"--amplitudes {amplitudes}")
    if forcing_periods:
        parts.append(f"--forcing-periods {forcing_periods}")
    parts.append(", ".join(f"{k.replace('_', '/')} {v:g}" for k, v in resolutions))
    return " ".join(parts)
