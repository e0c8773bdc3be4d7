"""Pinocchio side of the dynamics side-by-side run (see dyn_pinocchio.sh).

usage: python dyn_pinocchio.py ARM.urdf ARM.aim ARM_CATALOG IMPROV.urdf IMPROV_DB IMPROV_ASSEMBLY
                               MODROB_BIN MODROB_JSON [PINOCCHIO_CPP_JSON|-] [CALLS]

1. Loads modrob's exported URDFs (the 6-DOF arm over the catalog with masses, the
   6-DOF IMPROV assembly) with pinocchio.buildModelFromUrdf.
2. Checks Pinocchio's rnea, crba and computeGeneralizedGravity against `modrob
   dynamics --json` at 10 seeded states per robot (joints mapped by name); stops if
   they differ by more than 1e-9 relative to 1 + |value|.
3. Times, from Python, rnea, computeGeneralizedGravity and crba per call over 256
   seeded states cycled: the median over 7 rounds of the mean of CALLS calls. These
   include the Python-to-C++ call overhead (argument conversion, result wrapping),
   estimated as the time of the same call on a one-joint robot (one revolute link),
   which also does one joint's work: "minus overhead" subtracts it and so slightly
   flatters Pinocchio.
4. Prints a table beside modrob's figures (the Rust example dyn_side_by_side, same
   script run) and Pinocchio's C++ figures (dyn_pinocchio.cpp, same run) when given;
   with BENCH_JSON=FILE also writes them there as JSON.
"""

import json
import math
import os
import subprocess
import sys
import tempfile
import time

import numpy as np
import pinocchio as pin

ONE_JOINT = """<?xml version="1.0"?>
<robot name="one"><link name="a"/><link name="b"><inertial><origin xyz="0 0 0.1"/><mass value="1"/>
<inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
<joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
<limit lower="-3" upper="3" effort="1" velocity="1"/></joint></robot>
"""


def joints_of(model):
    return {model.names[j]: model.joints[j] for j in range(1, model.njoints)}


def to_pin(model, names, q):
    """Pinocchio's configuration for joint values in modrob's order."""
    joint = joints_of(model)
    pq = pin.neutral(model)
    for n, x in zip(names, q):
        j = joint[n]
        if j.nq == 2:
            pq[j.idx_q], pq[j.idx_q + 1] = math.cos(x), math.sin(x)
        else:
            pq[j.idx_q] = x
    return pq


def median_ns(calls, f):
    rounds = []
    for _ in range(7):
        t = time.perf_counter()
        f(calls)
        rounds.append((time.perf_counter() - t) * 1e9 / calls)
    rounds.sort()
    return rounds[3]


def states(model, rng):
    out = []
    for _ in range(256):
        q = pin.neutral(model)
        for j in range(1, model.njoints):
            jm = model.joints[j]
            x = rng.uniform(-math.pi, math.pi)
            if jm.nq == 2:
                q[jm.idx_q], q[jm.idx_q + 1] = math.cos(x), math.sin(x)
            else:
                q[jm.idx_q] = x
        out.append((q, rng.uniform(-2, 2, model.nv), rng.uniform(-3, 3, model.nv)))
    return out


def timings(model, calls):
    data = model.createData()
    xs = states(model, np.random.default_rng(7))

    def rnea(n):
        for i in range(n):
            q, v, a = xs[i & 255]
            pin.rnea(model, data, q, v, a)

    def grav(n):
        for i in range(n):
            pin.computeGeneralizedGravity(model, data, xs[i & 255][0])

    def crba(n):
        for i in range(n):
            pin.crba(model, data, xs[i & 255][0])

    return {"rnea": median_ns(calls, rnea), "gravity": median_ns(calls, grav), "crba": median_ns(calls, crba)}


