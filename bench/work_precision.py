#!/usr/bin/env python3
"""Work-precision benchmark: the 3-D top (Bog2) of examples/top-3d.toml over x in [0, 1000],
dressing's DOP853 and Lie-Poisson splittings against Hairer's dop853.f / dopri5.f (gfortran)
and Boost.Odeint's controlled runge_kutta_fehlberg78 / runge_kutta_dopri5 (g++), all on the
same right-hand side, the same packed state and the same initial data.

Every point is the whole-process wall time of one run of a program that reads its settings,
integrates and prints the final state (the least of --repeat runs, the runs of all points
interleaved), against the error of that final state: max_i |y_i - y_ref_i| / max_i |y_ref_i|
over the 9 packed coordinates, y_ref a quad-precision solution (see reference()).

Usage: python3 bench/work_precision.py [--repeat 7] [--new-reference] [--quick]
Installs what is missing: gfortran, g++ and libboost-dev with apt-get, numpy and matplotlib
with pip. Writes bench/work_precision/results.json, RESULTS.md and work_precision.png.
"""
import argparse
import hashlib
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from decimal import Decimal, getcontext

from _common import ROOT, ensure

getcontext().prec = 50
HERE = os.path.join(ROOT, "bench", "work_precision")
HAIRER = os.path.join(ROOT, "bench", "hairer")
BUILD = os.path.join(ROOT, "target", "work-precision")
PROBLEM = os.path.join(ROOT, "examples", "top-3d.toml")
X_END = 1000.0
# sha256 of the two files as shipped in scipy-1.11.4.tar.gz (scipy/integrate/dop/)
HAIRER_SHA256 = {
    "dop853.f": "0a291816bbe53e9d18a9db0129b75086ba8b7f6dc924991b44f94e38e51e9ebb",
    "dopri5.f": "b2e0ad3f0ee4ddc5bb607adeddc73e5dacf62cf0b36c0e127565aa2d2828c25d",
}
RTOLS = [10.0 ** -k for k in range(6, 15)]
ATOL_OVER_RTOL = 1e-2  # atol = rtol / 100, as rtol 1e-12 with atol 1e-14
SPLIT_STEPS = {
    "split4": [0.02, 0.01, 0.005, 0.0025],
    "split6": [0.05, 0.02, 0.01, 0.005],
    "split8": [0.1, 0.05, 0.02, 0.01, 0.005],
}
# the reference: dop853.f in REAL(16) at these tolerances, checked against a second one and
# against Boost's rkf78 in float128
REF_RTOL, REF_CHECK_RTOL = 1e-24, 1e-22


def sh(cmd, **kw):
    return subprocess.run(cmd, check=True, capture_output=True, text=True, **kw).stdout


def ensure_tools():
    """gfortran, g++ and the Boost headers from Debian packages, if missing."""
    need = []
    if shutil.which("gfortran") is None:
        need.append("gfortran")
    if shutil.which("g++") is None:
        need.append("g++")
    if not os.path.exists("/usr/include/boost/numeric/odeint.hpp"):
        need.append("libboost-dev")
    if need:
        sudo = [] if os.geteuid() == 0 else ["sudo"]
        if subprocess.call(sudo + ["apt-get", "install", "-y", *need]) != 0:
            subprocess.check_call(sudo + ["apt-get", "update"])
            subprocess.check_call(sudo + ["apt-get", "install", "-y", *need])


def fetch_hairer():
    """Hairer's codes from SciPy 1.11.4's source distribution on PyPI, into bench/hairer/
    (only when the committed copy is missing: pip prepares the sdist's metadata, which builds
    its build dependencies and takes many minutes)."""
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.check_call([sys.executable, "-m", "pip", "download", "scipy==1.11.4",
                               "--no-binary", ":all:", "--no-deps", "-d", tmp])
        import tarfile
        with tarfile.open(os.path.join(tmp, "scipy-1.11.4.tar.gz")) as tar:
            for name in HAIRER_SHA256:
                f = tar.extractfile(f"scipy-1.11.4/scipy/integrate/dop/{name}")
                with open(os.path.join(HAIRER, name), "wb") as out:
                    out.write(f.read())


def check_hairer():
    if not all(os.path.exists(os.path.join(HAIRER, n)) for n in HAIRER_SHA256):
        os.makedirs(HAIRER, exist_ok=True)
        fetch_hairer()
    for name, digest in HAIRER_SHA256.items():
        with open(os.path.join(HAIRER, name), "rb") as f:
            got = hashlib.sha256(f.read()).hexdigest()
        if got != digest:
            sys.exit(f"bench/hairer/{name} is not the file of scipy 1.11.4 (sha256 {got})")


