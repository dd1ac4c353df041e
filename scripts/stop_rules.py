#!/usr/bin/env python3
"""What a stopping rule would have made of a finished `pickmap bench clutter` run.

A rule that ends a bin early changes nothing before the attempt it stops at (the runs are
deterministic), so cutting each bin's attempt log there gives the stopped run: the objects the
later attempts moved stay in tote 1. Two approximations: objects lost after the cut still count as
lost, and an object carried into tote 2 along with the one held is not given back (a bin's `moved`
can exceed its `arrived`).

It also drops attempts instead of stopping ("skip" rules: give up on an object after some failures,
never try the two cans that do not fit). That is cruder: the later attempts are kept as they were,
though the skipped ones had moved the pile, and what a skipped attempt moved into tote 2 stays, so
its objects left are a lower bound. Usage: scripts/stop_rules.py clutter.json
"""
import json
import sys


def stopped(per_bin, rule):
    """Objects left, grasp success and attempts per bin with `rule` ending each bin."""
    left = attempts = successes = 0
    for b in per_bin:
        log = b["attempt_log"]
        cut, failures, in_a_row = len(log), {}, 0
        for i, a in enumerate(log):
            if rule(a, failures, in_a_row):
                cut = i
                break
            if a["success"]:
                in_a_row = 0
            else:
                in_a_row += 1
                if a["object"] is not None:
                    failures[a["object"]] = failures.get(a["object"], 0) + 1
        left += b["left"] + sum(a["arrived"] for a in log[cut:])
        attempts += cut
        successes += sum(a["success"] for a in log[:cut])
    n = max(len(per_bin), 1)
    return left / n, 100 * successes / max(attempts, 1), attempts / n


def skipped(per_bin, skip):
    """Objects left (at least), grasp success and attempts per bin with `skip` dropping attempts."""
    left = attempts = successes = 0
    for b in per_bin:
        failures = {}
        left += b["left"]
        for a in b["attempt_log"]:
            if skip(a, failures):
                left += a["arrived"]
                continue
            attempts += 1
            successes += a["success"]
            if not a["success"] and a["object"] is not None:
                failures[a["object"]] = failures.get(a["object"], 0) + 1
    n = max(len(per_bin), 1)
    return left / n, 100 * successes / max(attempts, 1), attempts / n


CANS = ("YcbMasterChefCan", "YcbPottedMeatCan")


def main():
    report = json.load(open(sys.argv[1]))
    rules = [("never", lambda a, f, c: False)]
    rules += [
        (f"score below {t}", lambda a, f, c, t=t: a["score"] is not None and a["score"] < t)
        for t in (0.02, 0.05, 0.1)
    ]
    rules += [(f"{k} failures in a row", lambda a, f, c, k=k: c >= k) for k in (2, 3, 4, 5)]
    rules += [
        (
            f"aimed at an object failed on {m} time(s) before (ground truth)",
            lambda a, f, c, m=m: a["object"] is not None and f.get(a["object"], 0) >= m,
        )
        for m in (1, 2, 3, 4)
    ]
    # The learned policies' clearance check: none of the best picks clears the depth image (the
    # pick was then taken with the reach check alone).
    rules += [
        ("no pick among the best clears the depth image", lambda a, f, c: a.get("cleared_depth") is False),
        (
            "the same, after 2 failures in a row",
            lambda a, f, c: a.get("cleared_depth") is False and c >= 2,
        ),
    ]
    skips = [
        (
            f"skip an object once failed on {m} time(s) (ground truth)",
            lambda a, f, m=m: a["object"] is not None and f.get(a["object"], 0) >= m,
        )
        for m in (1, 2, 3)
    ]
    skips += [("skip the two cans that do not fit (ground truth)", lambda a, f: a["object"] in CANS)]
    for policy in report["policies"]:
        print(f"{policy['policy']}:")
        for name, rule in rules:
            left, gsr, attempts = stopped(policy["per_bin"], rule)
            print(f"  {name:<62} left {left:5.2f}  gsr {gsr:5.1f} %  attempts {attempts:4.1f}")
        for name, skip in skips:
            left, gsr, attempts = skipped(policy["per_bin"], skip)
            print(f"  {name:<62} left>={left:5.2f}  gsr {gsr:5.1f} %  attempts {attempts:4.1f}")


if __name__ == "__main__":
    main()
