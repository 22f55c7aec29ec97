"""The empty 2D flume of cylinder2's wave (H = 0.15 m, T = 1.2 s, depth 1 m; wecpipe waves):
wave height and period at every gauge against the target, and the beach's reflection
coefficient [WV-4], at the H/dp given. Runs are stored in results/bench_flume.

    python benchmarks/flume_cylinder2.py [H/dp ...]      (default 5)

Cost with the tank's default numerics (h = 2 sqrt(2) dp, about 100 neighbours; 5.9e5
particle-steps/s on two cores): H/dp = 5 is 12.6k particles and 40k steps over 12 periods
(14 min alone); H/dp = 8 about 32k particles and 64k steps (about an hour).
"""
import sys

from _common import ROOT, cli_json, merge_rows, update


def main(resolutions):
    rows = []
    for n in resolutions:
        r = cli_json(["waves", "cases/cylinder2.toml", "--h-over-dp", n, "--periods", 12, "--json", "-q",
                      "--out", ROOT / "results" / "bench_flume"])
        row = {"h_over_dp": r["height_target"] / r["dp"], "dp": r["dp"], "particles": r["particles"],
               "steps": r["steps"], "wall_time_s": r["wall_time_s"], "wavelength": r["wavelength"],
               "gauges": {k: {"x": g["x"], "height_ratio": g.get("height_ratio"), "period_ratio": g.get("period_ratio")}
                          for k, g in r["gauges"].items()},
               "reflection": r["reflection"]}
        print(f"H/dp = {row['h_over_dp']:.3g}: " + ", ".join(
            f"{k} (x = {g['x']:.2f} m) H {100 * (g['height_ratio'] - 1):+.1f} %" for k, g in row["gauges"].items()
            if g["height_ratio"] is not None)
            + (f"; K_r = {r['reflection']['coefficient']:.3f}" if r["reflection"] else "")
            + f"; {row['particles']} particles, {row['wall_time_s']:.0f} s", flush=True)
        rows.append(row)
    update("flume_cylinder2", lambda old: {"case": "cylinder2", "height": 0.15, "period": 1.2,
                                           "rows": merge_rows(old.get("rows", []), rows, key=lambda r: r["h_over_dp"])})


if __name__ == "__main__":
    main([float(a) for a in sys.argv[1:]] or [5.0])
