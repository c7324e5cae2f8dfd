#!/usr/bin/env python3
"""Peer benchmark: delaylmi against csdp, sdpa, dsdp5 (and optionally cvxopt) on SDPA files.

One invocation runs every solver as a separate process on the same files, with the same
BLAS thread setting, alternating the solver order between repeats and taking the median wall
time. Per problem it reports time, iterations, status, objective error against
tests/data/sdplib/optimal.tsv and DIMACS errors; over the set it reports the geometric mean of
the time ratios delaylmi/peer over the problems both solved correctly (STYLE.md section 7).

Python 3 standard library only. See benchmarks/peers/README.md.
"""

from __future__ import annotations

import argparse
import csv
import datetime
import fnmatch
import gzip
import json
import math
import os
import platform
import re
import resource
import shutil
import signal
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
DATA = REPO / "tests" / "data" / "sdplib"
PEERS = ["csdp", "sdpa", "dsdp5"]
SYSTEM_PYTHON = "/usr/bin/python3"  # python3-cvxopt is installed for this interpreter

FAILED = "failed"
OPTIMAL = "optimal"
PINF = "primal_infeasible"  # SDPA-P (min c'x s.t. sum x_i F_i - F_0 >= 0) infeasible
DINF = "dual_infeasible"  # SDPA-D (max <F_0,Y> s.t. <F_i,Y> = c_i, Y >= 0) infeasible

FLOAT = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?|[-+]?nan|[-+]?inf"


# --------------------------------------------------------------------------------------------
# Problems and reference values
# --------------------------------------------------------------------------------------------


def sdpa_header(path: Path) -> tuple[int, list[int]]:
    """m and the block sizes (negative: diagonal block) from an SDPA sparse file header."""
    opener = gzip.open if path.suffix == ".gz" else open
    nums: list[int] = []
    with opener(path, "rt") as f:
        for line in f:
            s = line.strip()
            if not s or s[0] in "\"*":
                continue
            for tok in re.split(r"[\s,(){}]+", s):
                if tok:
                    nums.append(int(float(tok)))
            if len(nums) >= 2 and len(nums) >= 2 + nums[1]:
                break
    m, nb = nums[0], nums[1]
    return m, nums[2 : 2 + nb]


def read_reference(path: Path) -> dict[str, dict]:
    ref: dict[str, dict] = {}
    if not path.exists():
        return ref
    with path.open() as f:
        for row in csv.DictReader(f, delimiter="\t"):
            ref[row["name"]] = row
    return ref


def unit_last_digit(text: str) -> float:
    """One unit in the last printed digit of a table value such as '5.66517e-01'. One unit,
    not half: some table values are truncated, not rounded (gpp100: every solver gives
    -44.943550 against the printed -4.49435e+01). The same rule as the tests
    (tests/support/sdplib.hpp) and as peer_consensus.tsv's "agrees"."""
    t = text.strip().lower()
    mant, _, exp = t.partition("e")
    e = int(exp) if exp else 0
    decimals = len(mant.split(".")[1]) if "." in mant else 0
    return 10.0 ** (e - decimals)


# Documented errata of the SDPLIB table (tests/data/sdplib/README.md), the same as the tests':
# maxG51's printed optimum is wrong; csdp, sdpa and dsdp5 agree on 4006.2555.
REFERENCE_OVERRIDES = {"maxG51": "4.0062555e+03"}


def discover(args) -> list[dict]:
    files: dict[str, Path] = {}
    for p in sorted(DATA.glob("*.dat-s")) + sorted(DATA.glob("*.dat-s.gz")):
        files.setdefault(re.sub(r"\.dat-s(\.gz)?$", "", p.name), p)
    chosen: list[tuple[str, Path]] = []
    if args.problems:
        for pat in args.problems:
            pth = Path(pat)
            if pth.is_file():
                chosen.append((re.sub(r"\.dat-s(\.gz)?$", "", pth.name), pth.resolve()))
                continue
            hits = [n for n in files if fnmatch.fnmatch(n, pat)]
            if not hits:
                sys.exit(f"run_peers: no problem matches {pat!r} in {DATA}")
            chosen += [(n, files[n]) for n in hits]
    else:
        chosen = list(files.items())
    seen, problems = set(), []
    for name, path in chosen:
        if name in seen:
            continue
        seen.add(name)
        m, blocks = sdpa_header(path)
        problems.append({"name": name, "path": path, "m": m, "blocks": blocks})
    if args.subset == "small":
        # Control-type: m <= 200, several blocks, every block small (<= 50).
        problems = [p for p in problems
                    if p["m"] <= 200 and len(p["blocks"]) >= 2 and max(abs(b) for b in p["blocks"]) <= 50]
    order = {n: i for i, n in enumerate(read_reference(DATA / "optimal.tsv"))}
    problems.sort(key=lambda p: (order.get(p["name"], 10**6), p["name"]))
    return problems


