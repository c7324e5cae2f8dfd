#!/usr/bin/env python3
"""Before/after comparison of two delaylmi binaries against csdp (and sdpa), in one run.

Runs, per problem and repeat, `BASE sdp solve`, `NEW sdp solve`, `csdp` and `sdpa` as
processes on the same SDPA file, rotating the order on every repeat, and prints per problem
the median wall time of each, the in-process solve time of the two delaylmi binaries
(`solve_seconds` of the JSON), iterations and statuses, and the ratios. Python 3 standard
library only; every process runs in a fresh temporary directory (no param files).

    python3 benchmarks/peers/compare_builds.py --base OLD/delaylmi --new NEW/delaylmi \\
        --repeats 5 [--tol 1e-8] FILE.dat-s...
"""
import argparse
import json
import math
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time


def run(cmd, cwd, timeout):
    t0 = time.perf_counter()
    p = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=timeout)
    return time.perf_counter() - t0, p


def delaylmi(binary, path, tol, cwd, timeout):
    out = os.path.join(cwd, "out.json")
    cmd = [binary, "sdp", "solve", path, "--json", out, "--quiet"]
    if tol is not None:
        cmd += ["--tol", str(tol)]
    wall, _ = run(cmd, cwd, timeout)
    with open(out) as f:
        d = json.load(f)
    return {"wall": wall, "solve": d["solve_seconds"], "it": d["iterations"],
            "status": d["status"], "obj": d["primal_objective"]}


def csdp(path, cwd, timeout):
    wall, p = run(["csdp", path], cwd, timeout)
    its = re.findall(r"^Iter:\s*(\d+)", p.stdout, re.M)
    status = {0: "optimal", 1: "dual_infeasible", 2: "primal_infeasible"}.get(p.returncode,
                                                                              "failed")
    m = re.search(r"Dual objective value:\s*(\S+)", p.stdout)
    return {"wall": wall, "it": int(its[-1]) if its else -1, "status": status,
            "obj": float(m.group(1)) if m else math.nan}


def sdpa(path, cwd, timeout):
    out = os.path.join(cwd, "sdpa.out")
    wall, _ = run(["sdpa", "-ds", path, "-o", out, "-numThreads", "1"], cwd, timeout)
    text = open(out).read() if os.path.exists(out) else ""
    it = re.search(r"Iteration\s*=\s*(\d+)", text)
    ph = re.search(r"phase\.value\s*=\s*(\S+)", text)
    return {"wall": wall, "it": int(it.group(1)) if it else -1,
            "status": "optimal" if ph and ph.group(1) == "pdOPT" else (ph.group(1) if ph else "?")}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--base", required=True)
    ap.add_argument("--new", required=True)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--tol", type=float, default=None)
    ap.add_argument("--timeout", type=float, default=300)
    ap.add_argument("--no-sdpa", action="store_true")
    ap.add_argument("files", nargs="+")
    a = ap.parse_args()
    a.base, a.new = os.path.abspath(a.base), os.path.abspath(a.new)
    env = os.environ
    env["OPENBLAS_NUM_THREADS"] = env["OMP_NUM_THREADS"] = env["GOTO_NUM_THREADS"] = "1"
    solvers = ["base", "new", "csdp"] + ([] if a.no_sdpa or not shutil.which("sdpa") else ["sdpa"])
    print(f"# compare_builds: base={a.base} new={a.new} repeats={a.repeats} tol={a.tol} "
          f"load={os.getloadavg()[0]:.2f}", file=sys.stderr)
    rows = []
    for path in a.files:
        path = os.path.abspath(path)
        res = {s: [] for s in solvers}
        for r in range(a.repeats):
            order = solvers[r % len(solvers):] + solvers[:r % len(solvers)]
            for s in order:
                with tempfile.TemporaryDirectory() as cwd:
                    if s in ("base", "new"):
                        res[s].append(delaylmi(a.base if s == "base" else a.new, path, a.tol,
                                               cwd, a.timeout))
                    elif s == "csdp":
                        res[s].append(csdp(path, cwd, a.timeout))
                    else:
                        res[s].append(sdpa(path, cwd, a.timeout))
        med = {s: {k: statistics.median(x[k] for x in res[s]) for k in ("wall",) +
                   (("solve",) if s in ("base", "new") else ())} for s in solvers}
        last = {s: res[s][-1] for s in solvers}
        rows.append((os.path.basename(path), med, last))
        print(f"done {os.path.basename(path)}", file=sys.stderr)
    hdr = ("| problem | base solve [ms] | new solve [ms] | base/new | base it | new it | "
           "base status | new status | new wall [ms] | csdp wall [ms] | csdp it | new/csdp wall |")
    if "sdpa" in solvers:
        hdr += " sdpa wall [ms] | sdpa it |"
    print(hdr)
    print("|" + "---|" * (hdr.count("|") - 1))
    ratios, peer = [], []
    for name, med, last in rows:
        b, n, c = med["base"], med["new"], med["csdp"]
        ratio = b["solve"] / n["solve"]
        ratios.append(ratio)
        peer.append(n["wall"] / c["wall"])
        line = (f"| {name} | {1e3 * b['solve']:.1f} | {1e3 * n['solve']:.1f} | {ratio:.2f} | "
                f"{last['base']['it']} | {last['new']['it']} | {last['base']['status']} | "
                f"{last['new']['status']} | {1e3 * n['wall']:.0f} | {1e3 * c['wall']:.0f} | "
                f"{last['csdp']['it']} ({last['csdp']['status']}) | {n['wall'] / c['wall']:.2f} |")
        if "sdpa" in solvers:
            line += f" {1e3 * med['sdpa']['wall']:.0f} | {last['sdpa']['it']} ({last['sdpa']['status']}) |"
        print(line)
    gm = lambda v: math.exp(sum(map(math.log, v)) / len(v))
    print(f"\ngeometric mean base/new solve time: {gm(ratios):.2f}; new/csdp wall time: "
          f"{gm(peer):.2f} ({len(rows)} problems)")


if __name__ == "__main__":
    main()
