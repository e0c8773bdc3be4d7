"""Pinocchio side of the kinematics side-by-side run (see kin_pinocchio.sh).

usage: python kin_pinocchio.py ARM.urdf MODROB_BIN ARM.aim MODROB_JSON [PINOCCHIO_CPP_JSON] [CALLS]

1. Loads modrob's exported URDF of the 6-DOF arm with pinocchio.buildModelFromUrdf.
2. Checks it against modrob at 20 seeded postures: the pose of link v7 (`modrob fk
   --json`) and the spatial Jacobian (`modrob jacobian --json`, thesis (5.26)) against
   Pinocchio's frame placement and its WORLD-frame joint Jacobian of e6 (the same
   matrix: twists of the joint axes in the base frame). Stops if they differ by more
   than 1e-9.
3. Times, from Python, forwardKinematics and computeJointJacobians (FK + every joint's
   WORLD Jacobian) per call over 256 seeded postures cycled: the median over 7 rounds
   of the mean of CALLS calls. These include the Python-to-C++ call overhead.
4. Prints a table with modrob's and k's figures (measured by the Rust example
   kin_side_by_side in the same script run) and Pinocchio's C++ figures (from
   kin_pinocchio.cpp, same run) when given.
"""

import json
import math
import os
import subprocess
import sys
import time

import numpy as np
import pinocchio as pin


def q_of(model, angles):
    """Pinocchio configuration for joint angles given in modrob's order (e1..e6):
    continuous joints take (cos, sin)."""
    q = pin.neutral(model)
    for j in range(1, model.njoints):
        name = model.names[j]
        k = int(name[1:]) - 1  # "e3" -> modrob variable 2 (R joints: one each)
        iq, nq = model.joints[j].idx_q, model.joints[j].nq
        if nq == 2:
            q[iq], q[iq + 1] = math.cos(angles[k]), math.sin(angles[k])
        else:
            q[iq] = angles[k]
    return q


def modrob_json(binary, *args):
    out = subprocess.run([binary, *args, "--json"], check=True, capture_output=True, text=True)
    return json.loads(out.stdout)


def median_ns(calls, f):
    rounds = []
    for _ in range(7):
        t = time.perf_counter()
        f(calls)
        rounds.append((time.perf_counter() - t) * 1e9 / calls)
    rounds.sort()
    return rounds[3]


