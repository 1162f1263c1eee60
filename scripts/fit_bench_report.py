#!/usr/bin/python3
"""Tables and plot of the fitter benchmark (run by scripts/bench-fit).

usage: fit_bench_report.py OUT.md OUT.png HEADER.md DATA.csv [DATA.csv ...]
DATA.csv is tests/bench/fit_bench's output: one row per body and method (hull, min-sphere, obb,
pca-capsule, optimal-capsule, and the SSCH fits slp, nlopt-* at each n). Several files (runs at
different n) are merged; a row already given by an earlier file is kept from that file. OUT.md
gets the medians, the targets, the optimizer comparison, the worst cases and the per-link
tables, after HEADER.md (command, date, load; may be empty); OUT.png the median vol/hull
against n per method.
"""
import csv
import statistics
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

# A fit counts as worse than the optimal capsule beyond this relative excess: both are local
# optima computed to a tolerance (the oracle's SLSQP stops at 1e-10 relative, the fitter's SLP
# at its own tolerance), so equal capsules differ by up to ~1e-7.
CAPSULE_TOLERANCE = 1e-6

BASELINES = ["min-sphere", "obb", "pca-capsule", "optimal-capsule"]
LABEL = {
    "hull": "convex hull",
    "min-sphere": "CGAL minimum sphere",
    "obb": "CGAL optimal OBB",
    "pca-capsule": "PCA capsule",
    "optimal-capsule": "optimal capsule",
}


def med(values):
    return statistics.median(values) if values else float("nan")


def quantile(values, q):
    if not values:
        return float("nan")
    s = sorted(values)
    return s[min(len(s) - 1, int(q * (len(s) - 1) + 0.5))]


