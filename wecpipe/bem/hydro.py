"""Linear potential-flow heave coefficients (SPEC section 2).

Capytaine solves radiation and diffraction for the case geometry; results are
cached on disk as Capytaine NetCDF files keyed by everything that changes them.
Capytaine NetCDF and NEMOH (RadiationCoefficients.tec, ExcitationForce.tec)
files are imported too, and ours are exported as Capytaine-compatible NetCDF.

Convention: wecpipe uses exp(+i omega t); Capytaine and NEMOH use
exp(-i omega t), so their complex amplitudes are conjugated on the way in and
out. Excitation is per unit wave amplitude (eta_hat = 1 m).
"""
from __future__ import annotations

import contextlib
import hashlib
import json
import logging
import math
import os
import re
import sys
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..cases import Case
from ..casefields import CaseError
from ..errors import ConvergenceError, InputError

BEM_FORMAT_VERSION = 2   # bump when the mesh or solve recipe changes: invalidates the cache (2: seeded Prony fit)
PRONY_SEED = 0           # seed of Capytaine's finite-depth Prony fit (_reproducible_prony)


class BemFileError(InputError):
    """An imported BEM file cannot be read or does not fit the case."""


@dataclass(frozen=True)
class HydroCoefficients:
    """Heave coefficients on a grid of solved frequencies.

    omega : solved angular frequencies, increasing [rad/s]
    added_mass : A33(omega) [kg]
    radiation_damping : B33(omega) [N s/m]
    excitation : Fe(omega) per unit wave amplitude, exp(+i omega t) [N/m]
    hydrostatic_stiffness : K33 = rho g A_d [N/m]
    mass : body mass [kg]
    depth : water depth [m] (inf: deep)
    source : where the numbers come from ("capytaine", a file path)

    Interpolation to other frequencies (:meth:`at`) is a cubic spline
    (not-a-knot) of A33, B33, Re Fe and Im Fe in omega, inside the solved band
    only: asking outside it is an error, never a silent extrapolation.
    """
    omega: np.ndarray
    added_mass: np.ndarray
    radiation_damping: np.ndarray
    excitation: np.ndarray
    hydrostatic_stiffness: float
    mass: float
    depth: float
    density: float
    gravity: float
    source: str
    extra: dict = field(default_factory=dict, compare=False)

    interpolation = "cubic spline (not-a-knot) in omega of A33, B33, Re Fe, Im Fe; no extrapolation"

    def check_band(self, omega, what="period"):
        omega = np.atleast_1d(np.asarray(omega, float))
        lo, hi = self.omega[0], self.omega[-1]
        bad = (omega < lo * (1 - 1e-9)) | (omega > hi * (1 + 1e-9))
        if np.any(bad):
            w = omega[bad][0]
            if what == "period":
                raise InputError(f"period = {2 * np.pi / w:.6g} s: outside the BEM band "
                                 f"{2 * np.pi / hi:.6g} to {2 * np.pi / lo:.6g} s "
                                 f"(omega {lo:.6g} to {hi:.6g} rad/s); widen [bem] omega_min/omega_max")
            raise InputError(f"omega = {w:.6g} rad/s: outside the BEM band {lo:.6g} to {hi:.6g} rad/s")

    def at(self, omega):
        """Coefficients at omega (cubic spline inside the band). Returns (A33, B33, Fe)."""
        from scipy.interpolate import CubicSpline
        omega = np.asarray(omega, float)
        self.check_band(omega)
        if len(self.omega) < 4:
            interp = lambda y: np.interp(omega, self.omega, y)   # noqa: E731 (too few points for a spline)
        else:
            interp = lambda y: CubicSpline(self.omega, y)(omega)   # noqa: E731
        a = interp(self.added_mass)
        b = interp(self.radiation_damping)
        fe = interp(self.excitation.real) + 1j * interp(self.excitation.imag)
        return a, b, fe


# ---------------------------------------------------------------------------
# meshes

