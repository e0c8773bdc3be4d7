"""Side-by-side: scipy.optimize.linprog(method="highs") on the LPs (2) of the grasps
that `cargo bench --bench fc3d` (with FC3D_SIDE_BY_SIDE=FILE) timed with modrob.

Builds the same unit primitive wrenches (Zheng & Qian eqs. (7), (8)), P, and
LP (2): maximise t.x subject to (w_j - P).x <= 1, t = -P, x free; compares z_max and
the verdict z_max < 1 with modrob's, and the per-call times. Run by fc3d_scipy.sh.
"""

import json
import os
import statistics
import sys
import time

import numpy as np
from scipy.optimize import linprog


def wrenches(grasp):
    m = grasp["sides"]
    mu = grasp["mu"]
    j = np.arange(1, m + 1)
    d = np.stack([np.ones(m), mu * np.cos(2 * j * np.pi / m), mu * np.sin(2 * j * np.pi / m)])
    out = []
    for c in grasp["contacts"]:
        r = np.array(c["position"])
        frame = np.array(c["frame"])  # row by row
        s = frame @ d  # 3 x m
        moment = np.cross(r[None, :], s.T)  # m x 3
        w = np.hstack([s.T, moment])
        out.append(w / np.linalg.norm(w, axis=1, keepdims=True))
    return np.vstack(out)


def main(path, repeats):
    data = json.load(open(path))
    assert data["wrenches"] == "unit"
    times, fastest, agree, zdiff = [], [], 0, []
    disagreements = []
    for i, g in enumerate(data["grasps"]):
        w = wrenches(g)
        p = w.mean(axis=0)
        a = w - p
        t = -p
        best = None
        call_times = []
        for _ in range(repeats):
            start = time.perf_counter()
            res = linprog(-t, A_ub=a, b_ub=np.ones(len(a)), bounds=[(None, None)] * 6, method="highs")
            call_times.append(time.perf_counter() - start)
            best = res
        times.append(statistics.median(call_times))
        fastest.append(min(call_times))
        if best.status == 0:
            z = -best.fun
            fc = z < 1.0 - 1e-9
        elif best.status == 3:
            z, fc = None, False
        else:
            raise SystemExit(f"grasp {i}: linprog status {best.status}: {best.message}")
        mz = g["modrob"]["z_max"]
        mfc = g["modrob"]["force_closure"]
        if fc == mfc:
            agree += 1
        else:
            disagreements.append((i, z, mz))
        if z is not None and mz is not None:
            zdiff.append(abs(z - mz))
    modrob = [g["modrob"]["seconds"] for g in data["grasps"]]
    modrob_fastest = [g["modrob"]["fastest_seconds"] for g in data["grasps"]]
    n = len(data["grasps"])
    ms, ss = statistics.median(modrob), statistics.median(times)
    mf, sf = statistics.median(modrob_fastest), statistics.median(fastest)
    print(f"grasps: {n} (4 contacts, m = 100, unit wrenches)")
    print(f"verdicts identical: {agree}/{n}; max |z_scipy - z_modrob| = {max(zdiff):.2e}")
    for d in disagreements[:10]:
        print(f"  disagreement: grasp {d[0]}: scipy z = {d[1]}, modrob z = {d[2]}")
    print(f"scipy: {repeats} calls per grasp")
    print(f"per-grasp median, median over grasps: modrob {ms * 1e6:.1f} us (whole test), scipy linprog(highs) {ss * 1e3:.3f} ms (LP only), ratio {ss / ms:.0f}x")
    print(f"per-grasp minimum, median over grasps: modrob {mf * 1e6:.1f} us, scipy {sf * 1e3:.3f} ms, ratio {sf / mf:.0f}x")
    if os.environ.get("BENCH_JSON"):
        # The figures for `cargo xtask bench --side-by-side` (seconds per call).
        import scipy
        with open(os.environ["BENCH_JSON"], "w") as f:
            json.dump({"grasps": n, "verdicts_identical": agree, "max_dz": max(zdiff),
                       "scipy_version": scipy.__version__, "scipy_repeats": repeats,
                       "modrob_median_s": ms, "modrob_min_s": mf,
                       "scipy_median_s": ss, "scipy_min_s": sf}, f)


if __name__ == "__main__":
    main(sys.argv[1], int(sys.argv[2]) if len(sys.argv) > 2 else 5)