def main():
    urdf, binary, aim, modrob_file = sys.argv[1:5]
    cpp_file = sys.argv[5] if len(sys.argv) > 5 and sys.argv[5] != "-" else None
    calls = int(sys.argv[6]) if len(sys.argv) > 6 else 100_000
    model = pin.buildModelFromUrdf(urdf)
    data = model.createData()
    if model.nv != 6:
        sys.exit(f"Pinocchio sees nv = {model.nv}, expected 6")
    names = [model.names[j] for j in range(1, model.njoints)]
    fid = model.getFrameId("v7")
    jid = model.getJointId("e6")
    order = [int(model.names[j][1:]) - 1 for j in range(1, model.njoints)]

    rng = np.random.default_rng(11)
    worst_pose = worst_jac = 0.0
    for _ in range(20):
        a = rng.uniform(-math.pi, math.pi, 6)
        angles = ",".join(f"{x:.17g}" for x in a)
        fk = modrob_json(binary, "fk", "--aim", aim, "--angles", angles)
        jac = modrob_json(binary, "jacobian", "--aim", aim, "--angles", angles)
        q = q_of(model, a)
        pin.forwardKinematics(model, data, q)
        pin.updateFramePlacements(model, data)
        t_pin = data.oMf[fid].homogeneous
        t_mod = np.array(next(l["transform"] for l in fk["links"] if l["link"] == 7))
        worst_pose = max(worst_pose, float(np.abs(t_pin - t_mod).max()))
        pin.computeJointJacobians(model, data, q)
        j_pin = pin.getJointJacobian(model, data, jid, pin.ReferenceFrame.WORLD)
        j_mod = np.array(jac["spatial"])
        # Pinocchio's velocity index v follows its joint order; modrob's the AIM columns.
        j_mod = j_mod[:, order]
        worst_jac = max(worst_jac, float(np.abs(j_pin - j_mod).max()))
    print(f"joints {names}; modrob vs Pinocchio at 20 postures: "
          f"pose of v7 differs by {worst_pose:.2e}, spatial Jacobian by {worst_jac:.2e}")
    if worst_pose > 1e-9 or worst_jac > 1e-9:
        sys.exit("modrob and Pinocchio disagree")

    qs = [q_of(model, rng.uniform(-math.pi, math.pi, 6)) for _ in range(256)]

    def fk_loop(n):
        for i in range(n):
            pin.forwardKinematics(model, data, qs[i & 255])

    def jac_loop(n):
        for i in range(n):
            pin.computeJointJacobians(model, data, qs[i & 255])

    wall0, cpu0 = time.perf_counter(), time.process_time()
    py_fk = median_ns(calls, fk_loop)
    py_jac = median_ns(calls, jac_loop)
    py_cpu = min(1.0, (time.process_time() - cpu0) / (time.perf_counter() - wall0))

    with open(modrob_file) as f:
        mod = json.load(f)
    cpp = None
    if cpp_file:
        with open(cpp_file) as f:
            cpp = json.load(f)
    m, k = mod["modrob_ns"], mod["k_ns"]
    rows = [
        ("modrob (Rust)", m["fk"], m["fk_spatial_jacobian"], "FK+J^s (5.26); FK+J^E (5.69): %.0f ns; cpu %.2f" % (m["fk_end_link_jacobian"], mod["cpu_fraction"])),
        ("k 0.32 (Rust)", k["fk"], k["fk_jacobian"], "k::jacobian is J^E"),
    ]
    if cpp:
        rows.append(("Pinocchio %s (C++)" % pin.__version__, cpp["fk_ns"], cpp["fk_jacobians_ns"], "computeJointJacobians; cpu %.2f" % cpp["cpu_fraction"]))
    rows.append(("Pinocchio %s (Python)" % pin.__version__, py_fk, py_jac, "incl. Python call overhead; cpu %.2f" % py_cpu))
    print()
    print(f"{'wall ns per call (median of 7 rounds)':<34} {'FK':>8} {'FK + Jacobian':>14}  note (cpu = share of wall time on a CPU)")
    for name, a, b, note in rows:
        print(f"{name:<34} {a:>8.0f} {b:>14.0f}  {note}")
    print()
    ref = cpp if cpp else {"fk_ns": py_fk, "fk_jacobians_ns": py_jac}
    print("modrob vs Pinocchio%s: FK %.2fx, FK + Jacobian %.2fx (>1 = modrob faster)" % (
        " (C++)" if cpp else " (Python)",
        ref["fk_ns"] / m["fk"], ref["fk_jacobians_ns"] / m["fk_spatial_jacobian"]))
    print("modrob vs k: FK %.2fx, FK + Jacobian %.2fx (J^E vs J^E: %.2fx)" % (
        k["fk"] / m["fk"], k["fk_jacobian"] / m["fk_spatial_jacobian"], k["fk_jacobian"] / m["fk_end_link_jacobian"]))
    if os.environ.get("BENCH_JSON"):
        # The figures for `cargo xtask bench --side-by-side` (ns per call, wall).
        with open(os.environ["BENCH_JSON"], "w") as f:
            json.dump({
                "pinocchio_version": pin.__version__,
                "modrob": {"fk": m["fk"], "fk_jacobian": m["fk_spatial_jacobian"], "cpu_fraction": mod["cpu_fraction"]},
                "k": {"fk": k["fk"], "fk_jacobian": k["fk_jacobian"]},
                "pinocchio_cpp": {"fk": cpp["fk_ns"], "fk_jacobian": cpp["fk_jacobians_ns"], "cpu_fraction": cpp["cpu_fraction"]} if cpp else None,
                "pinocchio_python": {"fk": py_fk, "fk_jacobian": py_jac, "cpu_fraction": py_cpu},
            }, f)


if __name__ == "__main__":
    main()