def _resolution(case: Case):
    """The mesh's panel counts from [bem] panel_size: (n_r, n_theta, n_z) of the cylinder's
    immersed part, or (n_theta, n_phi) of the whole sphere (n_theta even: z = 0 on panel edges)."""
    b, ps = case.body, case.bem.panel_size
    r = b.radius
    if b.shape == "cylinder":
        return (max(2, int(math.ceil(r / ps))), max(16, int(math.ceil(2 * math.pi * r / ps))),
                max(2, int(math.ceil(b.draft / ps))))
    return max(16, 2 * int(math.ceil(math.pi * r / ps / 2))), max(16, int(math.ceil(2 * math.pi * r / ps)))


def body_mesh(case: Case):
    """Immersed Capytaine mesh (and lid) of the case body; panel size from [bem].

    Returns (mesh, lid or None).
    """
    import capytaine as cpt
    b = case.body
    r = b.radius
    if b.shape == "cylinder":
        n_r, n_theta, n_z = _resolution(case)
        mesh = cpt.mesh_vertical_cylinder(length=2 * b.draft, radius=r, center=(0, 0, 0),
                                          resolution=(n_r, n_theta, 2 * n_z)).immersed_part()
    else:
        mesh = cpt.mesh_sphere(radius=r, center=(0, 0, 0), resolution=_resolution(case)).immersed_part()
    lid = None
    if case.bem.lid:
        # slightly below the free surface, as Capytaine advises for irregular-frequency removal
        lid = mesh.generate_lid(z=-0.01 * b.draft)
    return mesh, lid


MAX_BEM_BYTES = 8e9   # Capytaine's dense matrices (two N x N complex and a factorisation): beyond, refuse


def panel_estimate(case: Case):
    """(body panels, lid panels) that body_mesh would make, without making them: the body's count
    is body_mesh's own (exact), the lid's about 1.25 pi r^2 / panel_size^2 (Capytaine's lid
    mesher: within 20 % on the shipped cases, above it on coarser meshes)."""
    res, r = _resolution(case), case.body.radius
    if case.body.shape == "cylinder":
        n_r, n_theta, n_z = res
        body = n_theta * (n_r + n_z)   # the bottom disc and the immersed half of the side
    else:
        body = res[0] * res[1] // 2    # the immersed half of the sphere
    lid = math.ceil(1.25 * math.pi * r * r / case.bem.panel_size ** 2) if case.bem.lid else 0
    return body, lid


def check_bem_size(case: Case):
    """Refuse, with a one-line CaseError, a mesh whose dense BEM matrices would not fit in
    MAX_BEM_BYTES (48 bytes per pair of panels), before any mesh is built."""
    body, lid = panel_estimate(case)
    n = body + lid
    need = 48.0 * n * n
    if need > MAX_BEM_BYTES:
        ps_min = case.bem.panel_size * math.sqrt(need / MAX_BEM_BYTES)
        raise CaseError(f"bem.panel_size = {case.bem.panel_size:g} m: about {n} panels ({body} on the body, {lid} "
                        f"on the lid), whose BEM matrices need about {need / 1e9:.3g} GB, more than "
                        f"{MAX_BEM_BYTES / 1e9:g} GB; coarsen bem.panel_size (to about {ps_min:.2g} m or more)")


def cache_dir() -> Path:
    d = os.environ.get("WECPIPE_CACHE")
    return Path(d) if d else Path.home() / ".cache" / "wecpipe"


def bem_key(case: Case) -> str:
    """Cache key: everything that changes the coefficients."""
    from importlib.metadata import version
    b, w, m = case.body, case.water, case.bem
    payload = {
        "format": BEM_FORMAT_VERSION, "capytaine": version("capytaine"),
        "shape": b.shape, "diameter": b.diameter, "draft": b.draft,
        "depth": "inf" if math.isinf(w.depth) else w.depth, "rho": w.density, "g": w.gravity,
        "panel": m.panel_size, "lid": m.lid,
        "omega": [round(x, 12) for x in solve_grid(case).tolist()],
    }
    return hashlib.sha256(json.dumps(payload, sort_keys=True).encode()).hexdigest()[:20]


