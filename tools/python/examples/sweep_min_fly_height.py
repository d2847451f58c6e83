#!/usr/bin/env python3
"""A small shock sweep from Python: the minimum fly height over the shock level, plotted.

    PYTHONPATH=build/tools/python /usr/bin/python3 tools/python/examples/sweep_min_fly_height.py

runs the default case (the 1-inch drive, 0.5 ms half-sine) at five shock levels, each level its
own `opshock run` as `opshock sweep` makes them, and writes min_fly_height_vs_G.png. --quick
takes a coarse grid, a short window and three levels (a test's few seconds).
"""

import argparse

import matplotlib

matplotlib.use("Agg")  # files only, no display needed
import matplotlib.pyplot as plt  # noqa: E402

import opshock  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--png", default="min_fly_height_vs_G.png", help="the plot's file")
    parser.add_argument("--quick", action="store_true",
                        help="a coarse grid (24 x 20 cells), a 0.5 ms window and three levels")
    args = parser.parse_args()

    case = opshock.Case.default()
    levels = [100, 200, 300, 400, 500]
    if args.quick:
        case.set({"grid.nx": 24, "grid.ny": 20, "shock.duration_s": 0.5e-3})
        levels = [100, 300, 500]
    result = opshock.sweep(case, g=levels)
    table = result.arrays  # sweep.csv's columns as NumPy arrays

    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(table["shock_G"], table["min_fly_height_nm"], "o-", label="minimum (any point)")
    ax.plot(table["shock_G"], table["min_nominal_fly_height_nm"], "s--", label="minimum nominal")
    ax.set_xlabel("shock level (G)")
    ax.set_ylabel("fly height (nm)")
    ax.set_title("Minimum fly height over the shock level")
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(args.png, dpi=120)

    print("     G   min FH (nm)   min nominal FH (nm)   status")
    for g, fh, nominal, status in zip(table["shock_G"], table["min_fly_height_nm"],
                                      table["min_nominal_fly_height_nm"], table["status"]):
        print(f"{g:+6.0f}   {fh:11.3f}   {nominal:19.3f}   {status}")
    print(f"wrote {args.png}")


if __name__ == "__main__":
    main()
