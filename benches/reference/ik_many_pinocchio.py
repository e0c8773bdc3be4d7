"""Pinocchio side of the stacked-IK side-by-side run (see ik_many_pinocchio.sh).

usage: python ik_many_pinocchio.py MODROB_JSON URDF_DIR

For each robot of MODROB_JSON (written by the Rust example ik_many_side_by_side in
the same script run: the hexapod's six foot positions, the 60-DOF snake's end pose),
loads modrob's URDF of it (URDF_DIR/<name>.urdf, from `modrob urdf`) with
Pinocchio and solves the same targets from the zero posture with the IK a Pinocchio
user writes (Pinocchio's IK example, stacked): per iteration, forwardKinematics and
computeJointJacobians, each target's frame Jacobian in LOCAL_WORLD_ALIGNED (the
velocity of the frame's origin and the angular velocity in the world frame: modrob's
J^E of (5.69)), stacked; the error (positions; for a pose, log3 of the rotation
error); and the damped least-squares step dq = J^T (J J^T + lambda I)^-1 e solved by
numpy (lambda = 1e-8, steps longer than 0.5 rad scaled down, as modrob's max step),
until the residual is below modrob's tolerance or 100 iterations. Prints, per robot,
converged cases, iterations, microseconds per solve and per iteration, and the ratio
to modrob's figures from the same run (modrob's iteration is a damped Newton step
with a Levenberg-Marquardt safeguard: a different iteration count, so both per solve
and per iteration are given).
"""

import json
import math
import os
import sys
import time

import numpy as np
import pinocchio as pin


def main():
    modrob_file, urdf_dir = sys.argv[1:3]
    with open(modrob_file) as f:
        mod = json.load(f)
    tol = mod["tolerance"]
    out = []
    for robot in mod["robots"]:
        name = os.path.splitext(os.path.basename(robot["robot"]))[0]
        model = pin.buildModelFromUrdf(os.path.join(urdf_dir, name + ".urdf"))
        data = model.createData()
        if model.nv != robot["dof"]:
            sys.exit(f"{name}: Pinocchio sees nv = {model.nv}, modrob {robot['dof']}")
        frames = [model.getFrameId(f"v{l}") for l in robot["end_links"]]

        def solve(targets):
            q = pin.neutral(model)
            for it in range(100):
                pin.forwardKinematics(model, data, q)
                pin.computeJointJacobians(model, data, q)
                pin.updateFramePlacements(model, data)
                es, js = [], []
                for fid, t in zip(frames, targets):
                    m = data.oMf[fid]
                    j = pin.getFrameJacobian(model, data, fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
                    if "position" in t:
                        es.append(np.asarray(t["position"]) - m.translation)
                        js.append(j[:3])
                    else:
                        g = np.asarray(t["pose"])
                        es.append(g[:3, 3] - m.translation)
                        es.append(pin.log3(g[:3, :3] @ m.rotation.T))
                        js.append(j)
                e = np.concatenate(es)
                if np.linalg.norm(e) < tol:
                    return True, it
                jm = np.vstack(js)
                dq = jm.T @ np.linalg.solve(jm @ jm.T + 1e-8 * np.eye(jm.shape[0]), e)
                n = np.linalg.norm(dq)
                if n > 0.5:
                    dq *= 0.5 / n
                q = pin.integrate(model, q, dq)
            return False, 100

        cases = robot["targets"]
        results = [solve(t) for t in cases]
        conv = sum(1 for c, _ in results if c)
        its = sum(i for _, i in results) / len(cases)
        rounds = []
        for _ in range(3):
            t0 = time.perf_counter()
            for t in cases:
                solve(t)
            rounds.append((time.perf_counter() - t0) * 1e9 / len(cases))
        rounds.sort()
        ns = rounds[1]
        row = {
            "robot": robot["robot"],
            "dof": robot["dof"],
            "cases": len(cases),
            "pinocchio": {"converged": conv, "iterations_per_solve": its, "ns_per_solve": ns,
                          "ns_per_iteration": ns / max(its, 1.0)},
            "modrob": {k: robot[k] for k in ("converged", "iterations_per_solve", "ns_per_solve", "ns_per_iteration")},
        }
        out.append(row)
        p, m = row["pinocchio"], row["modrob"]
        print(f"{name}: {robot['dof']} DOF, {len(cases)} cases")
        print(f"  modrob (Rust, solve_ik_many):      {m['converged']:3d} converged, {m['iterations_per_solve']:5.1f} it, "
              f"{m['ns_per_solve'] / 1e3:9.1f} us/solve, {m['ns_per_iteration'] / 1e3:7.2f} us/it")
        print(f"  Pinocchio + numpy (Python loop):   {p['converged']:3d} converged, {p['iterations_per_solve']:5.1f} it, "
              f"{p['ns_per_solve'] / 1e3:9.1f} us/solve, {p['ns_per_iteration'] / 1e3:7.2f} us/it")
        print(f"  ratio Pinocchio/modrob: per solve {p['ns_per_solve'] / m['ns_per_solve']:.1f}x, "
              f"per iteration {p['ns_per_iteration'] / m['ns_per_iteration']:.1f}x")
    if os.environ.get("BENCH_JSON"):
        with open(os.environ["BENCH_JSON"], "w") as f:
            json.dump({"pinocchio_version": pin.__version__, "rows": out}, f)


if __name__ == "__main__":
    main()
