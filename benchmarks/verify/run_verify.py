#!/usr/bin/env python3
"""Rigorous bounds (`delaylmi sdp solve --verify`) on the bundled SDPLIB problems: a Markdown
table of fL, fU, whether both are finite, the infinite side's reason or the infeasibility proof,
solve and verify seconds and their ratio (docs/sdp-solver.md section 8).

    OPENBLAS_NUM_THREADS=1 python3 benchmarks/verify/run_verify.py \
        --delaylmi build/release/cli/delaylmi [--data tests/data/sdplib] [--only theta1,arch0]

Python standard library only.
"""
import argparse
import csv
import json
import math
import os
import subprocess
import sys
import tempfile


# Documented errata of the SDPLIB table (tests/data/sdplib/README.md), as in
# benchmarks/peers/run_peers.py: maxG51's printed optimum is wrong; csdp, sdpa and dsdp5 agree
# on 4006.2555.
REFERENCE_OVERRIDES = {"maxG51": "4.0062555e+03 (table: 4.003809e+03, wrong)"}


def fmt(v, infinite):
    return infinite if v is None else f"{v:.9g}"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--delaylmi", required=True)
    ap.add_argument("--data", default=os.path.join(os.path.dirname(__file__), "..", "..",
                                                   "tests", "data", "sdplib"))
    ap.add_argument("--only", default="", help="comma-separated problem names")
    args = ap.parse_args()
    only = set(filter(None, args.only.split(",")))
    with open(os.path.join(args.data, "optimal.tsv")) as f:
        rows = list(csv.DictReader(f, delimiter="\t"))
    print("| problem | status | fL | fU | both finite | known optimum | infinite side / proof "
          "| solve s | verify s | ratio |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    finite = 0
    for row in rows:
        name = row["name"]
        if only and name not in only:
            continue
        path = os.path.join(args.data, name + ".dat-s")
        if not os.path.exists(path):
            path += ".gz"
        with tempfile.NamedTemporaryFile(suffix=".json") as out:
            subprocess.run([args.delaylmi, "sdp", "solve", path, "--quiet", "--verify",
                            "--json", out.name], stdout=subprocess.DEVNULL,
                           stderr=subprocess.DEVNULL, check=False)
            try:
                j = json.load(open(out.name))
            except (ValueError, OSError):
                print(f"| {name} | (no output) | | | | | | | | |")
                continue
        lo, hi = j.get("rigorous_lower"), j.get("rigorous_upper")
        both = lo is not None and hi is not None
        finite += both
        proof = j.get("infeasibility_proof", "")
        if proof and proof != "not_claimed":
            note = f"infeasibility {proof}"
        elif not both:
            sides = [s for s in (j.get("rigorous_lower_status"), j.get("rigorous_upper_status"))
                     if s != "finite"]
            note = ", ".join(sides)
        else:
            rel = (hi - lo) / max(1.0, abs(lo), abs(hi))
            note = f"rel. width {rel:.1e}"
        # A side obtained from the re-solve shifted into the interior (docs/sdp-solver.md §8).
        for side in ("rigorous_lower_reason", "rigorous_upper_reason"):
            reason = j.get(side) or ""
            if reason.startswith("shifted re-solve, "):
                note += "; " + reason.split(" (X = ")[0]
        solve, verify = j["solve_seconds"], j.get("verify_seconds", math.nan)
        ratio = verify / solve if solve > 0 else math.nan
        print(f"| {name} | {j['status']} | {fmt(lo, '-inf')} | {fmt(hi, 'inf')} | {'yes' if both else 'no'} | "
              f"{REFERENCE_OVERRIDES.get(name) or row['optimal_obj'] or row['infeasible']} | "
              f"{note} | {solve:.2f} | "
              f"{verify:.2f} | {ratio:.2f} |")
        sys.stdout.flush()
    print(f"\nboth bounds finite: {finite}")


if __name__ == "__main__":
    main()