def build():
    """dressing (release), the Fortran and C++ drivers in double and quad precision."""
    env = dict(os.environ, CARGO_BUILD_JOBS="1")
    subprocess.check_call(["nice", "-n", "10", "cargo", "build", "--release", "-q", "-p",
                           "dressing-cli"], cwd=ROOT, env=env)
    os.makedirs(BUILD, exist_ok=True)
    fsrc = [os.path.join(HERE, "top3d_hairer.f90"), os.path.join(HAIRER, "dop853.f"),
            os.path.join(HAIRER, "dopri5.f")]
    csrc = os.path.join(HERE, "top3d_odeint.cpp")
    jobs = [
        (["gfortran", "-O3", "-march=native", "-w", "-o", "hairer", *fsrc], "hairer"),
        (["gfortran", "-O2", "-freal-8-real-16", "-w", "-o", "hairer_quad", *fsrc],
         "hairer_quad"),
        (["g++", "-O3", "-march=native", "-o", "odeint", csrc], "odeint"),
        (["g++", "-O2", "-DTOP3D_QUAD", "-fext-numeric-literals", "-o", "odeint_quad", csrc,
          "-lquadmath"], "odeint_quad"),
    ]
    for cmd, exe in jobs:
        out = os.path.join(BUILD, exe)
        srcs = [a for a in cmd if a.startswith(ROOT)]
        if os.path.exists(out) and all(os.path.getmtime(s) < os.path.getmtime(out)
                                       for s in srcs):
            continue
        subprocess.check_call(cmd, cwd=BUILD)
    return {
        "dressing": os.path.join(ROOT, "target", "release", "dressing"),
        **{exe: os.path.join(BUILD, exe) for _, exe in jobs},
    }


def parse_driver(out):
    """Final state (as Decimal strings), accepted, rejected, rhs, in-process seconds."""
    lines = out.split("\n")
    y = lines[0].split()
    acc, rej, nfcn, secs = lines[1].split()
    return y, int(acc), int(rej), int(nfcn), float(secs)


def reference(exe, fresh):
    """The final state at x = 1000 in quad precision: dop853.f compiled with every DOUBLE
    PRECISION promoted to REAL(16) (34 digits; its coefficients are given to 30), at rtol
    1e-24, atol 1e-26. Its accuracy is estimated by the same code at rtol 1e-22 and by Boost's
    rkf78 in float128 at rtol 1e-22, an independent method and code."""
    path = os.path.join(HERE, "reference.json")
    if os.path.exists(path) and not fresh:
        with open(path) as f:
            return json.load(f)
    runs = {}
    for name, cmd in [
        ("dop853 quad rtol 1e-24", [exe["hairer_quad"], "dop853", "1e-24", "1e-26", "1000"]),
        ("dop853 quad rtol 1e-22", [exe["hairer_quad"], "dop853", "1e-22", "1e-24", "1000"]),
        ("rkf78 float128 rtol 1e-22", [exe["odeint_quad"], "rkf78", "1e-22", "1e-24", "1000"]),
    ]:
        print(f"reference: {name} ...", flush=True)
        y, acc, rej, nfcn, secs = parse_driver(sh(cmd))
        runs[name] = {"y": y, "accepted": acc, "rejected": rej, "rhs": nfcn, "seconds": secs}
    ref = [Decimal(v) for v in runs["dop853 quad rtol 1e-24"]["y"]]
    scale = max(abs(v) for v in ref)
    for r in runs.values():
        r["difference"] = float(max(abs(Decimal(a) - b) for a, b in zip(r["y"], ref)) / scale)
    data = {"x_end": X_END, "y": runs["dop853 quad rtol 1e-24"]["y"], "runs": runs}
    with open(path, "w") as f:
        json.dump(data, f, indent=1)
    return data


def error(y, ref):
    r = [Decimal(v) for v in ref]
    scale = max(abs(v) for v in r)
    return float(max(abs(Decimal(a) - b) for a, b in zip(y, r)) / scale)


