"""Amplitude-dependent drag: the Cd(KC) table of SPEC [DC-2], its case section and its file.

A table is a list of (KC, Cd) points, optionally at several forcing periods. Between
points Cd is linear in log KC; outside the table the end value is held (and the caller is
told which KC fell outside, so it can warn). With several periods, Cd is interpolated in
log KC at each tabulated period, then linearly in period (held outside the periods).

The case's `[drag]` section holds the table inline (kc = [...], cd = [...], period = T or
one period per point) or names a file (file = "NAME_drag.toml", relative to the case file)
whose own `[drag]` table has the same keys; `wecpipe forced-heave --amplitudes` writes such
files.
"""
from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import InputError

KEYS = ("kc", "cd", "period", "cd_spread", "file")


@dataclass(frozen=True)
class DragTable:
    """Cd(KC) points: kc, cd (and the forcing period of each point; nan where not given).

    source: where the table came from (the case file or the file it names), for messages."""
    kc: tuple
    cd: tuple
    period: tuple
    source: str = ""

    @property
    def kc_range(self):
        return min(self.kc), max(self.kc)

    def periods(self):
        """The distinct tabulated periods (sorted), or [nan] for a table without periods."""
        p = np.asarray(self.period, float)
        return [math.nan] if np.all(np.isnan(p)) else sorted(set(p.tolist()))

    def _at_period(self, p, kc):
        """[DC-2] at one tabulated period: linear in log KC, ends held."""
        sel = np.isnan(np.asarray(self.period, float)) if math.isnan(p) else np.asarray(self.period) == p
        k = np.asarray(self.kc, float)[sel]
        c = np.asarray(self.cd, float)[sel]
        order = np.argsort(k)
        k, c = k[order], c[order]
        if len(k) == 1:
            return np.full(np.shape(kc), c[0])
        with np.errstate(divide="ignore"):
            x = np.log(np.maximum(kc, 1e-300))
        return np.interp(x, np.log(k), c)   # np.interp holds the end values outside

    def cd_at(self, kc, period=None):
        """Cd at the given KC (array), for waves of the given period(s) [s], broadcast against kc
        (ignored when the table has one period or none)."""
        kc = np.asarray(kc, float)
        ps = self.periods()
        if len(ps) == 1:
            return self._at_period(ps[0], kc)
        if period is None:
            raise InputError(f"{self.source}: the drag table has several periods "
                             f"({', '.join(f'{p:g}' for p in ps)} s): a period is needed to read it")
        t, kc = np.broadcast_arrays(np.asarray(period, float), kc)
        vals = np.stack([self._at_period(p, kc) for p in ps])          # (periods, ...)
        pos = np.interp(t, ps, np.arange(len(ps)))                     # fractional index, held outside
        j = np.clip(np.floor(pos).astype(int), 0, len(ps) - 2)
        w = pos - j
        lo = np.take_along_axis(vals, j[None], 0)[0]
        hi = np.take_along_axis(vals, (j + 1)[None], 0)[0]
        return (1 - w) * lo + w * hi

    def outside(self, kc):
        """The KC values (sorted, unique to 3 digits) outside the tabulated range."""
        lo, hi = self.kc_range
        kc = np.atleast_1d(np.asarray(kc, float))
        bad = kc[(kc < lo * (1 - 1e-9)) | (kc > hi * (1 + 1e-9))]
        return sorted({float(f"{v:.3g}") for v in bad})

    def describe(self):
        lo, hi = self.kc_range
        ps = [p for p in self.periods() if not math.isnan(p)]
        at = f" at T = {', '.join(f'{p:g}' for p in ps)} s" if ps else ""
        return f"Cd(KC) table of {len(self.kc)} points, KC {lo:.3g} to {hi:.3g}{at} ({self.source})"


def _numbers(value, key, where, *, positive):
    """A TOML list of numbers (or one number) -> list of floats, else InputError naming the key."""
    vals = value if isinstance(value, list) else [value]
    out = []
    for v in vals:
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise InputError(f"{where}: drag.{key} = {value!r}: must be a number or a list of numbers")
        v = float(v)
        if not math.isfinite(v) or (positive and not v > 0) or (not positive and v < 0):
            raise InputError(f"{where}: drag.{key} = {value!r}: every value must be finite and "
                             + ("> 0" if positive else ">= 0"))
        out.append(v)
    return out