# --------------------------------------------------------------------------------------------
# Running one process
# --------------------------------------------------------------------------------------------


def run_process(cmd: list[str], cwd: Path, env: dict, limit: float) -> dict:
    """Run cmd in its own process group; wall and child CPU time; kill the group on timeout."""
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    proc = subprocess.Popen(cmd, cwd=cwd, env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, start_new_session=True)
    timed_out = False
    try:
        out, err = proc.communicate(timeout=limit)
    except subprocess.TimeoutExpired:
        timed_out = True
        try:
            os.killpg(proc.pid, signal.SIGKILL)  # the group of the child started just above
        except ProcessLookupError:
            pass
        out, err = proc.communicate()
    wall = time.perf_counter() - t0
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)
    return {"cmd": cmd, "rc": proc.returncode, "wall": wall, "cpu": cpu, "timed_out": timed_out,
            "stdout": out.decode(errors="replace"), "stderr": err.decode(errors="replace")}


def last_float(pattern: str, text: str):
    hits = re.findall(pattern, text, flags=re.M)
    if not hits:
        return None
    try:
        return float(hits[-1])
    except ValueError:
        return None


# --------------------------------------------------------------------------------------------
# Solvers: command line and output parser. Every parser returns status (optimal /
# primal_infeasible / dual_infeasible / failed, in the SDPA convention of the file), the raw
# status text, iterations, objective = SDPA-P objective c'x, dual objective <F0,Y>, and the six
# DIMACS errors (standard order, X being the matrix variable) when the solver prints them.
# --------------------------------------------------------------------------------------------


class Delaylmi:
    name = "delaylmi"

    def __init__(self, binary: Path, threads: int, direction: str = "hkm"):
        self.binary = binary
        self.threads = threads
        self.direction = direction
        self.pass_threads = False
        self.version = ""

    def available(self) -> bool:
        if not (self.binary.is_file() and os.access(self.binary, os.X_OK)):
            return False
        try:
            h = subprocess.run([str(self.binary), "sdp", "solve", "--help"], capture_output=True,
                               text=True, timeout=30)
            self.pass_threads = "--threads" in h.stdout
        except (OSError, subprocess.TimeoutExpired):
            return False
        return True

    def noop(self) -> list[str]:
        return [str(self.binary), "--version"]

    def command(self, file: Path, work: Path) -> list[str]:
        cmd = [str(self.binary), "sdp", "solve", str(file), "--json", str(work / "delaylmi.json"),
               "--quiet"]
        if self.pass_threads:
            cmd += ["--threads", str(self.threads)]
        if self.direction != "hkm":
            cmd += ["--direction", self.direction]
        return cmd

    def parse(self, run: dict, work: Path) -> dict:
        try:
            j = json.loads((work / "delaylmi.json").read_text())
        except (OSError, ValueError):
            return {"status": FAILED, "raw": f"no JSON (rc {run['rc']})"}
        raw = j.get("status", "?")
        status = raw if raw in (OPTIMAL, PINF, DINF) else FAILED
        d = j.get("dimacs")
        return {"status": status, "raw": raw, "iterations": j.get("iterations"),
                "objective": j.get("primal_objective"), "dual_objective": j.get("dual_objective"),
                "dimacs": d if isinstance(d, list) and len(d) == 6 else None,
                "solver_seconds": j.get("solve_seconds")}


class Csdp:
    name = "csdp"
    # Exit codes of CSDP 6.2 (csdp(1)); CSDP's primal is max tr(F0 X) = SDPA-D.
    RC = {0: "success", 1: "primal infeasible", 2: "dual infeasible", 3: "partial success",
          4: "max iterations", 5: "stuck at edge of primal", 6: "stuck at edge of dual",
          7: "lack of progress", 8: "X, Z or O singular", 9: "NaN or Inf"}

    def available(self) -> bool:
        return shutil.which("csdp") is not None

    def noop(self) -> list[str]:
        return ["csdp"]  # prints its usage

    def command(self, file: Path, work: Path) -> list[str]:
        return ["csdp", str(file)]

    def parse(self, run: dict, work: Path) -> dict:
        out, rc = run["stdout"], run["rc"]
        raw = self.RC.get(rc, f"rc {rc}")
        status = {0: OPTIMAL, 1: DINF, 2: PINF}.get(rc, FAILED)
        it = re.findall(r"^Iter:\s*(\d+)", out, flags=re.M)
        dim = re.search(r"DIMACS error measures:\s*(.*)$", out, flags=re.M)
        dimacs = [float(x) for x in re.findall(FLOAT, dim.group(1))] if dim else None
        return {"status": status, "raw": raw, "iterations": int(it[-1]) if it else None,
                # CSDP "Dual objective" is b'y = SDPA-P c'x; "Primal objective" is SDPA-D.
                "objective": last_float(rf"^Dual objective value:\s*({FLOAT})", out),
                "dual_objective": last_float(rf"^Primal objective value:\s*({FLOAT})", out),
                "dimacs": dimacs if dimacs and len(dimacs) == 6 else None}


