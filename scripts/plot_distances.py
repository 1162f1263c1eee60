#!/usr/bin/python3
"""Plot of distances over time, like the paper's Fig. 9 (run by ssch-check --plot).

usage: plot_distances.py DATA.csv OUT.png [TITLE]
DATA.csv has the columns t,state,plain,realtime,brake: the smallest distance of the bodies at the
current state, of their swept volumes (plain algorithm) and the real-time bound, in m.
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    data, out = sys.argv[1], sys.argv[2]
    title = sys.argv[3] if len(sys.argv) > 3 else ""
    rows = list(csv.DictReader(open(data)))
    t = [float(r["t"]) for r in rows]
    series = [
        ("state", "bodies at the current state", "tab:red"),
        ("plain", "swept volumes (plain, Sec. III)", "tab:green"),
        ("realtime", "real-time bound (Sec. IV)", "tab:blue"),
    ]
    fig, ax = plt.subplots(figsize=(9, 4.5), dpi=110)
    for key, label, color in series:
        ax.plot(t, [100 * float(r[key]) for r in rows], label=label, color=color, lw=1.4)
    brake = [r["brake"] == "1" for r in rows]
    for k, b in enumerate(brake):
        if b:
            lo = t[k] - (t[1] - t[0] if len(t) > 1 else 0) / 2
            hi = t[k] + (t[1] - t[0] if len(t) > 1 else 0) / 2
            ax.axvspan(lo, hi, color="0.85", lw=0, zorder=0)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("smallest distance [cm]")
    ax.set_title(f"{title}: distances over time (grey: brake)" if title else "distances over time")
    ax.grid(alpha=0.3)
    ax.set_ylim(bottom=0)
    ax.legend(loc="upper right")
    fig.tight_layout()
    fig.savefig(out, format="png")


if __name__ == "__main__":
    main()