def parse_table(table, where, base_dir=None, *, _depth=0) -> DragTable:
    """A `[drag]` TOML table -> DragTable; every error names the file and the key."""
    if not isinstance(table, dict):
        raise InputError(f"{where}: [drag] must be a table, got {table!r}")
    extra = sorted(set(table) - set(KEYS))
    if extra:
        raise InputError(f"{where}: drag.{extra[0]} = {table[extra[0]]!r}: unknown key (allowed: "
                         + ", ".join(KEYS) + ")")
    if "file" in table:
        if len(table) > 1 or _depth:
            raise InputError(f"{where}: drag.file = {table['file']!r}: give either file or kc and cd, not both "
                             "(and a table file names no further file)")
        return load_table(table["file"], where, base_dir)
    for key in ("kc", "cd"):
        if key not in table:
            raise InputError(f"{where}: drag.{key} is missing: a drag table needs kc = [...] and cd = [...]")
    kc = _numbers(table["kc"], "kc", where, positive=True)
    cd = _numbers(table["cd"], "cd", where, positive=False)
    if len(kc) != len(cd):
        raise InputError(f"{where}: drag.cd = {table['cd']!r}: must have as many values as drag.kc ({len(kc)})")
    if any(c > 20 for c in cd):
        raise InputError(f"{where}: drag.cd = {table['cd']!r}: every value must be <= 20, as body.drag_coefficient")
    if "period" in table:
        per = _numbers(table["period"], "period", where, positive=True)
        if len(per) == 1:
            per = per * len(kc)
        elif len(per) != len(kc):
            raise InputError(f"{where}: drag.period = {table['period']!r}: must be one period or one per "
                             f"drag.kc value ({len(kc)})")
    else:
        per = [math.nan] * len(kc)
    if "cd_spread" in table:
        _numbers(table["cd_spread"], "cd_spread", where, positive=False)   # checked, kept in the file only
    seen = set()
    for k, p in zip(kc, per):
        if (k, p) in seen:
            raise InputError(f"{where}: drag.kc = {table['kc']!r}: KC {k:g} is given twice"
                             + ("" if math.isnan(p) else f" at period {p:g} s"))
        seen.add((k, p))
    return DragTable(tuple(kc), tuple(cd), tuple(per), where)


def load_table(path, where="--cd", base_dir=None) -> DragTable:
    """Read a drag table file (TOML with a [drag] table); a relative path is taken from base_dir."""
    if not isinstance(path, str) or not path:
        raise InputError(f"{where}: drag.file = {path!r}: must be the path of a TOML file with a [drag] table")
    p = Path(path)
    if not p.is_absolute() and base_dir is not None:
        p = Path(base_dir) / p
    try:
        raw = tomllib.loads(p.read_text())
    except FileNotFoundError:
        raise InputError(f"{where}: drag.file = {path!r}: no such file ({p})") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"{where}: drag.file = {path!r}: cannot read: {exc}") from None
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"{where}: drag.file = {path!r}: not valid TOML: {exc}") from None
    if "drag" not in raw:
        raise InputError(f"{where}: drag.file = {path!r}: the file has no [drag] table")
    return parse_table(raw["drag"], str(p), p.parent, _depth=1)


def table_text(kc, cd, *, period=None, cd_spread=None, comment=""):
    """TOML text of a drag table file, readable by load_table."""
    def arr(v):
        return "[" + ", ".join(f"{float(x):.6g}" for x in v) + "]"
    lines = [f"# {line}" for line in comment.splitlines()] if comment else []
    lines += ["[drag]", f"kc = {arr(kc)}", f"cd = {arr(cd)}"]
    if period is not None:
        lines.append(f"period = {arr(period) if np.ndim(period) else f'{float(period):.6g}'}")
    if cd_spread is not None:
        lines.append(f"cd_spread = {arr(cd_spread)}")
    return "\n".join(lines) + "\n"


def fit_power_law(kc, cd):
    """Least-squares fit of Cd = a KC^-b in log-log (the usual empirical law of oscillatory drag,
    e.g. Sarpkaya and Isaacson 1981). Returns a dict with a, b, r2 (of log Cd) and the largest
    relative residual; None with fewer than two points or a non-positive Cd."""
    kc = np.asarray(kc, float)
    cd = np.asarray(cd, float)
    if len(kc) < 2 or np.any(cd <= 0) or np.ptp(np.log(kc)) == 0:
        return None
    x, y = np.log(kc), np.log(cd)
    slope, intercept = np.polyfit(x, y, 1)
    fit = intercept + slope * x
    ss_res = float(np.sum((y - fit) ** 2))
    ss_tot = float(np.sum((y - y.mean()) ** 2))
    r2 = 1.0 - ss_res / ss_tot if ss_tot > 0 else 1.0
    rel = np.abs(np.exp(fit) / cd - 1.0)
    return {"a": float(np.exp(intercept)), "b": float(-slope), "r2": r2, "max_relative_residual": float(rel.max()),
            "kc_range": [float(kc.min()), float(kc.max())]}
