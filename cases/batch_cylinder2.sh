#!/usr/bin/env bash
# Batch example: cylinder2 power sweeps for several wave heights, run in parallel,
# then one summary line per height from the --json output (needs only Python).
#   bash cases/batch_cylinder2.sh [OUT]     (.venv's wecpipe, else on PATH, or WECPIPE=path/to/wecpipe)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
out="${1:-results/batch_cylinder2}"
# the repository's own environment (scripts/setup.sh) when there is one, else wecpipe on PATH
default="$here/../.venv/bin/wecpipe"
[ -x "$default" ] || default=wecpipe
wecpipe="${WECPIPE:-$default}"
mkdir -p "$out"
"$wecpipe" bem "$here/cylinder2.toml" > /dev/null          # solve (or find) the BEM coefficients once
printf '%s\n' 0.05 0.10 0.15 0.20 | xargs -P "$(nproc)" -I{} sh -c \
  "\"$wecpipe\" power-sweep \"$here/cylinder2.toml\" --pto linear --height {} --json --out \"$out/H{}\" > \"$out/H{}.json\""
for f in "$out"/H*.json; do
  python3 - "$f" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
for c in d["curves"]:
    print(f"H = {d['height']:.2f} m, Cd = {c['cd']:g}: P_max = {c['power_max']:.3f} W at B_pto = "
          f"{c['damping_opt_argmax']:.1f} N s/m (formula {c['damping_opt_formula']:.1f})")
PY
done