class Sdpa:
    name = "sdpa"
    PHASE = {"pdOPT": OPTIMAL, "dUNBD": PINF, "pINF_dFEAS": PINF, "pUNBD": DINF,
             "pFEAS_dINF": DINF}

    def __init__(self, threads: int):
        self.threads = threads

    def available(self) -> bool:
        return shutil.which("sdpa") is not None

    def noop(self) -> list[str]:
        return ["sdpa", "--version"]

    def command(self, file: Path, work: Path) -> list[str]:
        return ["sdpa", "-ds", str(file), "-o", str(work / "sdpa.out"), "-dimacs",
                "-numThreads", str(self.threads)]

    def parse(self, run: dict, work: Path) -> dict:
        out = run["stdout"]
        ph = re.findall(r"^phase\.value\s*=\s*(\S+)", out, flags=re.M)
        raw = ph[-1] if ph else f"no phase (rc {run['rc']})"
        it = re.findall(r"^\s*Iteration\s*=\s*(\d+)", out, flags=re.M)
        errs = [last_float(rf"^err{k}\s*=\s*({FLOAT})", out) for k in range(1, 7)]
        return {"status": self.PHASE.get(raw, FAILED), "raw": raw,
                "iterations": int(it[-1]) if it else None,
                "objective": last_float(rf"^objValPrimal\s*=\s*({FLOAT})", out),
                "dual_objective": last_float(rf"^objValDual\s*=\s*({FLOAT})", out),
                "dimacs": errs if all(e is not None for e in errs) else None,
                "solver_seconds": last_float(rf"^\s*total time\s*=\s*({FLOAT})", out)}


class Dsdp:
    name = "dsdp5"

    def available(self) -> bool:
        return shutil.which("dsdp5") is not None

    def noop(self) -> list[str]:
        return ["dsdp5"]  # prints its usage

    def command(self, file: Path, work: Path) -> list[str]:
        return ["dsdp5", str(file)]

    def parse(self, run: dict, work: Path) -> dict:
        out = run["stdout"]
        stop = re.findall(r"^(DSDP (?:Converged|Terminated|Finished)[^\n]*)", out, flags=re.M)
        raw = stop[-1].strip() if stop else f"no stop line (rc {run['rc']})"
        status = OPTIMAL if raw.startswith("DSDP Converged") and "upper bound" not in raw else FAILED
        # DSDP's dual (max b'y) is SDPA-P with the sign flipped.
        if "DSDP Primal Unbounded, Dual Infeasible" in out:
            status, raw = PINF, raw + "; Primal Unbounded, Dual Infeasible"
        elif "DSDP Dual Unbounded, Primal Infeasible" in out:
            status, raw = DINF, raw + "; Dual Unbounded, Primal Infeasible"
        it = re.findall(rf"^(\d+)\s+(?:{FLOAT})\s+(?:{FLOAT})\s+", out, flags=re.M)
        sol = last_float(rf"^DSDP Solution:\s*({FLOAT})", out)
        pobj = last_float(rf"^P Objective\s*:\s*({FLOAT})", out)
        names = ["P Infeasible", "Minimal P Eigenvalue", "D Infeasible", "Minimal D Eigenvalue",
                 "Relative P - D Objective values", "Relative X Dot S"]
        errs = [last_float(rf"^{re.escape(n)}:\s*({FLOAT})", out) for n in names]
        return {"status": status, "raw": raw, "iterations": int(it[-1]) if it else None,
                "objective": -sol if sol is not None else None,
                "dual_objective": -pobj if pobj is not None else None,
                "dimacs": errs if all(e is not None for e in errs) else None,
                "solver_seconds": last_float(rf"^DSDP Preparation and Solve Time:\s*({FLOAT})", out)}


