#!/usr/bin/env python3
"""Draws a gait diagram (stance bars per leg) and the body's path from a `gaitgen walk --trace` CSV.

Usage: gait_diagram.py TRACE.csv OUT.svg [--from S] [--to S]
Stance (foot contact) is drawn black, swing white; legs are numbered as in the paper (1..6).
Needs only the Python standard library.
"""
import argparse
import csv
import math
import os
import sys
import tempfile


def fail(message):
    """Bad input: the message on standard error and exit code 2 (as gaitgen's usage errors)."""
    print(f"gait_diagram: error: {message}", file=sys.stderr)
    sys.exit(2)


def check_output(out, trace):
    """Refuses an output that is empty, the input trace, a symbolic link, or anything but a
    regular file or a new name in an existing folder (so nothing but OUT.svg is ever replaced)."""
    if not out:
        fail("OUT '': empty path; expected a file name")
    if os.path.lexists(trace) and (os.path.realpath(out) == os.path.realpath(trace)
                                   or (os.path.exists(out) and os.path.samefile(out, trace))):
        fail(f"OUT '{out}' is the input trace '{trace}'; refusing to overwrite the input")
    if os.path.islink(out):
        fail(f"OUT '{out}' is a symbolic link; refused (give the file itself)")
    if os.path.exists(out) and not os.path.isfile(out):
        fail(f"OUT '{out}' exists and is not a regular file (a folder or device); expected a file name")
    folder = os.path.dirname(out) or "."
    if not os.path.isdir(folder):
        fail(f"OUT '{out}': folder '{folder}' does not exist")


def write_atomically(out, text):
    """Writes `text` to a temporary file beside `out`, then renames it over `out`."""
    folder = os.path.dirname(out) or "."
    fd, tmp = tempfile.mkstemp(prefix=f".{os.path.basename(out)}.", suffix=".tmp", dir=folder)
    try:
        with os.fdopen(fd, "w") as f:
            f.write(text)
        os.chmod(tmp, 0o644)
        os.replace(tmp, out)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("trace")
    ap.add_argument("out")
    ap.add_argument("--from", dest="t0", type=float, default=10.0, help="start of the diagram, s (default 10)")
    ap.add_argument("--to", dest="t1", type=float, default=15.0, help="end of the diagram, s (default 15)")
    a = ap.parse_args()
    for flag, value in (("--from", a.t0), ("--to", a.t1)):
        if not math.isfinite(value):
            fail(f"{flag} {value}: expected a finite time in s")
    if not a.t1 > a.t0:
        fail(f"--to {a.t1} must be after --from {a.t0}")
    check_output(a.out, a.trace)
    try:
        with open(a.trace, newline="") as f:
            rows = list(csv.DictReader(f))
    except (OSError, UnicodeDecodeError, csv.Error) as e:
        fail(f"cannot read {a.trace}: {e}")
    need = ["t", "x", "y"] + [f"contact{i}" for i in range(1, 7)]
    if not rows or any(k not in rows[0] for k in need):
        fail(f"{a.trace} is not a gaitgen walk trace (needs columns {', '.join(need)})")
    try:
        window = [r for r in rows if a.t0 <= float(r["t"]) <= a.t1]
    except (TypeError, ValueError):
        fail(f"{a.trace}: column t has a value that is not a number")
    if len(window) < 2:
        fail(f"no samples between {a.t0} and {a.t1} s")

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
    try:
        write_atomically(a.out, "\n".join(svg) + "\n")
    except OSError as e:
        print(f"gait_diagram: error: cannot write {a.out}: {e}", file=sys.stderr)
        sys.exit(1)


if __name__ == "__main__":
    main()
