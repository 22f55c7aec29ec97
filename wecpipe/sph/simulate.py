"""General SPH cases for ``wecpipe simulate``: TOML -> particles -> run -> HDF5 (+ VTU for ParaView).

Schema (SI units; see docs/cases.md):

    name = "dambreak2d"
    [solver]   dim, dp, coefh, coefsound, reference_depth, alpha, delta, diffusion, cfl, boundary,
               wall_force (mDBC: "normal" or "pair"), list_skin
    [run]      end_time, output_interval, gauge_interval
    [tank]     length (x), width (y, 3D), height (z): a box of walls, open at the top
    [[fluid]]  lo = [x, y, z], hi = [x, y, z]: water blocks (their top is the still level)
    [[obstacle]] lo, hi: solid boxes of wall particles
    [[gauge]]  name, kind = "pressure" | "elevation", position = [x, y, z]
"""
from __future__ import annotations

import math
import os
import tomllib
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .. import _core, sph
from ..io import particles as particles_io
from ..io import runstate
from ..casefields import MAX_PARTICLES, CaseError, _Section, finite_number, read_case_text, table_list
from ..errors import check_name


@dataclass(frozen=True)
class SphCase:
    name: str
    path: str
    text: str
    settings: sph.SolverSettings
    end_time: float
    output_interval: float
    gauge_interval: float
    tank: tuple
    fluids: tuple
    obstacles: tuple
    gauges: tuple
    surface: float

    @property
    def hash(self):
        import hashlib
        return hashlib.sha256(self.text.encode()).hexdigest()[:16]

    @property
    def content_hash(self):
        """The hash of what the case file says, not how: comments, spacing and key order drop out,
        so a run resumes after a comment was added."""
        import hashlib
        import json
        doc = json.dumps(tomllib.loads(self.text), sort_keys=True, default=str)
        return hashlib.sha256(doc.encode()).hexdigest()[:16]


def _box(fname, prefix, i, item, dim, tank):
    if not isinstance(item, dict):
        raise CaseError(f"{fname}: {prefix}[{i}] must be a table with lo and hi")
    out = []
    for key in ("lo", "hi"):
        v = item.get(key)
        if not (isinstance(v, list) and len(v) == 3 and all(finite_number(x) for x in v)):
            raise CaseError(f"{fname}: {prefix}[{i}].{key} = {v!r}: must be [x, y, z], three finite numbers in m")
        out.append([float(x) for x in v])
    extra = set(item) - {"lo", "hi"}
    if extra:
        k = sorted(extra)[0]
        raise CaseError(f"{fname}: {prefix}[{i}].{k} = {item[k]!r}: unknown key (allowed: hi, lo)")
    lo, hi = out
    for d in range(3):
        if dim == 2 and d == 1:
            continue
        if not hi[d] > lo[d]:
            raise CaseError(f"{fname}: {prefix}[{i}].hi = {hi}: must exceed lo = {lo} on every axis")
        if lo[d] < 0 or hi[d] > tank[d] + 1e-12:
            raise CaseError(f"{fname}: {prefix}[{i}] = {lo}..{hi}: must lie inside the tank [0, {tank}] m")
    return tuple(lo), tuple(hi)


