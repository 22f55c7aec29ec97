"""The inputs of fuzz_campaign.py: mutated case files and command lines, drawn from a seeded
random.Random so a campaign can be repeated exactly. The bases are the shipped cases made cheap
(coarse panels, short SPH runs), so that a mutation the loaders accept also runs to its end in
seconds and what it writes can be checked."""
from __future__ import annotations

import copy
import math
import tomllib

from _common import ROOT

# the values a user might type or a script might write
NUMBERS = [0, -1, 1, 2, 0.5, 1e-300, 5e-324, 1e300, -1e300, 10 ** 40, -10 ** 40, 10 ** 400, 0.0, -0.0,
           math.nan, math.inf, -math.inf, 3, 17, 1000, 0.001, 12345678901234567890]
STRINGS = ["", "x", "inf", "nan", "1.5", "../../escape", "a/b", "/tmp/wecpipe_escape_abs", "x" * 300,
           "time", "é", "\u0000", "CON", ".", "..", " ", "cylinder", "linear", "coulomb", "mdbc", "axi"]
OPTION_NUMBERS = ["0", "-1", "1e-300", "1e300", "nan", "inf", "-inf", "", "x", "1,2", "1e400", "10" * 200,
                  "0.5", "1.2", "2", "35"]
RANGES = ["0.8:2.5:5", "0:30:4", "2.5:0.8:5", "1:2:1", "1:2:0", "1:2:1e9", "x", "", "1:2", "1:2:3:4",
          "nan:2:3", "-1:2:3", "1:inf:3", "0.5:3:100001", "1:2:10000000"]
OUTS = ["", "..", "../../escape_out", "/proc/nonexistent/out", "out/../../x", "case.toml"]


def _cheap(name):
    """A shipped case, parsed, with its costly settings turned down."""
    doc = tomllib.loads((ROOT / "cases" / name).read_text())
    if "bem" in doc:
        b = doc["body"]
        size = min(b.get("draft", b["diameter"] / 2), b["diameter"] / 2) / 2.2   # within the mesh rule, coarse
        doc["bem"].update(panel_size=max(doc["bem"]["panel_size"], size), n_omega=16)
        doc.setdefault("time_domain", {}).update(periods=12, ramp_periods=3)
        doc.setdefault("pto", {})["n"] = 21
        doc.setdefault("waves", {})["rao_n"] = 12
        doc.setdefault("forced_heave", {}).update(d_over_dp=8, periods=2, analysis_periods=1)
    else:
        doc["run"].update(end_time=0.01, output_interval=0.005, gauge_interval=0.002)
        doc["solver"]["dp"] = max(doc["solver"]["dp"], 0.01 if doc["solver"].get("dim", 2) == 2 else 0.025)
    return doc


BODY_BASES = ["cylinder2.toml", "sphere.toml", "cylinder1.toml"]
SPH_BASES = ["dambreak2d.toml", "hydrostatic2d.toml", "dambreak3d.toml"]