def cache_path(case: Case) -> Path:
    """The cache file of the case's BEM: named by the body's shape and bem_key alone, not the
    case's name, so that case files that differ only outside [body], [water] and [bem] (a
    forced-heave set-up copied from cylinder1.toml, say) share one solve."""
    return cache_dir() / "bem" / f"{case.body.shape}-{bem_key(case)}.nc"


def solve_grid(case: Case) -> np.ndarray:
    """Solved frequencies: uniform in omega over [omega_min, omega_max] (uniform spacing
    also serves the radiation-kernel integral of the time-domain model)."""
    return np.linspace(case.bem.omega_min, case.bem.omega_max, case.bem.n_omega)


@contextlib.contextmanager
def _reproducible_prony():
    """Capytaine (3.0) fits the finite-depth Green function's exponential (Prony) decomposition
    on points whose range it stretches by a random 0-1 %, from an unseeded module-level
    generator, so two solves of one finite-depth case differed by up to 3e-4 in A33. The
    generator is seeded for the solve: the coefficients are then a function of the case alone.
    Infinite depth does not use it."""
    try:
        from capytaine.tools import prony_decomposition as prony
    except ImportError:   # a Capytaine without the Python fit: nothing random to seed
        yield
        return
    old = getattr(prony, "RNG", None)
    if old is not None:
        prony.RNG = np.random.default_rng(PRONY_SEED)
    try:
        yield
    finally:
        if old is not None:
            prony.RNG = old


def solve_bem(case: Case, *, progress=None):
    """Solve radiation and diffraction with Capytaine. Returns the assembled
    Capytaine dataset (exp(-i omega t) convention, as Capytaine writes it)."""
    import capytaine as cpt
    # Capytaine's INFO lines are progress chatter; its warnings (mesh too coarse for the highest
    # frequencies) stay. Not cpt.set_logging: that replaces the root logger's handlers with one
    # that prints to stdout, where the CLI's --json goes (cli._log_to_stderr).
    logging.getLogger("capytaine").setLevel(logging.WARNING)
    check_bem_size(case)
    mesh, lid = body_mesh(case)
    b = case.body
    zc = -0.5 * b.draft if b.shape == "cylinder" else -3.0 / 8.0 * b.radius
    body = cpt.FloatingBody(mesh=mesh, lid_mesh=lid, dofs=cpt.rigid_body_dofs(only=["Heave"]),
                            center_of_mass=(0, 0, zc), name=case.name)
    depth = case.water.depth
    kw = dict(water_depth=depth if math.isfinite(depth) else np.inf, rho=case.water.density, g=case.water.gravity)
    problems = []
    for w in solve_grid(case):
        problems.append(cpt.RadiationProblem(body=body, omega=float(w), radiating_dof="Heave", **kw))
        problems.append(cpt.DiffractionProblem(body=body, omega=float(w), wave_direction=0.0, **kw))
    solver = cpt.BEMSolver()
    # Capytaine's progress bar prints to sys.stdout; progress belongs on stderr (stdout carries
    # the CLI's --json)
    try:
        with contextlib.redirect_stdout(sys.stderr), _reproducible_prony():
            results = solver.solve_all(problems, progress_bar=bool(progress))
    except (RuntimeError, ValueError, ArithmeticError, np.linalg.LinAlgError) as exc:   # the solver's, on valid input
        first = (str(exc).splitlines() or [""])[0]
        raise ConvergenceError(f"BEM solve of {case.name}: {type(exc).__name__}: {first}; nothing was cached") from None
    ds = cpt.assemble_dataset(results)
    ds.attrs["wecpipe_case"] = case.name
    ds.attrs["wecpipe_panels"] = int(mesh.nb_faces)
    ds.attrs["wecpipe_lid_panels"] = int(lid.nb_faces) if lid is not None else 0
    return ds