def parse_sph_case(text: str, fname: str = "<case>") -> SphCase:
    try:
        raw = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise CaseError(f"{fname}: not valid TOML: {exc}") from None
    allowed = {"name", "solver", "run", "tank", "fluid", "obstacle", "gauge"}
    for k in raw:
        if k not in allowed:
            raise CaseError(f"{fname}: {k} = {raw[k]!r}: unknown key (allowed: {', '.join(sorted(allowed))})")
    name = check_name(raw.get("name", Path(fname).stem), f"{fname}: name")
    s = _Section(fname, "solver", raw.get("solver"))
    dim = int(s.choice("dim", 2, (2, 3)))
    dp = s.number("dp", gt=0, unit="m", required=True)
    coefh = s.number("coefh", 1.0, ge=0.8, le=2.0)
    coefsound = s.number("coefsound", 20.0, ge=5, le=100)   # as forced_heave.coefsound (cases.py)
    ref_depth = s.number("reference_depth", None, gt=0, unit="m")
    alpha = s.number("alpha", 0.01, ge=0, le=1)
    delta = s.number("delta", 0.1, ge=0, le=1)
    diffusion = s.choice("diffusion", "fourtakas", tuple(sph.DIFFUSION))
    cfl = s.number("cfl", 0.2, gt=0, le=0.5)
    boundary = s.choice("boundary", "dbc", ("dbc", "mdbc"))
    wall_force = s.choice("wall_force", sph.SolverSettings.wall_force, tuple(sph.WALL_FORCE))
    if s.table.get("list_skin", "auto") == "auto":
        s.used.add("list_skin")
        skin = "auto"
    else:
        try:
            skin = s.number("list_skin", None, ge=0, le=1)
        except CaseError as e:
            raise CaseError(f'{e} (or "auto", the default)') from None
    s.finish()
    s = _Section(fname, "run", raw.get("run"))
    end_time = s.number("end_time", gt=0, unit="s", required=True)
    out_dt = s.number("output_interval", end_time / 10, gt=0, unit="s")
    gauge_dt = s.number("gauge_interval", out_dt / 10, gt=0, unit="s")
    s.finish()
    s = _Section(fname, "tank", raw.get("tank"))
    length = s.number("length", gt=0, unit="m", required=True)
    width = s.number("width", 0.0 if dim == 2 else None, ge=0, unit="m", required=dim == 3)
    height = s.number("height", gt=0, unit="m", required=True)
    s.finish()
    if dim == 3 and not width > 0:
        raise CaseError(f"{fname}: tank.width = {width!r}: must be > 0 [m] in 3D")
    tank = (length, width, height)
    for d, nm in ((0, "length"), (2, "height")) + (((1, "width"),) if dim == 3 else ()):
        if tank[d] / dp < 4:
            raise CaseError(f"{fname}: tank.{nm} = {tank[d]:g}: fewer than 4 particles of dp = {dp:g} m across")
    n_est = math.prod(tank[d] / dp for d in ((0, 2) if dim == 2 else (0, 1, 2)))   # the tank's lattice
    if n_est > MAX_PARTICLES:
        raise CaseError(f"{fname}: the tank {' x '.join(f'{x:.3g}' for x in tank if x)} m at dp = {dp:g} m holds "
                        f"about {n_est:.3g} particle places: more than {MAX_PARTICLES:.0e} (about 3 GB); "
                        "coarsen solver.dp or shrink the tank")
    fl = raw.get("fluid", [])
    if not isinstance(fl, list) or not fl:
        raise CaseError(f"{fname}: [[fluid]] is missing: at least one water block (lo, hi) is required")
    fluids = tuple(_box(fname, "fluid", i, it, dim, tank) for i, it in enumerate(fl))
    obstacles = tuple(_box(fname, "obstacle", i, it, dim, tank) for i, it in enumerate(table_list(fname, raw, "obstacle")))
    gauges = []
    for i, g in enumerate(table_list(fname, raw, "gauge")):
        gs = _Section(fname, f"gauge[{i}]", g)
        gname = gs.table.get("name", f"gauge{i}")
        gs.used.add("name")
        kind = gs.choice("kind", "pressure", ("pressure", "elevation"))
        pos = gs.table.get("position")
        gs.used.add("position")
        if not (isinstance(pos, list) and len(pos) == 3 and all(finite_number(x) for x in pos)):
            raise CaseError(f"{fname}: gauge[{i}].position = {pos!r}: must be [x, y, z], three finite numbers in m")
        check_name(gname, f"{fname}: gauge[{i}].name")
        if gname == "time" or gname in {g[0] for g in gauges}:
            raise CaseError(f"{fname}: gauge[{i}].name = {gname!r}: must be unique and not 'time' "
                            "(it names a series of the output)")
        gs.finish()
        gauges.append((str(gname), kind, tuple(float(x) for x in pos)))
    surface = max(f[1][2] for f in fluids)
    ref = ref_depth if ref_depth else surface
    settings = sph.SolverSettings(dim=dim, dp=dp, c0=coefsound * math.sqrt(9.81 * ref), coefh=coefh, alpha=alpha,
                                  delta=delta, diffusion=diffusion, boundary=boundary, cfl=cfl, lo=(0.0, 0.0, 0.0),
                                  hi=(length, width, height), list_skin=skin, wall_force=wall_force)
    return SphCase(name, fname, text, settings, end_time, out_dt, gauge_dt, tank, fluids, obstacles, tuple(gauges),
                   surface)


def load_sph_case(path) -> SphCase:
    p = Path(path)
    return parse_sph_case(read_case_text(p), p.name)


