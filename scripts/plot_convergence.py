#!/usr/bin/env python3
"""Plot the convergence study (the paper's Fig. 12): ||D|| and the error of Eq. (21) against N12.

    build/benchmarks/convergence_study out/convergence.csv
    /usr/bin/python3 scripts/plot_convergence.py out/convergence.csv out/convergence.png
"""
import argparse
import csv

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description="Plots convergence_study's CSV (the paper's Fig. 12).")
    parser.add_argument("csv", help="convergence_study's output")
    parser.add_argument("png", help="the picture to write")
    args = parser.parse_args()
    try:
        with open(args.csv) as f:
            rows = list(csv.DictReader(f))
        n = [int(r["n12"]) for r in rows]
        norm = [float(r["norm"]) for r in rows]
        error = [float(r["error"]) for r in rows]
    except KeyError as e:
        parser.exit(1, "plot_convergence.py: %s: no column %s\n" % (args.csv, e))
    except (OSError, ValueError, TypeError) as e:
        parser.exit(1, "plot_convergence.py: %s: %s\n" % (args.csv, e))
    if len(rows) < 2:
        parser.exit(1, "plot_convergence.py: %s: needs at least two rows of N12\n" % args.csv)
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
    a.plot(n, norm, "o-")
    a.set_xlabel("N12")
    a.set_ylabel("||D||")
    a.set_title("(a) norm of the minimum damage map")
    b.semilogy(n[:-1], error[:-1], "o-")
    b.set_xlabel("N12")
    b.set_ylabel("||D - D*|| / ||D*||")
    b.set_title("(b) error, Eq. (21), D* at N12 = 361")
    for ax in (a, b):
        ax.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(args.png, dpi=130)


if __name__ == "__main__":
    main()