def check(model, binary, robot_args, names):
    data = model.createData()
    rng = np.random.default_rng(11)
    worst = 0.0
    for _ in range(10):
        q, qd, qdd = (rng.uniform(-r, r, len(names)) for r in (math.pi, 2, 3))
        fmt = lambda v: ",".join(f"{x:.17g}" for x in v)
        out = subprocess.run(
            [binary, "dynamics", *robot_args, "--q", fmt(q), "--qd", fmt(qd), "--qdd", fmt(qdd), "--json"],
            check=True, capture_output=True, text=True,
        )
        m = json.loads(out.stdout)
        joint = joints_of(model)
        perm = [joint[n].idx_v for n in names]

        def v_pin(x):
            y = np.zeros(model.nv)
            y[perm] = x
            return y

        pq = to_pin(model, names, q)
        tau = pin.rnea(model, data, pq, v_pin(qd), v_pin(qdd))[perm]
        g = pin.computeGeneralizedGravity(model, data, pq)[perm]
        mm = pin.crba(model, data, pq)
        mm = (np.triu(mm) + np.triu(mm, 1).T)[np.ix_(perm, perm)]
        for ours, theirs in [(m["tau"], tau), (m["gravity"], g), (np.array(m["mass_matrix"]).ravel(), mm.ravel())]:
            worst = max(worst, float(np.max(np.abs(np.array(ours) - theirs) / (1 + np.abs(theirs)))))
    if worst > 1e-9:
        sys.exit(f"modrob dynamics and Pinocchio differ by {worst:e}")
    return worst


def main():
    arm_urdf, arm_aim, arm_cat, imp_urdf, imp_db, imp_asm, binary, modrob_file = sys.argv[1:9]
    cpp_file = sys.argv[9] if len(sys.argv) > 9 and sys.argv[9] != "-" else None
    calls = int(sys.argv[10]) if len(sys.argv) > 10 else 100_000
    arm = pin.buildModelFromUrdf(arm_urdf)
    imp = pin.buildModelFromUrdf(imp_urdf)
    arm_names = [f"e{k + 1}" for k in range(6)]
    asm = json.load(open(imp_asm))
    db = {m["header"]["ID"]: m for m in json.load(open(imp_db))["modules"]}
    imp_names = [f"m{i}.{mid}.{j['ID']}" for i, mid in enumerate(asm["moduleOrder"]) for j in db[mid].get("joints", [])]
    agree = {
        "arm": check(arm, binary, ["--aim", arm_aim, "--catalog", arm_cat], arm_names),
        "improv": check(imp, binary, ["--catalog", imp_db, "--assembly", imp_asm], imp_names),
    }
    print(f"agreement with modrob dynamics (10 states each, relative to 1 + |value|): {agree}")
    with tempfile.NamedTemporaryFile("w", suffix=".urdf", delete=False) as f:
        f.write(ONE_JOINT)
    one = pin.buildModelFromUrdf(f.name)
    os.unlink(f.name)
    t0 = time.process_time(); w0 = time.perf_counter()
    py = {"arm": timings(arm, calls), "improv": timings(imp, calls), "overhead": timings(one, calls)}
    py_cpu = min(1.0, (time.process_time() - t0) / (time.perf_counter() - w0))
    mod = json.load(open(modrob_file))
    cpp = json.load(open(cpp_file)) if cpp_file else None
    rows = []
    print(f"\nPinocchio {pin.__version__}; ns per call (median of 7 rounds); cpu_fraction modrob {mod['cpu_fraction']}, "
          f"C++ {cpp['cpu_fraction'] if cpp else '-'}, Python {py_cpu:.3f}")
    print(f"{'robot':8} {'call':8} {'modrob':>9} {'C++':>9} {'Python':>9} {'Py-ovh':>9} {'C++/modrob':>11} {'(Py-ovh)/modrob':>16}")
    for robot in ["arm", "improv"]:
        for call in ["rnea", "gravity", "crba"]:
            m = mod["modrob_ns"][robot][call]
            c = cpp[robot][call] if cpp else None
            p = py[robot][call]
            po = p - py["overhead"][call]
            rows.append({"robot": robot, "call": call, "modrob": m, "cpp": c, "python": p, "python_minus_overhead": po})
            cs, cr = ("-", "-") if c is None else (f"{c:.1f}", f"{c / m:.2f}")
            print(f"{robot:8} {call:8} {m:9.1f} {cs:>9} {p:9.1f} {po:9.1f} {cr:>11} {po / m:16.2f}")
    if os.environ.get("BENCH_JSON"):
        with open(os.environ["BENCH_JSON"], "w") as f:
            json.dump({"pinocchio_version": pin.__version__, "agreement": agree, "rows": rows, "overhead": py["overhead"],
                       "cpu_fraction": {"modrob": mod["cpu_fraction"], "cpp": cpp["cpu_fraction"] if cpp else None, "python": py_cpu}}, f)


if __name__ == "__main__":
    main()
