"""Robustness campaign: mutated case files and command lines run through the installed `wecpipe`
as a new user would, each in a fresh process and its own scratch folder, against the rules of
docs/commands.md ("Exit status"): no traceback, exit 0 / 1 / 2 (130 after Ctrl-C) with a one-line error,
nothing written by an invalid input, nothing written outside --out, no corrupt result.

    python benchmarks/fuzz_campaign.py --cases 600 --commands 150 [--seed 1] [--jobs 2]

A run still going after --limit seconds gets a Ctrl-C (SIGINT), as a user would give it, and
must then stop within 30 s with its files readable. Prints the counts per outcome and command,
each broken rule with its command line, and writes fuzz_campaign.json beside itself; exits 1
when any rule was broken. The inputs come from _fuzz_inputs.py (seeded: the same seed gives the
same campaign)."""
from __future__ import annotations

import argparse
import json
import os
import random
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from collections import Counter
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from _common import write
from _fuzz_inputs import case_input, command_input

WECPIPE = Path(sys.executable).with_name("wecpipe")
NESTING = ("a", "b", "c", "work")   # the run's folder, deep enough that ../../x stays in its scratch


def _readable(path):
    """None when the result file opens (HDF5, JSON, CSV), else why not."""
    try:
        if path.suffix == ".h5":
            import h5py
            with h5py.File(path, "r") as f:
                f.visit(lambda name: None)
        elif path.suffix == ".json":
            json.loads(path.read_text())
        elif path.suffix == ".csv":
            path.read_text()
    except Exception as exc:   # noqa: BLE001 - any failure to open is the finding
        return f"{path.name}: {type(exc).__name__}: {exc}"
    return None


def _run(words, case_name, case_bytes, out, scratch, limit):
    """Run one command line in scratch/a/b/c/work; returns the outcome dict (without the rule)."""
    work = scratch.joinpath(*NESTING)
    work.mkdir(parents=True)
    (work / case_name).write_bytes(case_bytes)
    args = [str(WECPIPE)] + words[:1] + [case_name] + words[1:] + ["--out", out]
    env = {**os.environ, "OMP_NUM_THREADS": os.environ.get("FUZZ_THREADS", "1")}
    t0 = time.perf_counter()
    proc = subprocess.Popen(args, cwd=work, stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env)
    interrupted = False
    try:
        so, se = proc.communicate(timeout=limit)
    except subprocess.TimeoutExpired:
        interrupted = True
        proc.send_signal(signal.SIGINT)
        try:
            so, se = proc.communicate(timeout=30)
        except subprocess.TimeoutExpired:
            proc.kill()
            so, se = proc.communicate()
    return {"args": args[1:], "rc": proc.returncode, "interrupted": interrupted, "wall_s": time.perf_counter() - t0,
            "stdout": so.decode(errors="replace"), "stderr": se.decode(errors="replace"), "work": work, "out": out}


def _no_constant(name):
    raise ValueError(f"{name} in the JSON")


def _files(folder):
    return sorted(p for p in folder.rglob("*") if p.is_file())


def _broken(r, case_name, scratch):
    """The first rule the run broke, or None."""
    text = r["stdout"] + r["stderr"]
    if "Traceback (most recent call last)" in text:
        return "traceback"
    rc, work = r["rc"], r["work"]
    if rc not in (0, 1, 2, 130):
        return f"exit status {rc}"
    if r["interrupted"] and rc != 130:
        return f"Ctrl-C gave exit status {rc}"
    err = [line for line in r["stderr"].splitlines() if line.strip()]
    if rc in (1, 2) and (not err or not err[-1].startswith("Error: ") or sum(e.startswith("Error") for e in err) != 1):
        return "not a one-line error"
    out = (work / r["out"]).resolve() if r["out"] else None
    inside = out is not None and out.is_relative_to(scratch)
    case = work / case_name   # the user's own file, which --out .. or . holds
    args = r["args"]   # and a file the user named with bem --export is theirs to place
    named = {(work / args[i + 1]).resolve() for i, a in enumerate(args[:-1]) if a == "--export" and args[i + 1]}
    mine = [p for p in _files(scratch) if p != case and p.resolve() not in named]
    stray = [p for p in mine if not (inside and p.resolve().is_relative_to(out))]
    if stray:
        return "written outside --out: " + ", ".join(str(p.relative_to(scratch)) for p in stray[:3])
    if rc == 2 and mine:
        return "invalid input left files: " + ", ".join(str(p.relative_to(scratch)) for p in mine[:3])
    if rc in (0, 130) and inside:
        for p in mine:
            if rc == 0 and p.name.endswith(".part"):
                return f"a finished run left {p.name}"
            why = None if p.name.startswith(".") else _readable(p)
            if why:
                return "unreadable result: " + why
    if rc == 0 and "--json" in r["args"]:
        try:
            json.loads(r["stdout"].strip().splitlines()[-1], parse_constant=_no_constant)
        except (ValueError, IndexError) as exc:
            return f"--json output not finite JSON ({exc})"
    return None


