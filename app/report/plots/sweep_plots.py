#!/usr/bin/env python3
"""Plots of a raydar sweep: each metric against each axis per method, with the 5–95 % band over
seeds, and a heat map per method and metric for two-axis sweeps. Usage: sweep_plots.py OUT"""
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def as_float(s):
    try:
        return float(s)
    except (TypeError, ValueError):
        return None


def main(out):
    plan = json.load(open(os.path.join(out, "plan.json")))
    axes = [a["key"] for a in plan["axes"]]
    metrics = plan["metrics"]
    rows = list(csv.DictReader(open(os.path.join(out, "summary.csv"))))
    os.makedirs(os.path.join(out, "plots"), exist_ok=True)
    methods = sorted({r["method"] for r in rows})
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    written = []
    for metric in metrics:
        for ai, axis in enumerate(axes):
            fig, ax = plt.subplots(figsize=(7, 4.2))
            numeric = all(as_float(r[axis]) is not None for r in rows)
            for mi, m in enumerate(methods):
                pts = [r for r in rows if r["method"] == m and r[metric + ":median"] != ""]
                # Other axes: average the medians over them (one line per method against this axis).
                by_x = {}
                for r in pts:
                    by_x.setdefault(r[axis], []).append(r)
                xs = sorted(by_x, key=lambda v: as_float(v) if numeric else v)
                med = [sum(float(r[metric + ":median"]) for r in by_x[x]) / len(by_x[x]) for x in xs]
                lo = [sum(float(r[metric + ":p05"]) for r in by_x[x]) / len(by_x[x]) for x in xs]
                hi = [sum(float(r[metric + ":p95"]) for r in by_x[x]) / len(by_x[x]) for x in xs]
                xv = [as_float(x) for x in xs] if numeric else list(range(len(xs)))
                c = colours[mi % len(colours)]
                ax.plot(xv, med, "o-", color=c, label=m, lw=1.6, ms=4)
                ax.fill_between(xv, lo, hi, color=c, alpha=0.15, lw=0)
                if not numeric:
                    ax.set_xticks(xv)
                    ax.set_xticklabels(xs, rotation=20)
            ax.set_xlabel(axis)
            ax.set_ylabel(metric)
            ax.set_title(f"{plan['name']}: {metric} vs {axis} (median, 5–95 % over seeds)", fontsize=10)
            ax.grid(alpha=0.3)
            ax.legend(fontsize=8, ncol=2)
            fig.tight_layout()
            name = f"{metric}_vs_{axis}.png".replace("/", "_")
            fig.savefig(os.path.join(out, "plots", name), dpi=110)
            plt.close(fig)
            written.append(name)
        if len(axes) == 2:
            xa, ya = axes
            for m in methods:
                pts = [r for r in rows if r["method"] == m and r[metric + ":median"] != ""]
                if not pts:
                    continue
                xs = sorted({r[xa] for r in pts}, key=lambda v: (as_float(v) is None, as_float(v) or 0, v))
                ys = sorted({r[ya] for r in pts}, key=lambda v: (as_float(v) is None, as_float(v) or 0, v))
                grid = [[math.nan for _ in xs] for _ in ys]
                for r in pts:
                    grid[ys.index(r[ya])][xs.index(r[xa])] = float(r[metric + ":median"])
                fig, ax = plt.subplots(figsize=(6, 4.5))
                im = ax.imshow(grid, origin="lower", aspect="auto", cmap="viridis")
                ax.set_xticks(range(len(xs)))
                ax.set_xticklabels(xs)
                ax.set_yticks(range(len(ys)))
                ax.set_yticklabels(ys)
                ax.set_xlabel(xa)
                ax.set_ylabel(ya)
                for yi in range(len(ys)):
                    for xi in range(len(xs)):
                        if not math.isnan(grid[yi][xi]):
                            ax.text(xi, yi, f"{grid[yi][xi]:.3g}", ha="center", va="center", color="w", fontsize=8)
                fig.colorbar(im, ax=ax, label=metric)
                ax.set_title(f"{m}: median {metric}", fontsize=10)
                fig.tight_layout()
                name = f"heatmap_{m}_{metric}.png".replace("/", "_")
                fig.savefig(os.path.join(out, "plots", name), dpi=110)
                plt.close(fig)
                written.append(name)
    print(f"wrote {len(written)} plots to {os.path.join(out, 'plots')}")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: sweep_plots.py OUT")
    main(sys.argv[1])
