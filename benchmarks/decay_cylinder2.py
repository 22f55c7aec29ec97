"""cylinder2's free heave decay in axisymmetric SPH (wecpipe decay, [DC-1]) at several D/dp:
natural period against the BEM's 2 pi sqrt((m + A33) / K33), the decay's linear damping
against the BEM's B33, and the Cd from the decay against the experiment's 1.4 and the paper's
SPH 1.5 (SPEC section 1). Runs are stored in results/bench_decay and read back on a rerun.

    python benchmarks/decay_cylinder2.py [D/dp ...]      (default 10 20)

Cost at about 1.0e6 particle-steps/s on two cores: D/dp = 10 is 5.7k particles and 34k steps
(3 min); D/dp = 20 21k particles and 68k steps (25 min); D/dp = 40 would be about 85k
particles and 136k steps (about 3 h: not run).
"""
import sys

from _common import ROOT, cli_json, update

EXPERIMENT_CD, PAPER_SPH_CD = 1.4, 1.5


def main(resolutions):
    rows = []
    for n in resolutions:
        r = cli_json(["decay", "cases/cylinder2.toml", "--dim", "axi", "--d-over-dp", n, "--offset", "0.06",
                      "--periods", 6, "--json", "-q", "--out", ROOT / "results" / "bench_decay"])
        row = {"d_over_dp": r["d_over_dp"], "dp": r["dp"], "particles": r["particles"], "steps": r["steps"],
               "wall_time_s": r["wall_time_s"], "offset": r["offset"],
               "natural_period": r.get("natural_period"), "damped_period": r.get("damped_period"),
               "zeta": r.get("zeta"), "added_mass": r.get("added_mass"), "b_linear": r.get("b_linear"),
               "drag_coefficient": r.get("drag_coefficient"), "kc_range": r.get("kc_range"),
               "decrement_fit": r.get("decrement_fit"), "equilibrium": r.get("equilibrium"),
               "energy_residual": r["energy_books"]["relative_residual"], "bem": r["bem"]}
        if row["natural_period"] and r["bem"]:
            row["period_error"] = row["natural_period"] / r["bem"]["natural_period"] - 1
        print(f"D/dp = {row['d_over_dp']:.3g}: T_n = {row['natural_period']:.4g} s "
              f"(BEM {r['bem']['natural_period']:.4g} s, {100 * row.get('period_error', float('nan')):+.2f} %), "
              f"B = {row['b_linear']:.3g} N s/m (BEM B33 {r['bem']['radiation_damping']:.3g}), "
              f"Cd = {row['drag_coefficient']:.3g} (experiment {EXPERIMENT_CD}, paper SPH {PAPER_SPH_CD}), "
              f"{row['particles']} particles, {row['wall_time_s']:.0f} s", flush=True)
        rows.append(row)

    def build(old):
        from _common import merge_rows
        return {"case": "cylinder2", "geometry": "axi", "experiment_cd": EXPERIMENT_CD,
                "paper_sph_cd": PAPER_SPH_CD,
                "rows": merge_rows(old.get("rows", []), rows, key=lambda r: r["d_over_dp"])}
    update("decay_cylinder2", build)


if __name__ == "__main__":
    main([float(a) for a in sys.argv[1:]] or [10.0, 20.0])
