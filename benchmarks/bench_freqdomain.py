"""Wall time of a 201-point power sweep and a 60-period RAO with
cached BEM (in-process and whole CLI call), and of a cold 40-frequency BEM solve.

    python benchmarks/bench_freqdomain.py
"""
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

from _common import ROOT, best_of, write

from wecpipe.bem import hydro
from wecpipe.models import sweeps
from wecpipe.cases import load_case

case = load_case(ROOT / "cases" / "cylinder2.toml")

# cold solve in an empty cache folder
cold_dir = tempfile.mkdtemp(prefix="wecpipe_cold_")
os.environ["WECPIPE_CACHE"] = cold_dir
t0 = time.perf_counter()
coeffs, info = hydro.bem(case)
cold = time.perf_counter() - t0
print(f"cold BEM solve, {case.bem.n_omega} frequencies, {coeffs.extra.get('panels')} hull panels: {cold:.1f} s")

cds = [0.0, 1.5]
t_lin = best_of(lambda: sweeps.power_sweep(case, coeffs, height=0.15, period=1.2, pto="linear",
                                           settings=np.linspace(0, 300, 201), cds=cds))
t_cou = best_of(lambda: sweeps.power_sweep(case, coeffs, height=0.15, period=1.2, pto="coulomb",
                                           settings=np.linspace(0, 16, 201), cds=cds))
t_rao = best_of(lambda: sweeps.rao(case, coeffs, height=0.08, periods=np.linspace(0.6, 3.0, 60),
                                   pto_damping=0.0, cds=cds))
print(f"201-point power sweep, linear PTO, Cd = 0 and 1.5 (in-process): {1e3 * t_lin:.1f} ms")
print(f"201-point power sweep, Coulomb PTO, Cd = 0 and 1.5 (in-process): {1e3 * t_cou:.1f} ms")
print(f"60-period RAO, Cd = 0 and 1.5 (in-process): {1e3 * t_rao:.1f} ms")

exe = [sys.executable, "-m", "wecpipe.cli"]


def cli(args):
    t0 = time.perf_counter()
    subprocess.run(exe + args, check=True, stdout=subprocess.DEVNULL)
    return time.perf_counter() - t0


c2 = str(ROOT / "cases" / "cylinder2.toml")
t_cli_p = min(cli(["power-sweep", c2, "--range", "0:300:201", "--json"]) for _ in range(3))
t_cli_r = min(cli(["rao", c2, "--periods", "0.6:3:60", "--json"]) for _ in range(3))
print(f"whole CLI call, power-sweep 201 points: {t_cli_p:.2f} s; rao 60 periods: {t_cli_r:.2f} s")

write("bench_freqdomain", {
    "cold_bem_solve_s": cold, "bem_frequencies": case.bem.n_omega, "hull_panels": coeffs.extra.get("panels"),
    "power_sweep_linear_201_ms": 1e3 * t_lin, "power_sweep_coulomb_201_ms": 1e3 * t_cou,
    "rao_60_ms": 1e3 * t_rao, "cli_power_sweep_s": t_cli_p, "cli_rao_s": t_cli_r,
    "targets": {"in_process_ms": 50, "cli_s": 1.5},
})
