"""Cylinder2 (H = 0.15 m, T = 1.2 s, Cd = 1.5), power against PTO
setting (linear and Coulomb) from the time-domain and frequency-domain models,
with the relative difference per point, and the wall time of 100 wave periods.

    python benchmarks/study_td_vs_fd.py
"""
import time

import numpy as np

from _common import HERE, ROOT, write

from wecpipe.models import freqdomain as fd
from wecpipe.bem import hydro
from wecpipe.models import sweeps
from wecpipe.models import timedomain as td
from wecpipe.cases import load_case

case = load_case(ROOT / "cases" / "cylinder2.toml")
coeffs, _ = hydro.bem(case)
H, T, CD = 0.15, 1.2, 1.5
w = 2 * np.pi / T

kernel = td.radiation_kernel(coeffs, T / case.time_domain.steps_per_period, case.time_domain.kernel_duration)
t0 = time.perf_counter()
for _ in range(3):
    td.simulate(case, coeffs, w, H, CD, pto="linear", setting=30.0, periods=100, kernel=kernel)
t100 = (time.perf_counter() - t0) / 3
print(f"100 wave periods ({100 * case.time_domain.steps_per_period} steps, kernel of {len(kernel.values)} samples): "
      f"{1e3 * t100:.1f} ms")

out = {"wall_time_100_periods_s": t100, "height": H, "period": T, "cd": CD}
for pto, settings in (("linear", np.linspace(2, 120, 60)), ("coulomb", np.linspace(0.5, 18, 36))):
    res = sweeps.power_sweep(case, coeffs, height=H, period=T, pto=pto, settings=settings, cds=[CD],
                             methods=["fd", "td"])
    pf, pt = res["curves"][0]["power"], res["curves"][1]["power"]
    with np.errstate(divide="ignore", invalid="ignore"):
        rel = np.where(pf > 0, (pt - pf) / pf, np.nan)
    i_fd = int(np.argmax(pf))
    i_td = int(np.argmax(pt))
    print(f"{pto}: FD optimum {pf[i_fd]:.4g} W at {settings[i_fd]:.4g}; TD optimum {pt[i_td]:.4g} W at "
          f"{settings[i_td]:.4g}; TD/FD - 1 at the FD optimum: {100 * rel[i_fd]:+.2f} %")
    out[pto] = {"settings": settings, "power_fd": pf, "power_td": pt, "relative_difference": rel,
                "fd_optimum": [settings[i_fd], pf[i_fd]], "td_optimum": [settings[i_td], pt[i_td]],
                "difference_at_fd_optimum": rel[i_fd],
                "amplitude_fd": res["curves"][0]["amplitude"], "amplitude_td": res["curves"][1]["amplitude"]}

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
fig, axes = plt.subplots(2, 2, figsize=(11, 7))
for j, pto in enumerate(("linear", "coulomb")):
    d = out[pto]
    ax = axes[0, j]
    ax.plot(d["settings"], d["power_fd"], label="frequency domain [FD-5/7]")
    ax.plot(d["settings"], d["power_td"], "--", label="time domain (Cummins)")
    ax.set_ylabel("mean power [W]")
    ax.set_title(f"cylinder2, {pto} PTO, H = {H} m, T = {T} s, Cd = {CD}")
    ax.legend()
    ax.grid(alpha=0.3)
    ax = axes[1, j]
    ax.plot(d["settings"], 100 * d["relative_difference"])
    ax.set_xlabel("PTO damping [N s/m]" if pto == "linear" else "Coulomb force [N]")
    ax.set_ylabel("TD / FD - 1 [%]")
    ax.grid(alpha=0.3)
fig.tight_layout()
fig.savefig(HERE / "study_td_vs_fd.png", dpi=110)
print(f"wrote {HERE / 'study_td_vs_fd.png'}")
write("study_td_vs_fd", out)