# CVXOPT has no SDPA reader: this tiny one maps SDPA-P  min c'x s.t. sum x_i F_i - F_0 >= 0
# to cvxopt.solvers.sdp  min c'x s.t. Gl x <= hl, Gs x + s = hs, s >= 0, with G = -F_i, h = -F_0.
CVXOPT_RUNNER = r'''
import gzip, json, re, sys
from cvxopt import matrix, spmatrix, solvers
path = sys.argv[1]
f = gzip.open(path, "rt") if path.endswith(".gz") else open(path)
toks = []
for line in f:
    s = line.strip()
    if s and s[0] not in "\"*":
        toks += [t for t in re.split(r"[\s,(){}]+", s) if t]
m, nb = int(float(toks[0])), int(float(toks[1]))
bs = [int(float(t)) for t in toks[2:2 + nb]]
c = [float(t) for t in toks[2 + nb:2 + nb + m]]
rest = toks[2 + nb + m:]
lin_off, off = {}, 0
for k, b in enumerate(bs):
    if b < 0:
        lin_off[k] = off
        off += -b
nl = off
GI, GJ, GV, hl = [], [], [], [0.0] * nl
SI = {k: [] for k in range(nb) if bs[k] > 0}
SJ = {k: [] for k in SI}
SV = {k: [] for k in SI}
H = {k: [0.0] * (bs[k] * bs[k]) for k in SI}
for q in range(0, len(rest) - 4, 5):
    i, k, r, col = (int(float(t)) for t in rest[q:q + 4])
    v = -float(rest[q + 4])
    k -= 1; r -= 1; col -= 1
    if bs[k] < 0:
        if r != col:
            continue
        if i == 0:
            hl[lin_off[k] + r] += v
        else:
            GI.append(lin_off[k] + r); GJ.append(i - 1); GV.append(v)
    else:
        n = bs[k]
        pos = [col * n + r] if r == col else [col * n + r, r * n + col]
        for p in pos:
            if i == 0:
                H[k][p] += v
            else:
                SI[k].append(p); SJ[k].append(i - 1); SV[k].append(v)
solvers.options["show_progress"] = False
args = {}
if nl:
    args["Gl"] = spmatrix(GV, GI, GJ, (nl, m)); args["hl"] = matrix(hl)
args["Gs"] = [spmatrix(SV[k], SI[k], SJ[k], (bs[k] ** 2, m)) for k in SI]
args["hs"] = [matrix(H[k], (bs[k], bs[k])) for k in SI]
sol = solvers.sdp(matrix(c), **args)
print("CVXOPT_RESULT " + json.dumps({k: sol.get(k) for k in ("status", "primal objective",
      "dual objective", "gap", "relative gap", "primal infeasibility", "dual infeasibility",
      "iterations")}))
'''


class Cvxopt:
    name = "cvxopt"

    def available(self) -> bool:
        if not Path(SYSTEM_PYTHON).exists():
            return False
        r = subprocess.run([SYSTEM_PYTHON, "-c", "import cvxopt"], capture_output=True)
        return r.returncode == 0

    def noop(self) -> list[str]:
        return [SYSTEM_PYTHON, "-c", "import cvxopt.solvers"]

    def command(self, file: Path, work: Path) -> list[str]:
        return [SYSTEM_PYTHON, "-c", CVXOPT_RUNNER, str(file)]

    def parse(self, run: dict, work: Path) -> dict:
        m = re.search(r"^CVXOPT_RESULT (.*)$", run["stdout"], flags=re.M)
        if not m:
            tail = (run["stderr"].strip().splitlines() or ["?"])[-1][:60]
            return {"status": FAILED, "raw": f"no result (rc {run['rc']}): {tail}"}
        j = json.loads(m.group(1))
        raw = j.get("status") or "?"
        # cvxopt's primal is SDPA-P; a 'primal infeasible' status certifies SDPA-P infeasible.
        status = {"optimal": OPTIMAL, "primal infeasible": PINF, "dual infeasible": DINF}.get(raw, FAILED)
        return {"status": status, "raw": raw, "iterations": j.get("iterations"),
                "objective": j.get("primal objective"), "dual_objective": j.get("dual objective"),
                "dimacs": None}


# --------------------------------------------------------------------------------------------
# Environment record
# --------------------------------------------------------------------------------------------


def sh(cmd: list[str], cwd: Path | None = None) -> str:
    try:
        return subprocess.run(cmd, capture_output=True, text=True, timeout=30, cwd=cwd).stdout.strip()
    except (OSError, subprocess.TimeoutExpired):
        return ""


def blas_of(binary: str) -> str:
    path = shutil.which(binary) or binary
    libs = [ln.split()[0] for ln in sh(["ldd", path]).splitlines()
            if re.search(r"blas|lapack", ln, re.I)]
    if libs:
        return ", ".join(libs)
    try:
        if b"OpenBLAS" in Path(path).read_bytes():
            return "OpenBLAS linked statically"
    except OSError:
        pass
    return "none found"


