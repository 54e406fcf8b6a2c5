#!/usr/bin/env python3
"""The table of tests/tools/heading_study.sh: per seed, each method's final heading error (deg),
for a filter its own σ of it at the end, the mean 1-DOF heading NEES and the 9-DOF NEES, and the
final drift; then per method the spread over the seeds and two consistency checks:

* Σ (e_i / σ_i)² over the N seeds against χ²(N)'s two-sided 95 % interval (is the filter's own
  end-of-run σ the size of its actual heading error?);
* with --budget-deg B (the IMU preset's predicted 1σ, docs/ODOMETRY_DOPPLER.md §5): Σ (e_i / B)²
  against the same interval;

and the 3-DOF NEES of the position, velocity and attitude blocks alone (where a 9-DOF excess sits),
with the velocity also in the estimate's own axes (which holds no heading error; odometry/nees.hpp).

usage: heading_table.py OUT [--budget-deg B]
"""
import glob
import json
import math
import os
import statistics
import sys


def chi2_interval(n):
    """Two-sided 95 % interval of χ²(n), by the Wilson–Hilferty cube-root normal approximation."""
    z = 1.959964
    def q(sign):
        return n * (1 - 2 / (9 * n) + sign * z * math.sqrt(2 / (9 * n))) ** 3
    return q(-1), q(+1)


def main():
    args = sys.argv[1:]
    if not args:
        sys.exit(__doc__)
    out = args[0]
    budget = float(args[args.index("--budget-deg") + 1]) if "--budget-deg" in args else None
    runs = []
    for path in glob.glob(os.path.join(out, "s*", "metrics.json")):
        with open(path) as f:
            runs.append(json.load(f))
    if not runs:
        sys.exit(f"heading_table.py: no s*/metrics.json in {out}")
    runs.sort(key=lambda r: r["seed"])
    methods = list(runs[0]["methods"])
    print("| seed | duration s | method | final heading error ° | filter σ ° | heading NEES (1 DOF) | NEES (9 DOF) | "
          "NEES (9 DOF, body velocity) | velocity NEES (3 DOF) world / body | final drift % |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    fmt = lambda v, d=2: "—" if v is None else f"{v:.{d}f}"
    for r in runs:
        for m in methods:
            x = r["methods"][m]
            h = x.get("heading") or {}
            ne = x.get("nees") or {}
            print(f"| {r['seed']} | {r['duration_s']:.0f} | {m} | {fmt(h.get('final_error_deg'))} | "
                  f"{fmt(h.get('final_sigma_deg'))} | {fmt(h.get('nees_mean'))} | {fmt(ne.get('mean'), 1)} | "
                  f"{fmt(ne.get('mean_with_body_velocity'), 1)} | "
                  f"{fmt(ne.get('velocity_mean'))} / {fmt(ne.get('velocity_body_mean'))} | "
                  f"{fmt(x.get('final_drift_pct'))} |")
    n = len(runs)
    lo, hi = chi2_interval(n)
    print()
    print(f"Over {n} seeds (χ²({n}) 95 % interval [{lo:.1f}, {hi:.1f}]):")
    print()
    print("| method | RMS heading error ° | median abs ° | max abs ° | RMS filter σ ° | Σ(e/σ)² | Σ(e/budget)² | median heading NEES | median NEES (9 DOF) |")
    print("|---|---|---|---|---|---|---|---|---|")
    for m in methods:
        e = [r["methods"][m]["heading"]["final_error_deg"] for r in runs if r["methods"][m].get("heading")]
        s = [r["methods"][m]["heading"]["final_sigma_deg"] for r in runs
             if r["methods"][m].get("heading") and r["methods"][m]["heading"]["final_sigma_deg"] is not None]
        hn = [r["methods"][m]["heading"]["nees_mean"] for r in runs
              if r["methods"][m].get("heading") and r["methods"][m]["heading"]["nees_mean"] is not None]
        nn = [r["methods"][m]["nees"]["mean"] for r in runs if r["methods"][m].get("nees")]
        rms = lambda v: math.sqrt(sum(x * x for x in v) / len(v))
        ratio = (f"{sum((a / b) ** 2 for a, b in zip(e, s)):.1f}" if len(s) == len(e) and s else "—")
        vs_budget = f"{sum((a / budget) ** 2 for a in e):.1f}" if budget else "—"
        print(f"| {m} | {rms(e):.2f} | {statistics.median(abs(a) for a in e):.2f} | {max(abs(a) for a in e):.2f} | "
              f"{rms(s):.2f} | {ratio} | {vs_budget} | " if s else
              f"| {m} | {rms(e):.2f} | {statistics.median(abs(a) for a in e):.2f} | {max(abs(a) for a in e):.2f} | — | — | {vs_budget} | ",
              end="")
        print(f"{statistics.median(hn):.2f} | " if hn else "— | ", end="")
        print(f"{statistics.median(nn):.1f} |" if nn else "— |")
    # Where a 9-DOF excess sits: each block's 3-DOF NEES alone (≈ 3 each when consistent).
    blocks = [("position_mean", "position"), ("velocity_mean", "velocity"), ("attitude_mean", "attitude"),
              ("velocity_body_mean", "body-frame velocity")]
    print()
    print("| method | " + " | ".join(f"{name} NEES (3 DOF) median [min–max]" for _, name in blocks) + " |")
    print("|---|" + "---|" * len(blocks))
    for m in methods:
        cells = []
        for key, _ in blocks:
            v = [r["methods"][m]["nees"][key] for r in runs
                 if r["methods"][m].get("nees") and key in r["methods"][m]["nees"]]
            cells.append(f"{statistics.median(v):.2f} [{min(v):.2f}–{max(v):.2f}]" if v else "—")
        print(f"| {m} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