def one(kind, k, seed, root, limit):
    rng = random.Random(f"{seed}:{kind}:{k}")
    if kind == "case":
        name, data, words = case_input(k, rng)
        out = "out"
    else:
        name, data, words, out = command_input(k, rng)
    scratch = root / f"{kind}{k:04d}"
    r = _run(words, name, data, out, scratch, limit)
    rule = _broken(r, name, scratch)
    outcome = ("interrupted" if r["interrupted"] else {0: "ok", 1: "failed (exit 1)", 2: "refused (exit 2)",
                                                         130: "interrupted"}.get(r["rc"], "other"))
    row = {"kind": kind, "k": k, "command": words[0], "outcome": outcome, "rc": r["rc"], "wall_s": round(r["wall_s"], 2),
           "rule": rule, "args": r["args"], "error": (r["stderr"].strip().splitlines() or [""])[-1][:300]}
    if rule:
        kept = root / "broken" / scratch.name
        kept.parent.mkdir(exist_ok=True)
        shutil.copytree(scratch, kept, dirs_exist_ok=True)
        (kept / "output.txt").write_text(r["stdout"] + "\n--- stderr ---\n" + r["stderr"])
        row["kept"] = str(kept)
    shutil.rmtree(scratch, ignore_errors=True)
    return row


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", type=int, default=600)
    ap.add_argument("--commands", type=int, default=150)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--limit", type=float, default=40.0, help="seconds before a run gets its Ctrl-C")
    ap.add_argument("--root", type=Path, help="scratch folder (default: a new one in the temporary folder)")
    ap.add_argument("--no-write", action="store_true", help="print only, keep the JSON as it is")
    a = ap.parse_args(argv)
    root = (a.root or Path(tempfile.mkdtemp(prefix="wecpipe_fuzz_"))).resolve()
    root.mkdir(parents=True, exist_ok=True)
    os.environ["WECPIPE_CACHE"] = str(root / "cache")   # the BEM cache is the campaign's own
    escapes_before = set(Path(tempfile.gettempdir()).glob("*escape*"))
    jobs = [("case", k) for k in range(a.cases)] + [("command", k) for k in range(a.commands)]
    t0 = time.perf_counter()
    rows = []
    with ThreadPoolExecutor(a.jobs) as pool:
        for i, row in enumerate(pool.map(lambda j: one(j[0], j[1], a.seed, root, a.limit), jobs), 1):
            rows.append(row)
            if row["rule"]:
                print(f"BROKEN {row['kind']} {row['k']}: {row['rule']}: wecpipe {' '.join(row['args'])}", flush=True)
            if i % 50 == 0:
                print(f"{i}/{len(jobs)} runs, {time.perf_counter() - t0:.0f} s", flush=True)
    escaped = sorted(str(p) for p in set(Path(tempfile.gettempdir()).glob("*escape*")) - escapes_before)
    counts = {kind: dict(Counter(r["outcome"] for r in rows if r["kind"] == kind)) for kind in ("case", "command")}
    per_command = {c: dict(Counter(r["outcome"] for r in rows if r["command"] == c))
                   for c in sorted({r["command"] for r in rows})}
    broken = [r for r in rows if r["rule"]] + [{"rule": f"written outside the campaign: {p}"} for p in escaped]
    for kind, c in counts.items():
        print(f"{kind} inputs: {sum(c.values())}: " + ", ".join(f"{v} {k}" for k, v in sorted(c.items())))
    for c, n in per_command.items():
        print(f"  {c}: " + ", ".join(f"{v} {k}" for k, v in sorted(n.items())))
    for r in rows:
        if r["rc"] == 1:
            print(f"exit 1: wecpipe {' '.join(r['args'])}: {r['error']}")
    print(f"broken rules: {len(broken)}; {time.perf_counter() - t0:.0f} s with {a.jobs} jobs; scratch {root}")
    if not a.no_write:
        write("fuzz_campaign", {"seed": a.seed, "limit_s": a.limit, "jobs": a.jobs, "counts": counts,
                                "per_command": per_command, "broken": broken,
                                # a solver's failure on input that passed the checks: each one read
                                "failed": [{"args": r["args"], "error": r["error"]} for r in rows if r["rc"] == 1],
                                "wall_s": round(time.perf_counter() - t0, 1)})
    return 1 if broken else 0


if __name__ == "__main__":
    sys.exit(main())