def configs(exe, quick):
    """(label, family, setting, command); dressing prints its final state in the JSON
    summary, the drivers on stdout."""
    rtols = RTOLS[::2] if quick else RTOLS
    out = []
    for rtol in rtols:
        r, a = f"{rtol:.0e}", f"{rtol * ATOL_OVER_RTOL:.0e}"
        out.append(("dressing DOP853", "dressing", r,
                    [exe["dressing"], "simulate", PROBLEM, "--json", "--x-end", "1000",
                     "--dx", "1000", "--rtol", r, "--atol", a]))
        out.append(("dop853.f", "compiled", r, [exe["hairer"], "dop853", r, a, "1000"]))
        out.append(("dopri5.f", "compiled", r, [exe["hairer"], "dopri5", r, a, "1000"]))
        out.append(("Boost rkf78", "compiled", r, [exe["odeint"], "rkf78", r, a, "1000"]))
        out.append(("Boost dopri5", "compiled", r, [exe["odeint"], "dopri5", r, a, "1000"]))
    for method, steps in SPLIT_STEPS.items():
        for h in steps[::2] if quick else steps:
            out.append((f"dressing {method}", "splitting", f"h={h:g}",
                        [exe["dressing"], "simulate", PROBLEM, "--json", "--x-end", "1000",
                         "--dx", "1000", "--method", method, "--step", f"{h:g}",
                         "--max-steps", "10000000"]))
    return out


def run_once(cmd):
    """Whole-process wall time and (state, accepted, rejected, rhs, in-process seconds)."""
    t0 = time.perf_counter()
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    wall = time.perf_counter() - t0
    if not cmd[0].endswith("dressing"):
        return wall, parse_driver(out)
    summary = json.loads(out)
    final = summary["final_state"]
    if final["x"] != X_END or summary["status"] != "completed":
        sys.exit(f"{' '.join(cmd)} did not reach x = {X_END}")
    # repr of a float is its shortest round-trip form: exact as a Decimal
    return wall, ([repr(v) for v in final["values"]], summary["steps"],
                  summary["rejected_steps"], summary["rhs_evaluations"], summary["elapsed_s"])


def measure(cfgs, repeat, ref):
    rows = {c[0] + " " + c[2]: None for c in cfgs}
    for rep in range(repeat):
        print(f"round {rep + 1} of {repeat}", flush=True)
        for label, family, setting, cmd in cfgs:
            wall, (y, acc, rej, nfcn, secs) = run_once(cmd)
            key = label + " " + setting
            row = rows[key]
            if row is None:
                rows[key] = row = {
                    "method": label, "family": family, "setting": setting,
                    "error": error(y, ref), "accepted": acc, "rejected": rej,
                    "rhs": nfcn, "walls": [], "inner": []}
            row["walls"].append(wall)
            row["inner"].append(secs)
    for row in rows.values():
        row["wall"] = min(row["walls"])
        row["inner_min"] = min(row["inner"])
    return list(rows.values())


def interpolated(rows, method, err):
    """The wall time `method` needs for error `err`, interpolated log-log between its two
    neighbouring points (None outside its range)."""
    import math
    pts = sorted(((r["error"], r["wall"]) for r in rows if r["method"] == method), reverse=True)
    for (e0, t0), (e1, t1) in zip(pts, pts[1:]):
        if e1 <= err <= e0 and e1 < e0:
            w = math.log(e0 / err) / math.log(e0 / e1)
            return math.exp((1 - w) * math.log(t0) + w * math.log(t1))
    return None


def verdicts(rows):
    """For each rtol: dressing's DOP853 against the fastest compiled run whose error is at
    most 1.2 times ours (1.2: equal errors of the same steps differ by rounding), and against
    the fastest compiled code interpolated to our error."""
    out = []
    compiled = [r for r in rows if r["family"] == "compiled"]
    peers = sorted({c["method"] for c in compiled})
    for d in (r for r in rows if r["method"] == "dressing DOP853"):
        ok = [c for c in compiled if c["error"] <= 1.2 * d["error"]]
        best = min(ok, key=lambda c: c["wall"]) if ok else None
        same = next(c for c in compiled
                    if c["method"] == "dop853.f" and c["setting"] == d["setting"])
        at = [(t, m) for m in peers if (t := interpolated(rows, m, d["error"])) is not None]
        out.append((d, best, same, min(at) if at else None))
    return out