def toml_value(v):
    """v written as a TOML value (inline tables and arrays for dicts and lists)."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        return "nan" if math.isnan(v) else ("inf" if v == math.inf else "-inf" if v == -math.inf else repr(v))
    if isinstance(v, str):
        return '"' + "".join(c if c.isprintable() and c not in '"\\' else f"\\u{ord(c):04x}" for c in v) + '"'
    if isinstance(v, list):
        return "[" + ", ".join(toml_value(x) for x in v) + "]"
    return "{" + ", ".join(f'"{k}" = {toml_value(x)}' for k, x in v.items()) + "}"


def toml_text(doc):
    top = [f"{k} = {toml_value(v)}" for k, v in doc.items() if not isinstance(v, (dict, list)) or
           (isinstance(v, list) and not all(isinstance(x, dict) for x in v)) or v == []]
    tables = []
    for k, v in doc.items():
        if isinstance(v, dict):
            tables.append(f"[{k}]\n" + "\n".join(f'"{kk}" = {toml_value(vv)}' for kk, vv in v.items()))
        elif isinstance(v, list) and v and all(isinstance(x, dict) for x in v):
            tables += [f"[[{k}]]\n" + "\n".join(f'"{kk}" = {toml_value(vv)}' for kk, vv in x.items()) for x in v]
    return "\n".join(top + tables) + "\n"


def _value(rng, depth=0):
    r = rng.random()
    if r < 0.45:
        return rng.choice(NUMBERS)
    if r < 0.6:
        return rng.uniform(-10, 10) * 10 ** rng.randint(-8, 8)
    if r < 0.8:
        return rng.choice(STRINGS)
    if r < 0.85:
        return rng.choice([True, False])
    if r < 0.95 or depth > 2:
        return [_value(rng, depth + 1) for _ in range(rng.randint(0, 4))]
    return {rng.choice("abc"): _value(rng, depth + 1) for _ in range(rng.randint(1, 2))}


def _fields(doc):
    """(path, key) of every scalar-or-array field, tables and arrays of tables included."""
    out = []
    for k, v in doc.items():
        if isinstance(v, dict):
            out += [((k,), kk) for kk in v]
        elif isinstance(v, list) and v and all(isinstance(x, dict) for x in v):
            out += [((k, i), kk) for i, x in enumerate(v) for kk in x]
        else:
            out.append(((), k))
    return out


def _table(doc, path):
    t = doc
    for p in path:
        t = t[p]
    return t


def mutate_doc(doc, rng):
    """One to three structural mutations of a parsed case: a field replaced (by an extreme value
    or a near-valid one: scaled by 10^k, negated), dropped or added, or a table replaced."""
    new = copy.deepcopy(doc)
    for _ in range(rng.choice([1, 1, 1, 2, 3])):
        fields = _fields(new)
        if not fields:
            break
        path, key = rng.choice(fields)
        table = _table(new, path)
        how = rng.choice(["value", "value", "scale", "scale", "scale", "drop", "add", "table", "gauge"])
        if how == "value":
            table[key] = _value(rng)
        elif how == "scale" and isinstance(table[key], (int, float)) and not isinstance(table[key], bool):
            # mostly a plausible change (a user's edit), sometimes orders of magnitude or the sign
            f = rng.uniform(0.5, 2.0) if rng.random() < 0.6 else rng.choice([10.0 ** rng.randint(-6, 6), -1.0, 0.0])
            v = table[key]
            table[key] = v * f if isinstance(v, float) else (round(v * f) if abs(v) < 1e300 else v * 10)
        elif how == "drop":
            del table[key]
        elif how == "add":
            table[rng.choice(["xyz", "name", "kind", "depth", "end_time", "n"])] = _value(rng)
        elif how == "table" and path:
            parent = _table(new, path[:-1]) if len(path) > 1 else new
            parent[path[-1]] = _value(rng)
        elif how == "gauge" and isinstance(new.get("gauge"), list) and new["gauge"] and \
                isinstance(new["gauge"][0], dict):
            g = copy.deepcopy(new["gauge"][0])
            g["name"] = rng.choice(["time", new["gauge"][0].get("name", "g"), "", "a/b", "../up"])
            new["gauge"].append(g)
    return new


def mutate_bytes(text, rng):
    """A mutation of the file's bytes: bad UTF-8, a cut, a duplicated line, a stray character."""
    data = text.encode()
    how = rng.choice(["utf8", "cut", "dup", "char", "bom"])
    i = rng.randrange(len(data))
    if how == "utf8":
        return data[:i] + bytes([rng.choice([0xff, 0xc3, 0x80, 0xfe])]) + data[i:]
    if how == "cut":
        return data[:i]
    if how == "dup":
        lines = text.splitlines(keepends=True)
        j = rng.randrange(len(lines))
        return "".join(lines[:j + 1] + [lines[j]] + lines[j + 1:]).encode()
    if how == "char":
        return data[:i] + rng.choice([b"=", b"[", b"]", b'"', b"\n", b"#", b"\x00"]) + data[i:]
    return b"\xef\xbb\xbf" + data


BODY_COMMANDS = [["bem"], ["bem", "--json"], ["rao"], ["rao", "--json"], ["power-sweep"], ["power-sweep", "--json"],
                 ["timeseries"], ["timeseries", "--pto", "coulomb"], ["forced-heave", "--dim", "axi", "-q"],
                 ["decay", "--dim", "2", "--periods", "1", "--no-bem", "-q"]]