def main():
    out_md, out_png, header_file, data = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4:]
    header = open(header_file).read()
    rows, seen = [], set()
    for f in data:
        for r in csv.DictReader(open(f)):
            key = (r["robot"], r["link"], r["method"], r["n"])
            if key not in seen:
                seen.add(key)
                rows.append(r)
    for r in rows:
        for key in ("volume", "ratio", "seconds", "hull_volume", "max_excess"):
            r[key] = float(r[key])
        # CPU seconds of the fit (std::clock, one thread); absent from older CSVs.
        r["cpu_seconds"] = float(r["cpu_seconds"]) if r.get("cpu_seconds") else None
        for key in ("n", "restarts", "iterations", "violations", "vertices", "hull_vertices"):
            r[key] = int(r[key])
        r["body"] = f"{r['robot']}/{r['link']}"
    bodies = []
    for r in rows:
        if r["body"] not in bodies:
            bodies.append(r["body"])
    by = {}  # (body, method, n) -> row; baselines keyed with n as in the CSV
    for r in rows:
        by[(r["body"], r["method"], r["n"])] = r
    fitted = [m for m in dict.fromkeys(r["method"] for r in rows)
              if m not in BASELINES and m != "hull"]
    ns = {m: sorted({r["n"] for r in rows if r["method"] == m}) for m in fitted}
    base = {m: {b: next(r for r in rows if r["body"] == b and r["method"] == m) for b in bodies}
            for m in BASELINES}
    robots = list(dict.fromkeys(r["robot"] for r in rows))
    restarts = sorted({r["restarts"] for r in rows if r["method"] == "slp"})
    out = [header.rstrip() + "\n"] if header else []

    def ratios(method, n):
        return [by[(b, method, n)]["ratio"] for b in bodies if (b, method, n) in by]

    def secs(method, n):
        return [by[(b, method, n)]["seconds"] for b in bodies if (b, method, n) in by]

    count = {rb: sum(1 for b in bodies if b.startswith(rb + "/")) for rb in robots}
    out.append(f"{len(bodies)} bodies: " + ", ".join(f"{rb} {count[rb]}" for rb in robots)
               + f"; SLP at {', '.join(map(str, restarts))} restarts, one thread per body.\n")

    # Baselines.
    out.append("\n## Baselines (same run, same hull corners)\n")
    out.append("| method | median vol/hull | p90 | max | median s | bodies missing a vertex "
               "before the exact fix | largest raise [m] |")
    out.append("|---|---|---|---|---|---|---|")
    for m in BASELINES:
        v = [base[m][b]["ratio"] for b in bodies]
        s = [base[m][b]["seconds"] for b in bodies]
        miss = sum(1 for b in bodies if base[m][b]["violations"] > 0)
        raise_m = max(base[m][b]["max_excess"] for b in bodies)
        out.append(f"| {LABEL[m]} | {med(v):.3f} | {quantile(v, 0.9):.3f} | {max(v):.3f} | "
                   f"{med(s):.4f} | {miss} | {raise_m:.1e} |")

    def cpus(method, n):
        return [by[(b, method, n)]["cpu_seconds"] for b in bodies if (b, method, n) in by
                and by[(b, method, n)]["cpu_seconds"] is not None]

    def cpu_text(method, n):
        c = cpus(method, n)
        return f"{med(c):.2f}" if c else "-"

    # SSCH medians per method and n.
    worse = {}
    for m in fitted:
        out.append(f"\n## SSCH, optimizer {m}\n")
        out.append("| n | median vol/hull | p90 | max (link) | median s | max s | median CPU s | "
                   f"links above the optimal capsule (> {CAPSULE_TOLERANCE:g}) | largest excess "
                   "over it | vertices outside before the exact fix |")
        out.append("|---|---|---|---|---|---|---|---|---|---|")
        for n in ns[m]:
            v = ratios(m, n)
            s = secs(m, n)
            worst = max((by[(b, m, n)] for b in bodies if (b, m, n) in by),
                        key=lambda r: r["ratio"])
            excess = {b: by[(b, m, n)]["volume"] / base["optimal-capsule"][b]["volume"] - 1
                      for b in bodies if (b, m, n) in by}
            above = [b for b in excess if n >= 2 and excess[b] > CAPSULE_TOLERANCE]
            worse[(m, n)] = [(b, excess[b]) for b in above]
            most = max(excess, key=excess.get) if n >= 2 else None
            outside = sum(by[(b, m, n)]["violations"] for b in bodies if (b, m, n) in by)
            out.append(f"| {n} | {med(v):.3f} | {quantile(v, 0.9):.3f} | {worst['ratio']:.3f} "
                       f"({worst['body']}) | {med(s):.2f} | {max(s):.2f} | {cpu_text(m, n)} | "
                       f"{len(above) if n >= 2 else '-'} | "
                       + (f"{excess[most]:+.2e} ({most})" if most else "-")
                       + f" | {outside} |")

    # Medians by group: each robot, and mesh links apart from URDF primitives.
    def primitive(b):
        return base["obb"][b]["source"].split(" ")[0] in ("box", "cylinder", "sphere")

    groups = [(rb, [b for b in bodies if b.startswith(rb + "/")]) for rb in robots]
    groups += [("mesh links", [b for b in bodies if not primitive(b)]),
               ("URDF primitive links", [b for b in bodies if primitive(b)])]
    for m in fitted:
        out.append(f"\n## Median vol/hull by group ({m}; OBB and optimal capsule for reference)\n")
        out.append("| group | links | " + " | ".join(f"n={n}" for n in ns[m])
                   + " | OBB | opt cap |")
        out.append("|---|---|" + "---|" * (len(ns[m]) + 2))
        for name, members in groups:
            if not members:
                continue
            cells = [f"{med([by[(b, m, n)]['ratio'] for b in members if (b, m, n) in by]):.3f}"
                     for n in ns[m]]
            refs = [f"{med([base[x][b]['ratio'] for b in members]):.3f}"
                    for x in ("obb", "optimal-capsule")]
            out.append(f"| {name} | {len(members)} | " + " | ".join(cells + refs) + " |")

    # Targets.
    out.append("\n## Targets (issue 4, Sec. 6)\n")

    def verdict(ok):
        return "met" if ok else "NOT met"

    slp_ns = ns.get("slp", [])
    for n, limit in ((4, 1.35), (8, 1.15)):
        if n in slp_ns:
            v = med(ratios("slp", n))
            out.append(f"- median vol/hull at n = {n}: {v:.3f} (target <= {limit}): "
                       f"{verdict(v <= limit)}")
    above = sorted(((b, n, e) for (m, n), bs in worse.items() if m == "slp" for b, e in bs),
                   key=lambda x: (x[1], x[0]))
    out.append(f"- never worse than the optimal capsule for n >= 2 (beyond {CAPSULE_TOLERANCE:g} "
               f"relative): {verdict(not above)}"
               + ("" if not above else " (" + ", ".join(f"{b} at n = {n}: {100 * e:+.2f}%"
                                                        for b, n, e in above) + ")"))
    for n in slp_ns:
        s = med(secs("slp", n))
        c = cpus("slp", n)
        if c:  # the target is per core: CPU time, which a loaded machine does not inflate
            out.append(f"- median CPU time per body at n = {n}: {med(c):.2f} s (wall {s:.2f} s; "
                       f"target <= 2 s at 1000 restarts on one core): {verdict(med(c) <= 2.0)}")
        else:
            out.append(f"- median time per body at n = {n}: {s:.2f} s (target <= 2 s at 1000 "
                       f"restarts on one core): {verdict(s <= 2.0)}")

    # Optimizer comparison.
    others = [m for m in fitted if m != "slp"]
    if others:
        out.append("\n## SLP against the NLopt optimizers (same bodies, n, restarts, seed)\n")
        out.append("| optimizer | n | links | median vol/hull | SLP's on the same links | "
                   "median vol / SLP vol | smaller / larger than SLP (>0.1%) | median s | "
                   "median s / SLP s |")
        out.append("|---|---|---|---|---|---|---|---|---|")
        for m in others:
            for n in ns[m]:
                pairs = [(by[(b, m, n)], by[(b, "slp", n)]) for b in bodies
                         if (b, m, n) in by and (b, "slp", n) in by]
                if not pairs:
                    continue
                rel = [a["volume"] / s["volume"] for a, s in pairs]
                trel = [a["seconds"] / s["seconds"] for a, s in pairs if s["seconds"] > 0]
                better = sum(1 for x in rel if x < 0.999)
                larger = sum(1 for x in rel if x > 1.001)
                out.append(f"| {m} | {n} | {len(pairs)} | {med([a['ratio'] for a, _ in pairs]):.3f} | "
                           f"{med([s['ratio'] for _, s in pairs]):.3f} | "
                           f"{med(rel):.4f} | {better} / {larger} | "
                           f"{med([a['seconds'] for a, _ in pairs]):.2f} | {med(trel):.2f} |")

    # Per-link tables.
    for m in fitted:
        out.append(f"\n## Every link: vol/hull ({m}, n = {', '.join(map(str, ns[m]))}) and "
                   "baselines\n")
        cols = [f"n={n}" for n in ns[m]]
        out.append("| link | corners | hull [dm3] | " + " | ".join(cols)
                   + " | sphere | OBB | PCA cap | opt cap |")
        out.append("|---|---|---|" + "---|" * (len(cols) + 4))
        for b in bodies:
            h = base["obb"][b]
            cells = [f"{by[(b, m, n)]['ratio']:.3f}" if (b, m, n) in by else "-" for n in ns[m]]
            bl = [f"{base[x][b]['ratio']:.3f}" for x in BASELINES]
            out.append(f"| {b} | {h['hull_vertices']} | {1e3 * h['hull_volume']:.4f} | "
                       + " | ".join(cells) + " | " + " | ".join(bl) + " |")
        out.append(f"\n## Every link: seconds per body ({m})\n")
        out.append("| link | " + " | ".join(cols) + " | opt cap |")
        out.append("|---|" + "---|" * (len(cols) + 1))
        for b in bodies:
            cells = [f"{by[(b, m, n)]['seconds']:.2f}" if (b, m, n) in by else "-"
                     for n in ns[m]]
            out.append(f"| {b} | " + " | ".join(cells)
                       + f" | {base['optimal-capsule'][b]['seconds']:.2f} |")
    open(out_md, "w").write("\n".join(out) + "\n")

    # Plot: median vol/hull against n.
    fig, ax = plt.subplots(figsize=(8, 4.8), dpi=110)
    colors = {"slp": "tab:blue", "nlopt-slsqp": "tab:orange", "nlopt-mma": "tab:green",
              "nlopt-cobyla": "tab:purple"}
    for m in fitted:
        x = ns[m]
        y = [med(ratios(m, n)) for n in x]
        ax.plot(x, y, "o-", color=colors.get(m), label=f"SSCH, {m} (median)", lw=1.6)
        if m == "slp":
            lo = [quantile(ratios(m, n), 0.25) for n in x]
            hi = [quantile(ratios(m, n), 0.75) for n in x]
            ax.fill_between(x, lo, hi, color="tab:blue", alpha=0.15, lw=0,
                            label="SSCH, slp (quartiles)")
    markers = {"min-sphere": (1, "s", "tab:red"), "pca-capsule": (2, "v", "tab:brown"),
               "optimal-capsule": (2, "^", "tab:olive")}
    for m, (n, marker, color) in markers.items():
        ax.plot([n], [med([base[m][b]["ratio"] for b in bodies])], marker, color=color,
                ms=9, label=f"{LABEL[m]} (median)")
    ax.axhline(med([base["obb"][b]["ratio"] for b in bodies]), color="tab:gray", ls="--",
               label=f"{LABEL['obb']} (median)")
    ax.axhline(1.0, color="black", lw=0.8, label="convex hull (lower bound)")
    ax.plot([4, 8], [1.35, 1.15], "x", color="black", ms=10, mew=2,
            label="targets (median, issue 4)")
    ax.set_xlabel("n (points of the SSCH)")
    ax.set_ylabel("volume / convex hull volume")
    ax.set_title(f"ssch-fit on {len(bodies)} links of {', '.join(robots)}")
    ax.grid(alpha=0.3)
    ax.set_ylim(bottom=0.95)
    ax.legend(fontsize=8, loc="upper right")
    fig.tight_layout()
    fig.savefig(out_png, format="png")


if __name__ == "__main__":
    main()