def _atomic_netcdf(ds, path: Path):
    import capytaine as cpt
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=path.name + ".", suffix=".tmp", dir=path.parent)
    os.close(fd)
    try:
        cpt.export_dataset(tmp, ds, format="netcdf")
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def bem(case: Case, *, use_cache=True, progress=None) -> tuple[HydroCoefficients, dict]:
    """Heave coefficients of the case from Capytaine, cached on disk.

    Returns (coefficients, info) with info = {"cached": bool, "path": cache file,
    "wall_time_s": solve time or 0}.
    """
    import time
    path = cache_path(case)
    if use_cache and path.exists():
        try:
            coeffs = read_capytaine(path, case)
            return coeffs, {"cached": True, "path": str(path), "wall_time_s": 0.0}
        except BemFileError:
            pass   # corrupt cache entry: solve again and overwrite it
    t0 = time.perf_counter()
    ds = solve_bem(case, progress=progress)
    wall = time.perf_counter() - t0
    try:   # checked before it is cached: a cache holds only coefficients that can be used
        coeffs = from_capytaine_dataset(ds, case, source="capytaine")
    except BemFileError as exc:
        raise ConvergenceError(f"BEM solve of {case.name}: {str(exc).removeprefix('capytaine: ')}; "
                               "nothing was cached") from None
    _atomic_netcdf(ds, path)
    return coeffs, {"cached": False, "path": str(path), "wall_time_s": wall}


# ---------------------------------------------------------------------------
# import / export

def _heave_label(labels, fname):
    labels = [str(x) for x in labels]
    for lab in labels:
        if lab.lower() == "heave":
            return lab
    if len(labels) == 1:
        return labels[0]
    raise BemFileError(f"{fname}: no 'Heave' degree of freedom among {labels}")


def _merge_complex(ds):
    """Undo Capytaine's NetCDF storage of complex arrays as a leading 'complex' = [re, im] axis."""
    if "complex" not in ds.dims:
        return ds
    ds = ds.copy()
    for name in list(ds.data_vars):
        da = ds[name]
        if "complex" in da.dims:
            ds[name] = da.sel(complex="re", drop=True) + 1j * da.sel(complex="im", drop=True) \
                if "complex" in ds.coords else da.isel(complex=0, drop=True) + 1j * da.isel(complex=1, drop=True)
    return ds.drop_vars("complex", errors="ignore")


def from_capytaine_dataset(ds, case: Case, source: str) -> HydroCoefficients:
    """Our coefficients from a Capytaine dataset (conjugating the excitation)."""
    ds = _merge_complex(ds)
    need = ("added_mass", "radiation_damping")
    for v in need:
        if v not in ds:
            raise BemFileError(f"{source}: variable {v} missing (not a Capytaine dataset?)")
    if "excitation_force" in ds:
        fe = ds["excitation_force"]
    elif "diffraction_force" in ds and "Froude_Krylov_force" in ds:
        fe = ds["diffraction_force"] + ds["Froude_Krylov_force"]
    else:
        raise BemFileError(f"{source}: no excitation_force (nor diffraction + Froude-Krylov) in the dataset")
    rad = _heave_label(ds["radiating_dof"].values, source)
    inf = _heave_label(ds["influenced_dof"].values, source)
    a = ds["added_mass"].sel(radiating_dof=rad, influenced_dof=inf)
    b = ds["radiation_damping"].sel(radiating_dof=rad, influenced_dof=inf)
    fe = fe.sel(influenced_dof=inf)
    if "wave_direction" in fe.dims:
        dirs = fe["wave_direction"].values
        fe = fe.isel(wave_direction=int(np.argmin(np.abs(np.asarray(dirs, float)))))
    for extra in ("forward_speed", "water_depth", "rho", "g", "body_name", "body"):
        if extra in a.dims:
            a = a.isel({extra: 0})
            b = b.isel({extra: 0})
        if extra in fe.dims:
            fe = fe.isel({extra: 0})
    omega = np.asarray(ds["omega"].values, float)
    order = np.argsort(omega)
    omega = omega[order]
    finite = np.isfinite(omega) & (omega > 0)
    if "water_depth" in ds.coords:
        depth = float(np.atleast_1d(ds["water_depth"].values)[0])
        cdepth = case.water.depth
        if not (math.isinf(depth) and math.isinf(cdepth)) and not math.isclose(depth, cdepth, rel_tol=1e-6):
            raise BemFileError(f"{source}: water_depth = {depth:g} m does not match the case's "
                               f"water.depth = {cdepth:g} m")
    coeffs = HydroCoefficients(
        omega=omega[finite],
        added_mass=np.asarray(a.values, float)[order][finite],
        radiation_damping=np.asarray(b.values, float)[order][finite],
        excitation=np.conj(np.asarray(fe.values, complex)[order][finite]),   # exp(-iwt) -> exp(+iwt)
        hydrostatic_stiffness=case.hydrostatic_stiffness, mass=case.body.mass,
        depth=case.water.depth, density=case.water.density, gravity=case.water.gravity,
        source=source,
        extra={"panels": ds.attrs.get("wecpipe_panels")},
    )
    if len(coeffs.omega) < 2:
        raise BemFileError(f"{source}: fewer than 2 finite frequencies")
    bad = ~(np.isfinite(coeffs.added_mass) & np.isfinite(coeffs.radiation_damping) & np.isfinite(coeffs.excitation))
    if bad.any():
        raise BemFileError(f"{source}: A33, B33 or Fe is not finite at {int(bad.sum())} of {bad.size} frequencies "
                           f"(the first at omega = {coeffs.omega[bad][0]:.4g} rad/s)")
    return coeffs


