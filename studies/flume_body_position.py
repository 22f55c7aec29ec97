"""Where does the floating section's off-frequency heave in the flume come from?

The 2D box section of tests/test_waves.py (BODY_FLUME: depth 0.15 m, T = 0.45 s, kd = 3.0,
H = 0.02 m at H/dp = 2, the body 6 dp wide and deep, linear PTO 20 N s/m per metre, 24 periods,
no active absorption) heaves with broad content below the wave frequency and its per-period
amplitude wanders (docs/waves.md, "The body in the flume"). Hypothesis: a standing wave between
the paddle and the body's front face, the mode k_n L = n pi next to the wave's, excited by the
start-up. It predicts that the content moves with the body's distance L from the paddle as
omega_n = sqrt(g k_n tanh(k_n d)). This study moves the body (in wavelengths from the paddle)
and lengthens the paddle's ramp, and prints, from the wave's arrival (group speed) plus two
periods: the heave spectrum's largest peak between 0.5 and 0.88 of the wave frequency and its
height over the peak at the wave frequency (Hann window), the predicted modes, and the range of
the per-period heave amplitude.

    python studies/flume_body_position.py [--runs 1.5:2,1.0:2,2.0:2,1.5:6]

Each run (position:ramp periods) takes about 95 s on two threads. Writes flume_body_position.json.
"""
from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np

import _study  # noqa: F401  (first: the benchmarks' helpers on the path)
from _common import merge_rows, update

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from test_waves import BODY_FLUME  # noqa: E402

from wecpipe.cases import parse_case  # noqa: E402
from wecpipe.floating import body as fbody  # noqa: E402
from wecpipe.waves import flume, tank  # noqa: E402

PERIODS, B_PTO, LOW_BAND = 24, 20.0, (0.5, 0.88)


def _omega(k, depth, g=9.81):
    return math.sqrt(g * k * math.tanh(k * depth))


def measure(position, ramp):
    tank.BODY_WAVELENGTHS = position   # the flume's layout constant, for this run only
    try:
        case = parse_case(BODY_FLUME, "flume_body.toml")
        fl = tank.setup(case, h_over_dp=2, periods=PERIODS, ramp_periods=ramp, body=True, absorption=False)
    finally:
        tank.BODY_WAVELENGTHS = 1.5
    b = case.body
    m = case.water.density * b.diameter * b.draft
    r = flume.run(fl, PERIODS * fl.period, floating=flume.FloatingSpec(m, fbody.PtoSpec(damping=B_PTO)))
    t, z = np.asarray(r.body["time"]), np.asarray(r.body["heave"])
    w, k, d = 2 * math.pi / fl.period, fl.wavenumber, fl.depth
    cg = 0.5 * w / k * (1 + 2 * k * d / math.sinh(2 * k * d))
    t0 = fl.x_body / cg + 2 * fl.period
    keep = t >= t0
    tt = np.linspace(t[keep][0], t[keep][-1], 4096)
    zz = np.interp(tt, t[keep], z[keep])
    spec = np.abs(np.fft.rfft((zz - zz.mean()) * np.hanning(tt.size)))
    f = np.fft.rfftfreq(tt.size, tt[1] - tt[0]) * 2 * math.pi / w
    low = (f > LOW_BAND[0]) & (f < LOW_BAND[1])
    at_wave = spec[(f > 0.95) & (f < 1.05)].max()
    amps, t1 = [], t[keep][0]
    while t1 + fl.period <= t[-1]:
        s = (t >= t1) & (t < t1 + fl.period)
        amps.append(0.5 * np.ptp(z[s]))
        t1 += fl.period
    gap = fl.x_body - 0.5 * b.diameter   # paddle face to the body's front face
    modes = [round(_omega(n * math.pi / gap, d) / w, 3) for n in range(1, 12)]
    return {"position_wavelengths": position, "ramp_periods": ramp, "x_body": fl.x_body, "gap": gap,
            "low_peak": round(float(f[low][np.argmax(spec[low])]), 3),
            "low_over_wave": round(float(spec[low].max() / at_wave), 3),
            "modes_in_band": [x for x in modes if 0.5 < x < 1.3],
            "resolution": round(float(fl.period / (tt[-1] - tt[0])), 3),
            "amplitude_mm": [round(1e3 * min(amps), 3), round(1e3 * max(amps), 3)], "wall_s": round(r.wall_time, 1)}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--runs", default="1.5:2,1.0:2,2.0:2,1.5:6", help="position:ramp, ... (wavelengths, periods)")
    a = ap.parse_args(argv)
    rows = []
    for item in a.runs.split(","):
        pos, ramp = (float(x) for x in item.split(":"))
        row = measure(pos, ramp)
        rows.append(row)
        print(f"body at {pos:g} wavelengths, ramp {ramp:g} periods: low-band peak at {row['low_peak']:.3f} omega "
              f"({row['low_over_wave']:.2f} of the wave's; bins of {row['resolution']:.3f}), modes "
              f"{row['modes_in_band']}, per-period heave {row['amplitude_mm'][0]:.2f}-{row['amplitude_mm'][1]:.2f} mm, "
              f"{row['wall_s']:.0f} s", flush=True)
    update("flume_body_position", lambda old: {"rows": merge_rows(old.get("rows", []), rows,
                                                                   lambda r: (r["position_wavelengths"], r["ramp_periods"]))})


if __name__ == "__main__":
    main()