def build_particles(case: SphCase) -> sph.ParticleSet:
    st = case.settings
    dim, dp = st.dim, st.dp
    layers = sph.wall_layers(dp, dim, st.coefh)
    groups = []
    fluid = np.concatenate([sph.lattice(lo, hi, dp, dim) for lo, hi in case.fluids])
    solid = [sph.solid_box(lo, hi, dp, dim) for lo, hi in case.obstacles]
    if solid:
        sol = np.concatenate(solid)
        sol_ghost = np.concatenate([sph.solid_box_ghosts(pts, lo, hi, dim)
                                    for pts, (lo, hi) in zip(solid, case.obstacles)])
        # fluid lattice points inside an obstacle are removed (same lattice, so exact)
        keep = np.ones(len(fluid), bool)
        for lo, hi in case.obstacles:
            inside = np.ones(len(fluid), bool)
            for d in range(3):
                if dim == 2 and d == 1:
                    continue
                inside &= (fluid[:, d] > lo[d]) & (fluid[:, d] < hi[d])
            keep &= ~inside
        fluid = fluid[keep]
        groups.append((sol, sph.WALL, -1, sol_ghost))
    groups.insert(0, (fluid, sph.FLUID, -1))
    walls = sph.box_walls((0, 0, 0), case.tank, dp, dim, layers)
    groups.append((walls, sph.WALL, -1, sph.box_wall_ghosts(walls, (0, 0, 0), case.tank, dim)))
    return sph.assemble(groups, dp, dim, st.rho0, st.gravity, st.eos_b, case.surface)


def _elevation(arrays, pos, dp, dim):
    f = arrays["kind"] == 0
    sel = f & (np.abs(arrays["x"] - pos[0]) < dp)
    if dim == 3:
        sel &= np.abs(arrays["y"] - pos[1]) < dp
    return float(arrays["z"][sel].max() + 0.5 * dp) if np.any(sel) else 0.0


SNAPSHOT_FIELDS = ("x", "y", "z", "vx", "vy", "vz", "rho", "pressure", "kind", "id")


def _last_snapshot(f):
    """Name of the last whole snapshot of an open run file (its time set and every field
    written), or None: a snapshot cut short by Ctrl-C or a kill is passed over."""
    names = sorted(f["snapshots"].keys()) if "snapshots" in f else []
    need = runstate.PARTICLE_FIELDS + (() if "series" in f else ("gauges",))   # a killed run's series is the snapshot's
    for name in reversed(names):
        g = f["snapshots"][name]
        if "time" in g.attrs and all(k in g for k in need):
            return name
    return None


def _run_files(out: Path, name: str):
    """The run file, the temporary one it is built in, and the copy a resume reads from."""
    return out / f"{name}.h5", out / f".{name}.h5.part", out / f".{name}.resume.h5"


def _resume_source(final: Path, part: Path, copy: Path, case: SphCase):
    """The file an interrupted run of this case continues from: the run file, the temporary one
    a killed run left, or the copy a resume of that read from (a resume killed in its turn);
    whichever holds the latest whole snapshot. InputError when none."""
    import h5py
    from ..errors import InputError
    best, best_t = None, -math.inf
    for path in (final, part, copy):
        try:
            with h5py.File(path, "r") as f:
                # files from before content_hash compare the text's hash
                stored = f["case"].attrs.get("content_hash")
                same = stored == case.content_hash if stored is not None else f["case"].attrs.get("hash") == case.hash
                if not same:
                    raise InputError(f"--resume: {path} was written for a case file that says something else "
                                     f"(content hash {stored or f['case'].attrs.get('hash')} != {case.content_hash})")
                if path == final and "result" in f:
                    raise InputError(f"--resume: {final} holds a finished run: nothing to resume")
                last = _last_snapshot(f)
                t = float(f["snapshots"][last].attrs["time"]) if last else -math.inf
        except (OSError, KeyError):   # absent, or cut short where no snapshot can be read
            continue
        if last is not None and t > best_t:
            best, best_t = path, t
    if best is None:
        raise InputError(f"--resume: no whole snapshot of {case.name} in {final.parent}: nothing to resume")
    return best