def read_capytaine(path, case: Case) -> HydroCoefficients:
    """Import a Capytaine NetCDF dataset (as written by capytaine.export_dataset)."""
    import xarray as xr
    path = Path(path)
    try:
        with xr.open_dataset(path) as ds:
            ds = ds.load()
    except FileNotFoundError:
        raise BemFileError(f"{path}: no such file") from None
    except Exception as exc:   # xarray raises many types for a bad file
        raise BemFileError(f"{path}: not a readable NetCDF file ({type(exc).__name__}: {exc})") from None
    return from_capytaine_dataset(ds, case, source=str(path))


_NUM = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eEdD][-+]?\d+)?")


def _tec_zones(path: Path):
    """Parse a NEMOH Tecplot file into (variable count, [(title, rows)])."""
    try:
        text = path.read_text()
    except FileNotFoundError:
        raise BemFileError(f"{path}: no such file") from None
    zones = []
    cur = None
    for line in text.splitlines():
        s = line.strip()
        if not s or s.upper().startswith("VARIABLES") or s.startswith('"'):
            continue
        if s.lower().startswith("zone"):
            m = re.search(r't\s*=\s*"([^"]*)"', s, re.I)
            cur = (m.group(1) if m else s, [])
            zones.append(cur)
            continue
        if cur is None:
            continue
        nums = [float(x.replace("D", "E").replace("d", "e")) for x in _NUM.findall(s)]
        if nums:
            cur[1].append(nums)
    if not zones:
        raise BemFileError(f"{path}: no Tecplot zones (not a NEMOH output file?)")
    return zones


