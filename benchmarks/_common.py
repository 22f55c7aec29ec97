"""Helpers for benchmark scripts: figures are printed and written as JSON beside the script."""
import contextlib
import fcntl
import json
import os
import platform
import subprocess
import sys
import time
from pathlib import Path

BENCHMARKS = Path(__file__).resolve().parent
ROOT = BENCHMARKS.parent
HERE = BENCHMARKS   # where read/write/update keep the JSON; studies/_study.py points it at studies/


def machine():
    return {"cpus": os.cpu_count(), "platform": platform.platform(), "python": platform.python_version(),
            "date": time.strftime("%Y-%m-%d %H:%M")}


class CorruptJson(Exception):
    """A benchmark's JSON exists but does not parse."""


def read(name, folder=None):
    """The JSON a benchmark wrote earlier (folder, default HERE, / name.json), or {} when there is none. A file
    that exists but does not parse raises CorruptJson: treating it as empty would let `update`
    write back only the new rows and lose every earlier one (the writes are atomic, so a corrupt
    file means someone edited it; mend or remove it by hand)."""
    path = (folder or HERE) / f"{name}.json"
    try:
        text = path.read_text()
    except FileNotFoundError:
        return {}
    try:
        return json.loads(text)
    except ValueError as e:
        raise CorruptJson(f"{path}: not valid JSON ({e}); mend or remove it, the benchmark will not overwrite it") from None


def merge_rows(old, new, key):
    """Rows of a benchmark table: `new` replaces the rows of `old` with the same key(row), the
    rest are kept (a rerun of some points keeps the others); sorted by key."""
    rows = {key(r): r for r in old}
    rows.update({key(r): r for r in new})
    return [rows[k] for k in sorted(rows)]


def write(name, data):
    from wecpipe.io import write_json
    path = HERE / f"{name}.json"
    write_json(path, {"machine": machine(), **data})
    print(f"wrote {path}")
    return path


@contextlib.contextmanager
def locked(name):
    """Exclusive lock on the writers of HERE / name.json (the file .name.lock beside it; closing
    it releases the lock). Two runs of one benchmark side by side each read the JSON at their
    start; a writer that wrote back those rows dropped the other's new ones."""
    with open(HERE / f".{name}.lock", "a") as fh:
        fcntl.flock(fh, fcntl.LOCK_EX)
        yield


def update(name, build):
    """Read-modify-write of HERE / name.json under `locked(name)`: build(doc on disk now, {} when
    there is none) returns the new document, which is written (with `machine`) and returned. Use
    it, not read() then write(), wherever another run may have written rows meanwhile."""
    with locked(name):
        data = build(read(name))
        write(name, data)
    return data


def best_of(fn, n=5):
    ts = []
    for _ in range(n):
        t0 = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t0)
    return min(ts)


class CliFailed(Exception):
    """A wecpipe command exited non-zero; the message is the last line of its stderr."""


def cli_json(args, capture_stderr=False):
    """Run `wecpipe ARGS` with this Python from the repository root (the command is echoed) and
    return the JSON object of its last non-empty stdout line: with --json the CLI prints that
    object last; anything printed before it is shown, not parsed. Progress on stderr passes
    through to the terminal unless capture_stderr. A non-zero exit raises CliFailed with the last
    line the command wrote to stderr (its error message); a command killed by a signal or
    interrupted (exit 130) raises KeyboardInterrupt, so the caller records nothing for it."""
    import threading
    args = [str(a) for a in args]
    print("$ wecpipe " + " ".join(args), flush=True)
    p = subprocess.Popen([sys.executable, "-m", "wecpipe.cli", *args], cwd=ROOT, stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    out = []
    reader = threading.Thread(target=lambda: out.append(p.stdout.read()))   # no deadlock on a full pipe
    reader.start()
    tail = ""
    for chunk in iter(lambda: p.stderr.read(256), ""):
        if not capture_stderr:
            sys.stderr.write(chunk)
            sys.stderr.flush()
        tail = (tail + chunk)[-4000:]
    reader.join()
    if p.wait() < 0 or p.returncode == 130:
        # killed by a signal (a machine stopped, a kill -9) or stopped by Ctrl-C / SIGTERM (130,
        # its state in its checkpoint): not a failed run, so no row is to record it; a row
        # with an error status would have marked the point as done and kept a rerun from it
        how = f"signal {-p.returncode}" if p.returncode < 0 else "interrupted"
        raise KeyboardInterrupt(f"wecpipe {args[0]} stopped ({how}); the same command continues it")
    if p.returncode != 0:
        err = [ln for ln in tail.replace("\r", "\n").splitlines() if ln.strip()]
        raise CliFailed(err[-1].strip() if err else f"exit status {p.returncode}")
    lines = [ln for ln in "".join(out).splitlines() if ln.strip()]
    if not lines:
        raise CliFailed("no JSON object on stdout")
    if len(lines) > 1:
        print("(stdout before the JSON: " + repr("\n".join(lines[:-1])[:500]) + ")", flush=True)
    return json.loads(lines[-1])