def case_input(k, rng):
    """The k-th case-file input: (file name, bytes, command words before the case path)."""
    body = rng.random() < 0.55
    base = _cheap(rng.choice(BODY_BASES if body else SPH_BASES))
    if rng.random() < 0.85:
        data = toml_text(mutate_doc(base, rng)).encode()
    else:
        data = mutate_bytes(toml_text(base), rng)
    words = rng.choice(BODY_COMMANDS) if body else ["simulate", "-q"] + rng.choice([[], ["--no-vtk"], ["--json"]])
    return f"case{k}.toml", data, words


COMMAND_OPTIONS = {
    "bem": {"--periods": RANGES, "--export": ["x.nc", "/nonexistent/x.nc", "", "sub/x.nc"], "--no-cache": None,
            "--bem-file": ["missing.nc", "", "case.toml", "."]},
    "rao": {"--height": OPTION_NUMBERS, "--cd": ["0", "1.5", "-1", "nan", "table", "x", ""],
            "--periods": RANGES, "--b-pto": OPTION_NUMBERS, "--method": ["fd", "td", "fd,td", "x", ""],
            "--workers": ["0", "1", "x", "", "-2"]},
    "power-sweep": {"--height": OPTION_NUMBERS, "--period": OPTION_NUMBERS, "--pto": ["linear", "coulomb", "x"],
                    "--cd": ["0", "1.5", "nan", "inf", "table"], "--range": RANGES, "--method": ["fd", "td", "x"]},
    "timeseries": {"--height": OPTION_NUMBERS, "--period": OPTION_NUMBERS, "--pto": ["linear", "coulomb", "x"],
                   "--b-pto": OPTION_NUMBERS, "--cd": ["0", "nan", "inf", "1.5"],
                   "--periods": ["0", "7", "8", "30", "-1", "x", "100000000"]},
    "forced-heave": {"--amplitude": OPTION_NUMBERS, "--period": OPTION_NUMBERS, "--dp": OPTION_NUMBERS,
                     "--d-over-dp": OPTION_NUMBERS, "--periods": ["0", "1", "2", "x", "100000"],
                     "--dim": ["2", "3", "axi", "4"], "--d-over-dp-sweep": ["", "8,10", "x", "0"],
                     "--amplitudes": ["", "0.05,0.1", "nan"], "--body-refine": ["0", "1", "5", "x"]},
    "decay": {"--dim": ["2", "axi", "4"], "--offset": OPTION_NUMBERS, "--offsets": ["0.03,0.06", "", "x", "0,nan"],
              "--d-over-dp": OPTION_NUMBERS, "--periods": ["0", "1", "201", "x"], "--b-pto": OPTION_NUMBERS,
              "--coulomb": OPTION_NUMBERS, "--mass": OPTION_NUMBERS, "--hold": OPTION_NUMBERS},
    "waves": {"--height": OPTION_NUMBERS, "--period": OPTION_NUMBERS, "--h-over-dp": OPTION_NUMBERS,
              "--periods": ["0", "1", "-3", "x", "100000"], "--checkpoint-every": OPTION_NUMBERS},
    "simulate": {"--resume": None, "--no-vtk": None, "--json": None},
}


def command_input(k, rng):
    """The k-th command line: (case file name, case bytes, words, out) with 1 to 3 options drawn
    from the command's table and, one time in six, an odd --out."""
    command = rng.choice(sorted(COMMAND_OPTIONS))
    base = _cheap(rng.choice(SPH_BASES if command == "simulate" else BODY_BASES))
    table = COMMAND_OPTIONS[command]
    words = [command] + (["-q"] if command in ("forced-heave", "decay", "waves", "simulate") else [])
    for opt in rng.sample(sorted(table), rng.randint(1, min(3, len(table)))):
        words += [opt] if table[opt] is None else [opt, rng.choice(table[opt])]
    out = rng.choice(OUTS) if rng.random() < 1 / 6 else "out"
    return f"case{k}.toml", toml_text(base).encode(), words, out