def read_nemoh(path, case: Case) -> HydroCoefficients:
    """Import NEMOH output: a folder (or its RadiationCoefficients.tec) with
    RadiationCoefficients.tec and ExcitationForce.tec beside it.

    Heave is degree of freedom 3 of a six-DOF body (or the only one of a
    one-DOF body). NEMOH's ExcitationForce.tec gives |F| and its phase in
    radians for exp(-i omega t), per unit wave amplitude; the first zone
    (first wave direction) is used.
    """
    p = Path(path)
    folder = p if p.is_dir() else p.parent
    rad_f = folder / "RadiationCoefficients.tec"
    exc_f = folder / "ExcitationForce.tec"
    for f in (rad_f, exc_f):
        if not f.exists():
            raise BemFileError(f"{folder}: {f.name} missing (NEMOH import needs RadiationCoefficients.tec "
                               "and ExcitationForce.tec)")
    rz = _tec_zones(rad_f)
    ndof = len(rz)
    if ndof not in (1, 6):
        raise BemFileError(f"{rad_f}: {ndof} zones: expected 1 or 6 degrees of freedom")
    j = 2 if ndof == 6 else 0
    rows = np.array(rz[j][1])
    if rows.ndim != 2 or rows.shape[1] != 1 + 2 * ndof:
        raise BemFileError(f"{rad_f}: rows of {rows.shape[-1] if rows.ndim == 2 else '?'} numbers: "
                           f"expected {1 + 2 * ndof}")
    omega = rows[:, 0]
    a = rows[:, 1 + 2 * j]
    b = rows[:, 2 + 2 * j]
    ez = _tec_zones(exc_f)
    erows = np.array(ez[0][1])
    if erows.ndim != 2 or erows.shape[1] < 1 + 2 * (j + 1):
        raise BemFileError(f"{exc_f}: too few columns for degree of freedom {j + 1}")
    if erows.shape[0] != len(omega) or not np.allclose(erows[:, 0], omega, rtol=1e-6):
        raise BemFileError(f"{exc_f}: frequencies differ from {rad_f.name}")
    mag = erows[:, 1 + 2 * j]
    ph = erows[:, 2 + 2 * j]
    fe = np.conj(mag * np.exp(1j * ph))   # NEMOH exp(-iwt) -> ours
    order = np.argsort(omega)
    return HydroCoefficients(
        omega=omega[order], added_mass=a[order], radiation_damping=b[order], excitation=fe[order],
        hydrostatic_stiffness=case.hydrostatic_stiffness, mass=case.body.mass, depth=case.water.depth,
        density=case.water.density, gravity=case.water.gravity, source=str(folder))


def read_any(path, case: Case) -> HydroCoefficients:
    """Import a Capytaine NetCDF file or a NEMOH result folder (or .tec file)."""
    p = Path(path)
    if p.is_dir() or p.suffix.lower() == ".tec":
        return read_nemoh(p, case)
    return read_capytaine(p, case)


def to_capytaine_dataset(coeffs: HydroCoefficients, name="wecpipe"):
    """A Capytaine-layout xarray dataset (exp(-i omega t)) of our coefficients."""
    import xarray as xr
    w = coeffs.omega
    dof = ["Heave"]
    ds = xr.Dataset(
        {
            "added_mass": (("omega", "radiating_dof", "influenced_dof"), coeffs.added_mass[:, None, None]),
            "radiation_damping": (("omega", "radiating_dof", "influenced_dof"), coeffs.radiation_damping[:, None, None]),
            "excitation_force": (("omega", "wave_direction", "influenced_dof"),
                                 np.conj(coeffs.excitation)[:, None, None]),
            "hydrostatic_stiffness": (("radiating_dof", "influenced_dof"), [[coeffs.hydrostatic_stiffness]]),
            "inertia_matrix": (("radiating_dof", "influenced_dof"), [[coeffs.mass]]),
        },
        coords={
            "omega": w, "period": ("omega", 2 * np.pi / w), "radiating_dof": dof, "influenced_dof": dof,
            "wave_direction": [0.0], "water_depth": coeffs.depth, "rho": coeffs.density, "g": coeffs.gravity,
            "body_name": name,
        },
        attrs={"source": coeffs.source, "written_by": "wecpipe", "convention": "exp(-i omega t) (Capytaine)"},
    )
    return ds


def write_capytaine(coeffs: HydroCoefficients, path, name="wecpipe"):
    """Export as a Capytaine-compatible NetCDF file (atomic write)."""
    _atomic_netcdf(to_capytaine_dataset(coeffs, name), Path(path))


def load_coefficients(case: Case, bem_file=None, progress=None):
    """Coefficients from an imported file when given, else from (cached) Capytaine."""
    if bem_file:
        c = read_any(bem_file, case)
        return c, {"cached": True, "path": str(bem_file), "wall_time_s": 0.0}
    return bem(case, progress=progress)