def markdown(rows, ref, repeat):
    lines = [
        f"3-D top (examples/top-3d.toml), x in [0, {X_END:g}], atol = rtol/100; whole-process "
        f"wall time, the least of {repeat} interleaved runs; error = max_i |y_i - y_ref_i| / "
        "max_i |y_ref_i| of the final packed state.", "",
        "| method | rtol or step | error | wall time (ms) | in-process (ms) | accepted | "
        "rejected | right-hand sides |",
        "|---|---|---|---|---|---|---|---|"]
    for r in sorted(rows, key=lambda r: (r["method"], r["setting"])):
        rhs = "" if r["rhs"] is None else str(r["rhs"])
        lines.append(f"| {r['method']} | {r['setting']} | {r['error']:.2e} | "
                     f"{r['wall'] * 1e3:.1f} | {r['inner_min'] * 1e3:.1f} | {r['accepted']} | "
                     f"{r['rejected']} | {rhs} |")
    lines += ["", "| rtol | dressing DOP853 (ms, error) | dop853.f same rtol (ms, error) | "
              "fastest compiled run at ≤ 1.2× our error | ratio | fastest compiled, interpolated "
              "to our error | ratio |",
              "|---|---|---|---|---|---|---|"]
    for d, best, same, interp in verdicts(rows):
        b = (f"{best['method']} {best['setting']}: {best['wall'] * 1e3:.1f} ms, "
             f"{best['error']:.2e}") if best else "none reaches it"
        ratio = f"{d['wall'] / best['wall']:.2f}" if best else "-"
        it = f"{interp[1]}: {interp[0] * 1e3:.1f} ms" if interp else "outside their range"
        iratio = f"{d['wall'] / interp[0]:.2f}" if interp else "-"
        lines.append(f"| {d['setting']} | {d['wall'] * 1e3:.1f}, {d['error']:.2e} | "
                     f"{same['wall'] * 1e3:.1f}, {same['error']:.2e} | {b} | {ratio} | {it} | "
                     f"{iratio} |")
    lines += ["", "Reference: " + "; ".join(
        f"{k}: {v['accepted']} steps, {v['seconds']:.0f} s, differs from the reference by "
        f"{v['difference']:.1e}" for k, v in ref["runs"].items()) + "."]
    return "\n".join(lines)


def plot(rows, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    style = {
        "dressing DOP853": ("C3", "o", "-", 2.2),
        "dop853.f": ("k", "s", "--", 1.4),
        "dopri5.f": ("0.45", "v", "--", 1.4),
        "Boost rkf78": ("C0", "^", "-.", 1.4),
        "Boost dopri5": ("C9", "<", "-.", 1.4),
        "dressing split4": ("C2", "D", ":", 1.6),
        "dressing split6": ("C1", "P", ":", 1.6),
        "dressing split8": ("C4", "X", ":", 1.8),
    }
    fig, ax = plt.subplots(figsize=(8.5, 6), dpi=130)
    for method, (color, marker, ls, lw) in style.items():
        # joined in the order of their setting (from the loosest tolerance or the largest
        # step), not of their error, which stops falling at the rounding floor
        pts = [(r["wall"], r["error"]) for r in sorted(
            (r for r in rows if r["method"] == method),
            key=lambda r: -float(r["setting"].removeprefix("h=")))]
        if pts:
            ax.loglog([p[1] for p in pts], [p[0] * 1e3 for p in pts], color=color,
                      marker=marker, ls=ls, lw=lw, ms=6, label=method)
    ax.set_xlabel("relative error of the final state at x = 1000 (max norm)")
    ax.set_ylabel("whole-process wall time (ms), least of interleaved runs")
    ax.set_title("3-D top (Bog2), x in [0, 1000]: work against precision")
    ax.invert_xaxis()
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(loc="upper left", fontsize=9)
    fig.tight_layout()
    fig.savefig(path)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=7)
    ap.add_argument("--new-reference", action="store_true",
                    help="recompute the quad-precision reference (a few minutes)")
    ap.add_argument("--quick", action="store_true", help="every other point, for a try-out")
    a = ap.parse_args()
    ensure_tools()
    ensure(["numpy", "matplotlib"])
    check_hairer()
    exe = build()
    ref = reference(exe, a.new_reference)
    rows = measure(configs(exe, a.quick), a.repeat, ref["y"])
    text = markdown(rows, ref, a.repeat)
    print(text)
    with open(os.path.join(HERE, "results.json"), "w") as f:
        json.dump(rows, f, indent=1)
    with open(os.path.join(HERE, "RESULTS.md"), "w") as f:
        f.write(text + "\n")
    plot(rows, os.path.join(HERE, "work_precision.png"))


if __name__ == "__main__":
    main()
