#!/usr/bin/env python3
"""Speed and vertical acceleration of a drive: `plot_drive.py truth_full.csv drive.png`.

Reads the columns written by `raydar drive` (t, velocity in W, acceleration in W) and draws the
horizontal speed and the vertical acceleration a_z (world frame, gravity excluded) over time.
"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def main(argv):
    if len(argv) != 3:
        sys.stderr.write("usage: plot_drive.py truth_full.csv drive.png\n")
        return 2
    data = np.genfromtxt(argv[1], delimiter=",", names=True)
    t = data["t"]
    speed_kmh = 3.6 * np.hypot(data["vx_W"], data["vy_W"])
    az = data["az_W"]
    fig, (ax1, ax2) = plt.subplots(2, 1, sharex=True, figsize=(10, 6))
    ax1.plot(t, speed_kmh, lw=0.8)
    ax1.set_ylabel("speed [km/h]")
    moving = speed_kmh > 0.36
    mean = speed_kmh.mean() if len(t) else 0.0
    ax1.set_title(f"mean {mean:.1f} km/h over {t[-1]:.0f} s"
                  + (f", {speed_kmh[moving].mean():.1f} km/h while moving" if moving.any() else ""))
    ax1.grid(alpha=0.3)
    ax2.plot(t, az, lw=0.6, color="tab:red")
    ax2.set_ylabel("vertical accel. a_z [m/s²]")
    ax2.set_xlabel("t [s]")
    ax2.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(argv[2], dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