def _resume_state(src: Path):
    """The last whole snapshot of the run file `src` and its gauge series up to that time."""
    import h5py
    with h5py.File(src, "r") as f:
        names = sorted(f["snapshots"].keys())
        last_name = _last_snapshot(f)
        last = f["snapshots"][last_name]
        order = np.argsort(last["id"][:])
        state = {k: last[k][:][order] for k in runstate.PARTICLE_FIELDS}
        state["time"] = float(last.attrs["time"])
        state["step"] = int(last.attrs["step"])
        state["snapshots"] = names.index(last_name) + 1
        # the series: the run's own (a run stopped by Ctrl-C writes it), else the copy kept with
        # the snapshot (a killed run never wrote its series)
        src_series = f["series"] if "series" in f else last.get("gauges")
        series = {}
        if src_series is not None and "time" in src_series:
            t = src_series["time"][:]
            keep = t <= state["time"] + 1e-12
            series = {k: src_series[k][:len(t)][keep].tolist() for k in src_series.keys()}
        state["series"] = series
    return state


def run_case(case: SphCase, out: Path, *, progress=None, vtk=True, resume=False):
    """Run a general SPH case, writing out/<name>.h5 (and out/vtk/). Returns (h5 path, summary dict).

    The HDF5 file is built under a temporary name and renamed at the end; a run stopped by
    Ctrl-C or an instability keeps what it wrote (snapshots, gauges) but has no /result.
    resume=True continues such a run from its last snapshot (same case file required).
    """
    from ..io import records
    final, part, copy = _run_files(out, case.name)
    if resume:   # refused before the folder or its lock is made (checked again under the lock)
        _resume_source(final, part, copy, case)
    out.mkdir(parents=True, exist_ok=True)
    with records.run_lock(final):   # a second run of this case into `out` would share the .part file
        return _run_case(case, out, final, progress=progress, vtk=vtk, resume=resume)


class _Gauges:
    """The gauges' series: kept in memory, sampled together (an interruption never leaves
    series of unequal length), resumed from a state's series."""

    def __init__(self, case, state):
        self.case, self.dp, self.dim = case, case.settings.dp, case.settings.dim
        self.time, self.values = [], {g[0]: [] for g in case.gauges}
        if state is not None and state["series"]:
            self.time = list(state["series"].get("time", []))
            for g in case.gauges:
                self.values[g[0]] = list(state["series"].get(g[0], []))
        pressure = [g for g in case.gauges if g[1] == "pressure"]
        self.p_names = [g[0] for g in pressure]
        self.px, self.py, self.pz = (np.array([g[2][i] for g in pressure]) for i in range(3))

    def sample(self, s):
        vals = {}
        if len(self.px):
            vals.update(zip(self.p_names, s.probe_pressure(self.px, self.py, self.pz)))
        el = [g for g in self.case.gauges if g[1] == "elevation"]
        if el:
            a = s.arrays()
            for nm, _, pos in el:
                vals[nm] = _elevation(a, pos, self.dp, self.dim)
        self.time.append(s.time)
        for nm, v in vals.items():
            self.values[nm].append(v)

    def keep(self, group):
        """The series so far into `group` (a snapshot's: what a killed run resumes with)."""
        group.create_dataset("time", data=np.array(self.time))
        for nm, vals in self.values.items():
            group.create_dataset(nm, data=np.array(vals))

    def write(self, f):
        ser = f.create_group("series")
        ser.create_dataset("time", data=np.array(self.time)).attrs["units"] = "s"
        for g in self.case.gauges:
            ds = ser.create_dataset(g[0], data=np.array(self.values[g[0]]))
            ds.attrs["units"] = "Pa" if g[1] == "pressure" else "m"
            ds.attrs["position"] = g[2]


class _Snapshots:
    """The snapshots of the run file (and their VTU files and ParaView collection)."""

    def __init__(self, f, out, name, vtk, gauges):
        self.f, self.out, self.name, self.vtk, self.gauges = f, out, name, vtk, gauges
        self.group = f.create_group("snapshots")
        self.count = 0
        self.pvd = []   # (time, VTU file) of the snapshots, for the ParaView collection

    def vtu_path(self, k):
        return self.out / "vtk" / f"{self.name}_{k:04d}.vtu"

    def take(self, s):
        a = s.arrays()
        vort = s.vorticity()
        g = self.group.create_group(f"{self.count:05d}")
        g.attrs["time"] = s.time
        g.attrs["step"] = s.steps
        for key in SNAPSHOT_FIELDS:
            g.create_dataset(key, data=a[key], compression="gzip", compression_opts=1)
        g.create_dataset("vorticity", data=vort, compression="gzip", compression_opts=1)
        self.gauges.keep(g.create_group("gauges"))
        if self.vtk:
            self.pvd.append((s.time, particles_io.write_vtu(self.vtu_path(self.count), a, vort)))
            particles_io.write_pvd(self.out / "vtk" / f"{self.name}.pvd", self.pvd)
        self.count += 1
        self.f.flush()

    def copy_from(self, src, n):
        """The first n whole snapshots of an interrupted run's file."""
        import h5py
        with h5py.File(src, "r") as old:
            for k, name in enumerate(sorted(old["snapshots"].keys())[:n]):
                old.copy(old["snapshots"][name], self.group, name=name)
                vtu = self.vtu_path(k)
                if self.vtk and vtu.exists():
                    self.pvd.append((float(old["snapshots"][name].attrs["time"]), vtu))
        self.count = n