def environment(args, binary: Path, solvers: list, threads_env: dict) -> dict:
    env: dict = {"date_utc": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M:%S")}
    commit = sh(["git", "rev-parse", "--short=12", "HEAD"], REPO)
    dirty = sh(["git", "status", "--porcelain", "--untracked-files=no"], REPO)
    env["git_commit"] = commit + (" (working tree modified)" if dirty else "")
    cache = binary.parent.parent / "CMakeCache.txt"
    build_type, compiler = "?", "?"
    if cache.exists():
        txt = cache.read_text(errors="replace")
        m = re.search(r"^CMAKE_BUILD_TYPE:\w+=(.*)$", txt, re.M)
        build_type = m.group(1) if m else "?"
        m = re.search(r"^CMAKE_CXX_COMPILER:\w+=(.*)$", txt, re.M)
        if m:
            compiler = (sh([m.group(1), "--version"]).splitlines() or [m.group(1)])[0]
    env["delaylmi_binary"] = str(binary)
    env["delaylmi_direction"] = args.direction
    env["build_type"] = build_type
    env["compiler"] = compiler
    cpu = "?"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    env["cpu"] = f"{cpu}, {os.cpu_count()} logical CPUs"
    env["load_average_start"] = " ".join(f"{x:.2f}" for x in os.getloadavg())
    env["threads"] = (f"{args.threads} ({', '.join(f'{k}={v}' for k, v in threads_env.items())}; "
                      f"delaylmi --threads {args.threads}; sdpa -numThreads {args.threads})")
    q = sh(["update-alternatives", "--query", "libblas.so.3-x86_64-linux-gnu"])
    m = re.search(r"^Value:\s*(.*)$", q, re.M)
    env["blas_alternative"] = m.group(1) if m else "?"
    q = sh(["update-alternatives", "--query", "liblapack.so.3-x86_64-linux-gnu"])
    m = re.search(r"^Value:\s*(.*)$", q, re.M)
    env["lapack_alternative"] = m.group(1) if m else "?"
    env["blas_linked"] = {s.name: blas_of(str(binary) if s.name == "delaylmi" else
                                          (SYSTEM_PYTHON if s.name == "cvxopt" else s.name))
                          for s in solvers if s.name != "cvxopt"}
    pk = sh(["dpkg-query", "-W", "-f", "${Package} ${Version}\\n", "coinor-csdp", "sdpa", "dsdp",
             "python3-cvxopt", "libopenblas0-pthread"])
    env["packages"] = "; ".join(pk.splitlines())
    env["python"] = platform.python_version()
    env["time_limit_s"] = args.time_limit
    env["repeats"] = args.repeats
    if args.quick_repeats > args.repeats:
        env["quick_repeats"] = (f"{args.quick_repeats} where every solver's first run took "
                                f"< {args.quick_seconds:g} s")
    return env


# --------------------------------------------------------------------------------------------
# Evaluation and output
# --------------------------------------------------------------------------------------------


def evaluate(res: dict, ref: dict | None) -> None:
    """Adds rel_error, tolerance, correct to a solver result."""
    res["rel_error"], res["tolerance"], res["correct"] = None, None, False
    if ref is None:
        res["expected"] = "?"
        return
    expected = ref.get("infeasible", "no").strip()
    if expected in (PINF, DINF):
        res["expected"] = expected
        res["correct"] = res["status"] == expected
        return
    res["expected"] = OPTIMAL
    txt = REFERENCE_OVERRIDES.get(ref.get("name", ""), ref.get("optimal_obj", "")).strip()
    if not txt:
        return
    opt = float(txt)
    tol = max(1e-6, unit_last_digit(txt) / abs(opt))
    res["tolerance"] = tol
    obj = res.get("objective")
    if obj is not None and math.isfinite(obj):
        res["rel_error"] = abs(obj - opt) / abs(opt)
    res["correct"] = res["status"] == OPTIMAL and res["rel_error"] is not None and res["rel_error"] <= tol


def mark(res: dict | None) -> str:
    if res is None:
        return "skipped"
    if res.get("timed_out"):
        return "TIMEOUT"
    if res["status"] == FAILED:
        return "FAIL"
    return "" if res["correct"] else "WRONG"


def fmt_time(res: dict | None) -> str:
    if res is None:
        return "skipped"
    if res.get("timed_out"):
        return f">{res['time']:.0f} TIMEOUT"
    m = mark(res)
    return f"{res['time']:.3f}" + (f" {m}" if m else "")


def fmt_e(x, spec=".1e") -> str:
    return "-" if x is None else format(x, spec)


def geomean(xs: list[float]):
    xs = [x for x in xs if x > 0]
    return math.exp(sum(map(math.log, xs)) / len(xs)) if xs else None


def table(header: list[str], rows: list[list[str]], markdown: bool) -> str:
    if markdown:
        out = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
        out += ["| " + " | ".join(r) + " |" for r in rows]
        return "\n".join(out)
    w = [max(len(str(x)) for x in col) for col in zip(header, *rows)]
    line = lambda r: "  ".join(str(x).rjust(w[i]) if i else str(x).ljust(w[i]) for i, x in enumerate(r))
    return "\n".join([line(header), "  ".join("-" * x for x in w)] + [line(r) for r in rows])


def report(env: dict, problems: list[dict], results: dict, names: list[str], peers: list[str],
           markdown: bool) -> str:
    o: list[str] = []
    h = "## " if markdown else ""
    o.append(f"{h}delaylmi peer benchmark ({len(problems)} problems)")
    o.append("")
    for k, v in env.items():
        if isinstance(v, dict):
            v = "; ".join(f"{a}: {b}" for a, b in v.items())
        o.append(f"- {k}: {v}" if markdown else f"  {k:20s} {v}")
    o.append("")
    # Main table: time of each solver and ratios.
    hdr = ["problem", "m"] + [f"{n} [s]" for n in names] + [f"delaylmi/{p}" for p in peers]
    rows = []
    for p in problems:
        r = [p["name"], str(p["m"])] + [fmt_time(results[p["name"]].get(n)) for n in names]
        d = results[p["name"]].get("delaylmi")
        for q in peers:
            e = results[p["name"]].get(q)
            if e is None:
                r.append("skipped")
            elif d and d["correct"] and e["correct"] and e["time"] > 0:
                r.append(f"{d['time'] / e['time']:.2f}")
            else:
                r.append("-")
        rows.append(r)
    runs = f"{env['repeats']} run{'s' if env['repeats'] != 1 else ''}" + (
        f"; of {env['quick_repeats']}" if env.get("quick_repeats") else "")
    o.append(f"{h}Wall time (median of {runs}; FAIL = solver gave up, WRONG = wrong status or "
             f"objective, TIMEOUT = killed at the time limit; ratios only where both are right)")
    o.append("")
    o.append(table(hdr, rows, markdown))
    o.append("")
    # Summary.
    o.append(f"{h}Summary")
    o.append("")
    srows = []
    for q in peers:
        both = [p["name"] for p in problems
                if (results[p["name"]].get("delaylmi") or {}).get("correct")
                and (results[p["name"]].get(q) or {}).get("correct")]
        if not any(results[p["name"]].get(q) for p in problems):
            srows.append([f"delaylmi/{q}", "skipped", "0", ""])
            continue
        g = geomean([results[n]["delaylmi"]["time"] / results[n][q]["time"] for n in both])
        srows.append([f"delaylmi/{q}", fmt_e(g, ".3f") if g else "-", str(len(both)), ""])
    ran = [n for n in names if any(results[p["name"]].get(n) for p in problems)]
    allok = [p["name"] for p in problems
             if all((results[p["name"]].get(n) or {}).get("correct") for n in ran)]
    for n in names:
        if n not in ran:
            srows.append([f"geomean time {n} [s]", "skipped", "0", ""])
            continue
        g = geomean([results[x][n]["time"] for x in allok])
        srows.append([f"geomean time {n} [s]", fmt_e(g, ".3f") if g else "-", str(len(allok)),
                      "over problems every solver got right"])
    o.append(table(["quantity", "value", "problems", "note"], srows, markdown))
    o.append("")
    crows = []
    for n in names:
        rs = [results[p["name"]].get(n) for p in problems]
        if all(r is None for r in rs):
            crows.append([n, "skipped", "", "", "", ""])
            continue
        rs = [r for r in rs if r is not None]
        crows.append([n, f"{sum(r['correct'] for r in rs)}/{len(rs)}",
                      str(sum(1 for r in rs if not r['correct'] and r['status'] != FAILED and not r.get('timed_out'))),
                      str(sum(1 for r in rs if r['status'] == FAILED and not r.get('timed_out'))),
                      str(sum(1 for r in rs if r.get('timed_out'))),
                      ", ".join(p["name"] for p in problems
                                if results[p["name"]].get(n) and not results[p["name"]][n]["correct"])])
    o.append(table(["solver", "right", "wrong", "failed", "timeout", "not right"], crows, markdown))
    o.append("")
    # Detail table.
    o.append(f"{h}Details (objective = SDPA-P c'x in the file's convention; rel.err vs optimal.tsv; "
             "DIMACS err1..err6 as the solver prints them; own = the solver's own timer where it prints one)")
    o.append("")
    drows = []
    for p in problems:
        for n in names:
            r = results[p["name"]].get(n)
            if r is None:
                drows.append([p["name"], n, "skipped"] + [""] * 9)
                continue
            d = r.get("dimacs")
            drows.append([p["name"], n, r["status"] + (" (TIMEOUT)" if r.get("timed_out") else ""),
                          str(r.get("raw", ""))[:48], "-" if r.get("iterations") is None else str(r["iterations"]),
                          fmt_e(r.get("objective"), ".8e"), fmt_e(r.get("rel_error")),
                          fmt_e(r.get("tolerance")), "ok" if r["correct"] else "no",
                          f"{r['time']:.3f}", fmt_e(r.get("solver_seconds"), ".3f"),
                          " ".join(fmt_e(abs(x)) for x in d) if d else "-"])
    o.append(table(["problem", "solver", "status", "reported", "iter", "objective", "rel.err", "tol",
                    "right", "wall [s]", "own [s]", "DIMACS |err1..6|"], drows, markdown))
    return "\n".join(o) + "\n"


# --------------------------------------------------------------------------------------------


def rerender(args) -> int:
    data = json.loads(Path(args.from_json).read_text())
    ref = read_reference(DATA / "optimal.tsv")
    problems = [{"name": p["name"], "path": Path(p["file"]), "m": p["m"], "blocks": p["blocks"]}
                for p in data["problems"]]
    results = {p["name"]: p["results"] for p in data["problems"]}
    names = [n for n in ["delaylmi"] + PEERS + ["cvxopt"] if any(n in r for r in results.values())]
    for p in problems:
        for r in results[p["name"]].values():
            evaluate(r, ref.get(p["name"]))
    peers = [n for n in names if n != "delaylmi"]
    print(report(data["environment"], problems, results, names, peers, markdown=False))
    if args.markdown:
        Path(args.markdown).write_text(report(data["environment"], problems, results, names, peers,
                                              markdown=True))
    return 0


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0],
                                 formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    ap.add_argument("--delaylmi", default=str(REPO / "build" / "release" / "cli" / "delaylmi"),
                    help="path of the delaylmi binary")
    ap.add_argument("--problems", nargs="+", metavar="NAME",
                    help="problem names or globs from tests/data/sdplib, or paths (default: all)")
    ap.add_argument("--subset", choices=["all", "small"], default="all",
                    help="small: m <= 200, >= 2 blocks, all blocks <= 50 (control-type)")
    ap.add_argument("--repeats", type=int, default=1, help="runs per (problem, solver); median time")
    ap.add_argument("--quick-repeats", type=int, default=5,
                    help="runs per (problem, solver) when every solver's first run was quick")
    ap.add_argument("--quick-seconds", type=float, default=1.0,
                    help="what counts as quick for --quick-repeats (wall seconds)")
    ap.add_argument("--time-limit", type=float, default=300.0, help="wall seconds per process")
    ap.add_argument("--direction", choices=["hkm", "nt"], default="hkm",
                    help="delaylmi's search direction (sdp solve --direction)")
    ap.add_argument("--threads", type=int, default=1, help="OPENBLAS_NUM_THREADS/OMP_NUM_THREADS for all")
    ap.add_argument("--solvers", nargs="+", default=None,
                    help="subset of delaylmi csdp sdpa dsdp5 cvxopt (default: all but cvxopt)")
    ap.add_argument("--cvxopt", action="store_true", help="also run cvxopt (slow on large problems)")
    ap.add_argument("--json", metavar="OUT", help="write machine-readable results")
    ap.add_argument("--markdown", metavar="OUT", help="write the tables as Markdown")
    ap.add_argument("--keep-logs", metavar="DIR", help="keep every solver's stdout/stderr here")
    ap.add_argument("--from-json", metavar="IN",
                    help="do not run anything: re-print the tables of a --json file (re-evaluated "
                         "against optimal.tsv)")
    args = ap.parse_args()
    if args.from_json:
        return rerender(args)
    if args.repeats < 1:
        ap.error("--repeats must be >= 1")

    binary = Path(args.delaylmi).resolve()
    wanted = args.solvers or (["delaylmi"] + PEERS + (["cvxopt"] if args.cvxopt else []))
    all_solvers = {"delaylmi": Delaylmi(binary, args.threads, args.direction), "csdp": Csdp(),
                   "sdpa": Sdpa(args.threads), "dsdp5": Dsdp(), "cvxopt": Cvxopt()}
    for w in wanted:
        if w not in all_solvers:
            ap.error(f"unknown solver {w}")
    names = [n for n in ["delaylmi"] + PEERS + ["cvxopt"] if n in wanted]
    avail = {n: all_solvers[n].available() for n in names}
    for n in names:
        if not avail[n]:
            print(f"run_peers: {n} not found: skipped", file=sys.stderr)
    active = [all_solvers[n] for n in names if avail[n]]
    peers = [n for n in names if n != "delaylmi"]

    threads_env = {"OPENBLAS_NUM_THREADS": str(args.threads), "OMP_NUM_THREADS": str(args.threads),
                   "GOTO_NUM_THREADS": str(args.threads)}
    env = dict(os.environ, **threads_env)
    problems = discover(args)
    ref = read_reference(DATA / "optimal.tsv")
    info = environment(args, binary, active, threads_env)
    if not avail.get("delaylmi", True):
        info["delaylmi_binary"] += " (NOT FOUND: skipped)"
    # Process start-up cost (a no-op run of each binary): it dominates the smallest problems.
    with tempfile.TemporaryDirectory(prefix="run_peers_noop_") as tmp:
        info["startup_s"] = {s.name: f"{statistics.median(run_process(s.noop(), Path(tmp), env, 30)['wall'] for _ in range(5)):.3f}"
                             for s in active}
    print(f"run_peers: {len(problems)} problems, solvers {', '.join(s.name for s in active)}, "
          f"repeats {args.repeats}, time limit {args.time_limit:g} s, threads {args.threads}",
          file=sys.stderr)

    results: dict[str, dict] = {p["name"]: {} for p in problems}
    logs = Path(args.keep_logs) if args.keep_logs else None
    if logs:
        logs.mkdir(parents=True, exist_ok=True)
    ratio_peers = list(peers)

    def write_outputs(done: list[dict]) -> None:
        info["load_average_end"] = " ".join(f"{x:.2f}" for x in os.getloadavg())
        if args.markdown:
            Path(args.markdown).write_text(report(info, done, results, names, ratio_peers, markdown=True))
        if args.json:
            out = {"environment": info,
                   "problems": [{"name": p["name"], "file": str(p["path"]), "m": p["m"],
                                 "blocks": p["blocks"], "results": results[p["name"]]} for p in done]}
            Path(args.json).write_text(json.dumps(out, indent=1, default=str) + "\n")

    # Run the small files first (a run cut short still has most rows); report in table order.
    run_order = sorted(problems, key=lambda p: p["path"].stat().st_size * (8 if p["path"].suffix == ".gz" else 1))
    done_names: set[str] = set()
    with tempfile.TemporaryDirectory(prefix="run_peers_") as tmp:
        tmp = Path(tmp)
        for p in run_order:
            file = p["path"]
            if file.suffix == ".gz":  # peers read plain SDPA only
                plain = tmp / file.name[:-3]
                with gzip.open(file, "rb") as fi, plain.open("wb") as fo:
                    shutil.copyfileobj(fi, fo)
                file = plain
            runs: dict[str, list] = {s.name: [] for s in active}
            repeats = args.repeats
            rep = 0
            while rep < repeats:
                order = active if rep % 2 == 0 else active[::-1]
                for s in order:
                    # A fresh empty directory per run: no param.csdp / param.sdpa is picked up.
                    work = tmp / f"{p['name']}.{s.name}.{rep}"
                    work.mkdir()
                    run = run_process(s.command(file, work), work, env, args.time_limit)
                    parsed = s.parse(run, work)
                    if run["timed_out"]:
                        parsed["status"], parsed["raw"] = FAILED, f"killed after {args.time_limit:g} s"
                    parsed.update(wall=run["wall"], cpu=run["cpu"], rc=run["rc"],
                                  timed_out=run["timed_out"], command=" ".join(run["cmd"][:2] + ["..."])
                                  if s.name == "cvxopt" else " ".join(run["cmd"]))
                    runs[s.name].append(parsed)
                    if logs:
                        (logs / f"{p['name']}.{s.name}.{rep}.out").write_text(run["stdout"] + run["stderr"])
                    shutil.rmtree(work, ignore_errors=True)
                    print(f"  {p['name']:10s} {s.name:8s} rep {rep + 1}: {run['wall']:8.3f} s  "
                          f"{parsed['status']:17s} ({parsed.get('raw')})", file=sys.stderr, flush=True)
                # A problem every solver finished within --quick-seconds is run --quick-repeats
                # times in all: one launch of a few milliseconds is at the mercy of one page-cache
                # or scheduler hiccup (a 2x outlier decided a ratio when repeats was 1).
                if rep == 0 and all(r[0]["wall"] < args.quick_seconds for r in runs.values()):
                    repeats = max(repeats, args.quick_repeats)
                rep += 1
            for s in active:
                rs = runs[s.name]
                first = dict(rs[0])
                first["times"] = [r["wall"] for r in rs]
                first["time"] = statistics.median(first["times"])
                first["cpu_median"] = statistics.median(r["cpu"] for r in rs)
                if any(r["timed_out"] for r in rs):
                    first["timed_out"], first["status"] = True, FAILED
                if any(r["status"] != first["status"] for r in rs):
                    first["status_varies"] = [r["status"] for r in rs]
                evaluate(first, ref.get(p["name"]))
                results[p["name"]][s.name] = first
            if file != p["path"]:
                file.unlink()
            done_names.add(p["name"])
            write_outputs([q for q in problems if q["name"] in done_names])  # partial results

    write_outputs(problems)
    print(report(info, problems, results, names, ratio_peers, markdown=False))
    return 0


if __name__ == "__main__":
    sys.exit(main())
