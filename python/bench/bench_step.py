#!/usr/bin/env python3
"""The cost of driving the controller from Python: the per-call overhead of ``Controller.step(1)``
(one C++ step plus the call and two NumPy arrays) and the per-step cost of ``step(20000)`` (the
C++ loop with the outputs copied out), in CPU time of this process (time.process_time, like Google
Benchmark's CPU column, so a loaded machine inflates it less than wall time). Prints figures;
asserts nothing about time.

Usage: PYTHONPATH=build/release/python python3 python/bench/bench_step.py [--repeats N]
"""

import argparse
import statistics
import time

import gaitgen


def per_call(fn, calls):
    start = time.process_time()
    for _ in range(calls):
        fn()
    return (time.process_time() - start) / calls


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=7, help="repetitions; the median is printed (default 7)")
    args = parser.parse_args()
    if args.repeats < 1:
        parser.error(f"--repeats {args.repeats}: expected an integer >= 1")
    print(f"gaitgen {gaitgen.__version__}, isa {gaitgen.isa()}; CPU time, median of {args.repeats} repetitions")
    for cpg in ("matsuoka", "vdp", "coupled-matsuoka"):
        c = gaitgen.Controller(cpg, "tripod")
        c.step(20000)  # learned, warm
        one = statistics.median(per_call(lambda: c.step(1), 20000) for _ in range(args.repeats))
        many = statistics.median(per_call(lambda: c.step(20000), 5) / 20000 for _ in range(args.repeats))
        print(f"{cpg:17s} step(1): {one * 1e9:8.0f} ns per call   step(20000): {many * 1e9:6.1f} ns per step")


if __name__ == "__main__":
    main()