def _start(case, final, tmp, copy, resume):
    """(the file resumed from or None, its state or None, the particle set, the simulation)."""
    src = None
    if resume:
        src = _resume_source(final, tmp, copy, case)
        if src == tmp:   # a killed run's temporary file: read from it under another name
            src = tmp.replace(copy)
    state = _resume_state(src) if resume else None
    ps = build_particles(case)
    sim = sph.make_simulation(case.settings, ps)
    if state is not None:
        sim.restore(state["x"], state["y"], state["z"], state["vx"], state["vy"], state["vz"], state["rho"],
                    state["time"], state["step"])
    return src, state, ps, sim


def _advance(case, sim, snaps, gauges, next_snap, progress):
    """Run to the end time, a snapshot at every whole output interval; the error or None."""
    try:
        while sim.time < case.end_time - 1e-12:
            seg_end = min(case.end_time, next_snap)
            stats = sph.run(sim, seg_end, every=case.gauge_interval, callback=gauges.sample, progress=progress)
            if stats.interrupted:
                return "interrupted"
            if sim.time >= next_snap - 1e-12:
                snaps.take(sim)
                next_snap += case.output_interval
    except RuntimeError as exc:
        return str(exc)
    return None


def _run_case(case, out, final, *, progress, vtk, resume):
    """run_case's run, with the folder's lock held."""
    import time
    import h5py
    from .. import __version__
    _, tmp, copy = _run_files(out, case.name)
    src, state, ps, sim = _start(case, final, tmp, copy, resume)
    st = case.settings
    gauges = _Gauges(case, state)
    t_start = time.time()
    with h5py.File(tmp, "w") as f:
        d = f.create_dataset("case", data=case.text)
        d.attrs["hash"] = case.hash
        d.attrs["content_hash"] = case.content_hash
        m = f.create_group("meta")
        m.attrs.update({"code_version": __version__, "start": time.strftime("%Y-%m-%dT%H:%M:%S"),
                        "threads": int(_core.openmp_threads()), "cpus": os.cpu_count() or 1,
                        "particles": ps.n, "fluid_particles": ps.count(0),
                        "dim": st.dim, "dp": st.dp, "h": st.h, "c0": st.c0})
        snaps = _Snapshots(f, out, case.name, vtk, gauges)
        if state is None:
            gauges.sample(sim)     # first, so that the first snapshot's kept series holds the t = 0 sample
            snaps.take(sim)
            next_snap = case.output_interval
        else:   # the whole snapshots of the interrupted run, then on from the last one
            snaps.copy_from(src, state["snapshots"])
            # snapshots stay on the grid of whole output intervals
            next_snap = (math.floor(state["time"] / case.output_interval + 1e-9) + 1) * case.output_interval
        error = _advance(case, sim, snaps, gauges, next_snap, progress)
        gauges.write(f)
        wall = time.time() - t_start
        summary = {"case": case.name, "particles": ps.n, "fluid_particles": ps.count(0), "steps": int(sim.steps),
                   "time": sim.time, "wall_time_s": wall, "snapshots": snaps.count,
                   "particle_steps_per_s": sim.steps * ps.n / max(wall, 1e-9), "dt_warnings": int(sim.dt_warnings)}
        m.attrs["end"] = time.strftime("%Y-%m-%dT%H:%M:%S")
        m.attrs["wall_time_s"] = wall
        if error is None:
            r = f.create_group("result")
            for k, v in summary.items():
                r.attrs[k] = v
        else:
            m.attrs["error"] = error
    os.replace(tmp, final)
    if src == copy:
        src.unlink()
    if error is not None:
        summary["error"] = error
    return final, summary
