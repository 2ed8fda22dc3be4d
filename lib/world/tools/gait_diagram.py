#!/usr/bin/env python3
"""Draws a gait diagram (stance bars per leg) and the body's path from a `gaitgen walk --trace` CSV.

Usage: gait_diagram.py TRACE.csv OUT.svg [--from S] [--to S]
Stance (foot contact) is drawn black, swing white; legs are numbered as in the paper (1..6).
Needs only the Python standard library.
"""
import argparse
import csv
import sys


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("trace")
    ap.add_argument("out")
    ap.add_argument("--from", dest="t0", type=float, default=10.0, help="start of the diagram, s (default 10)")
    ap.add_argument("--to", dest="t1", type=float, default=15.0, help="end of the diagram, s (default 15)")
    a = ap.parse_args()
    if not a.t1 > a.t0:
        sys.exit(f"gait_diagram: --to {a.t1} must be after --from {a.t0}")
    try:
        with open(a.trace, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        sys.exit(f"gait_diagram: cannot read {a.trace}: {e}")
    need = ["t", "x", "y"] + [f"contact{i}" for i in range(1, 7)]
    if not rows or any(k not in rows[0] for k in need):
        sys.exit(f"gait_diagram: {a.trace} is not a gaitgen walk trace (needs columns {', '.join(need)})")
    window = [r for r in rows if a.t0 <= float(r["t"]) <= a.t1]
    if len(window) < 2:
        sys.exit(f"gait_diagram: no samples between {a.t0} and {a.t1} s")

    width, row_h, left, top = 800, 22, 60, 30
    scale = (width - left - 20) / (a.t1 - a.t0)
    svg = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{top + 6 * row_h + 330}" font-family="sans-serif" font-size="12">',
           f'<text x="{left}" y="18">Gait diagram {a.t0:g}–{a.t1:g} s (black: stance)</text>']
    for leg in range(1, 7):
        y = top + (leg - 1) * row_h
        svg.append(f'<text x="10" y="{y + 15}">leg {leg}</text>')
        svg.append(f'<rect x="{left}" y="{y}" width="{width - left - 20}" height="{row_h - 6}" fill="white" stroke="black"/>')
        start = None
        for r in window + [None]:
            on = r is not None and r[f"contact{leg}"] == "1"
            t = float(r["t"]) if r is not None else a.t1
            if on and start is None:
                start = t
            elif not on and start is not None:
                svg.append(f'<rect x="{left + (start - a.t0) * scale:.1f}" y="{y}" width="{max((t - start) * scale, 0.5):.1f}" height="{row_h - 6}"/>')
                start = None
    # Body path over the whole trace.
    xs = [float(r["x"]) for r in rows]
    ys = [float(r["y"]) for r in rows]
    span = max(max(xs) - min(xs), max(ys) - min(ys), 1e-3)
    box, oy = 300, top + 6 * row_h + 20
    pts = " ".join(f"{left + (x - min(xs)) / span * box:.1f},{oy + box - (y - min(ys)) / span * box:.1f}" for x, y in zip(xs[::10], ys[::10]))
    svg.append(f'<text x="{left}" y="{oy - 4}">Body path (x right, y up), {span:.2f} m across</text>')
    svg.append(f'<polyline points="{pts}" fill="none" stroke="blue"/>')
    svg.append("</svg>")
    with open(a.out, "w") as f:
        f.write("\n".join(svg) + "\n")


if __name__ == "__main__":
    main()
