#!/usr/bin/python3
"""The rate of runs in range over the rows of a tools/run_option_seeds.sh
table (seeds.tsv), with its Clopper-Pearson 95% interval, and the median
training time; rows of one CPU model only (a table that mixes them is
reported per model).

    tools/seed_rate.py SEEDS.tsv [--seeds FIRST-LAST]
    tools/seed_rate.py --self-test     # the interval against known values
"""
import argparse
import csv
import math
import statistics


def binomial_cdf(k, n, p):
    """P(X <= k) for X ~ Binomial(n, p)."""
    return sum(math.comb(n, i) * p**i * (1 - p) ** (n - i) for i in range(k + 1))


def solve(f, target):
    """p in [0, 1] with f(p) = target, f decreasing in p (bisection)."""
    lo, hi = 0.0, 1.0
    for _ in range(100):
        mid = (lo + hi) / 2
        if f(mid) > target:
            lo = mid
        else:
            hi = mid
    return (lo + hi) / 2


def clopper_pearson(k, n, alpha=0.05):
    """[B(alpha/2; k, n-k+1), B(1-alpha/2; k+1, n-k)] through the binomial CDF."""
    low = 0.0 if k == 0 else solve(lambda p: binomial_cdf(k - 1, n, p), 1 - alpha / 2)
    high = 1.0 if k == n else solve(lambda p: binomial_cdf(k, n, p), alpha / 2)
    return low, high


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("table", nargs="?")
    parser.add_argument("--seeds", help="FIRST-LAST: only these seeds")
    parser.add_argument("--self-test", action="store_true")
    args = parser.parse_args()
    if args.self_test:
        # Beta quantiles (scipy.stats.beta.ppf) of the Clopper-Pearson bounds.
        for (k, n), (low, high) in {(19, 20): (0.75127, 0.99873), (10, 20): (0.27196, 0.72804),
                                    (0, 5): (0.0, 0.52182), (5, 5): (0.47818, 1.0), (1, 5): (0.00505, 0.71642)}.items():
            got = clopper_pearson(k, n)
            if abs(got[0] - low) > 1e-4 or abs(got[1] - high) > 1e-4:
                raise SystemExit(f"seed_rate: {k} of {n} gave [{got[0]:.5f}, {got[1]:.5f}], not [{low}, {high}]")
        print("seed_rate: Clopper-Pearson intervals as expected")
        return
    if not args.table:
        parser.error("a seeds.tsv table, or --self-test")
    with open(args.table) as f:
        rows = list(csv.DictReader(f, delimiter="\t"))
    if args.seeds:
        first, last = (int(x) for x in args.seeds.split("-"))
        rows = [r for r in rows if first <= int(r["seed"]) <= last]
    for cpu in sorted({r["cpu"] for r in rows}):
        mine = [r for r in rows if r["cpu"] == cpu]
        n = len(mine)
        k = sum(r["in_range"] == "yes" for r in mine)
        low, high = clopper_pearson(k, n)
        times = [float(r["training_s"]) for r in mine if r["training_s"]]
        median = f"{statistics.median(times):.0f} s" if times else "n/a"
        commits = ", ".join(sorted({r["commit"] for r in mine}))
        print(f"{cpu}: {k} of {n} in range, Clopper-Pearson 95% [{low:.2f}, {high:.2f}]; "
              f"median training {median}; commit {commits}")


if __name__ == "__main__":
    main()
