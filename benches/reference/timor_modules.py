"""Reference numbers from Timor-python for modrob's module-database tests.

Writes fixtures/modules/timor-reference.json:

- "liu": Science2019 counts, len(Science2019(db, **args)), for several settings on
  both shipped databases;
- "assemblies": random serial assemblies drawn from Science2019 listings (seeded),
  each at a random base pose and random joint positions within the limits, with
  every body frame's world pose and the TCP pose from Timor's Pinocchio model
  (ModuleAssembly.from_json_data(...).robot, frames "module.body", TCP = the
  model's last frame).

Run by benches/reference/timor_modules.sh (which builds the Timor venv) and by
`cargo xtask fixtures` where a Timor venv is at hand; never needed by CI.

The output is the same byte for byte on every run: every random choice comes from
one seeded `random.Random` (and numpy's global generator is seeded too), modules
are picked from lists sorted by ID, the script runs with PYTHONHASHSEED=0 (it
re-executes itself so when it is not set) so that the order in which Timor walks
its sets of modules and connections does not change from run to run, and each
assembly's `moduleConnection` is written sorted.
"""
import os
import sys

if os.environ.get("PYTHONHASHSEED") != "0":
    os.environ["PYTHONHASHSEED"] = "0"
    os.execv(sys.executable, [sys.executable] + sys.argv)

import json
import random
from pathlib import Path

import numpy as np
import pinocchio as pin
import timor
from timor.Module import ModuleAssembly, ModulesDB
from timor.configuration_search.LiuIterator import Science2019

root = Path(sys.argv[1])
out = Path(sys.argv[2])
names = ["IMPROV", "geometric_primitive_modules"]
dbs = {n: ModulesDB.from_json_file(root / "fixtures" / "modules" / n / "modules.json") for n in names}

settings = [
    dict(min_dof=1, max_dof=3, max_links_between_joints=1),
    dict(min_dof=0, max_dof=2),
    dict(min_dof=2, max_dof=3, min_links_between_joints=1, max_links_between_joints=2),
    dict(min_dof=1, max_dof=2, max_links_between_joints=1, max_links_before_first_joint=1),
    dict(min_dof=1, max_dof=2, max_links_between_joints=1, max_links_after_last_joint=2),
    dict(min_dof=3, max_dof=4, max_links_between_joints=1),
    dict(min_dof=6, max_dof=6, min_links_between_joints=1, max_links_between_joints=1),
]
liu = []
for n in names:
    for s in settings:
        liu.append({"db": n, "args": s, "count": len(Science2019(dbs[n], **s))})

rng = random.Random(20)
np.random.seed(20)
def random_pose():
    a = np.array([rng.uniform(-1, 1) for _ in range(3)])
    R = pin.exp3(a * rng.uniform(0, np.pi) / max(np.linalg.norm(a), 1e-12))
    T = np.eye(4)
    T[:3, :3] = R
    T[:3, 3] = [rng.uniform(-1, 1) for _ in range(3)]
    return T

from timor.utilities import module_classification

def random_chain(db, dof):
    """A random serial chain: base, then joints with 0 or 1 links between them, then an
    end-effector, each module attachable to the one before (Timor builds it with
    ModuleAssembly.from_serial_modules; None when it cannot)."""
    bases, links, joints, eefs = module_classification.divide_db_in_types(db)
    pick = lambda mods: rng.choice(sorted(mods, key=lambda m: m.id)).id
    ids = [pick(bases)]
    if rng.random() < 0.5:
        ids.append(pick(links))
    for k in range(dof):
        if k > 0 and rng.random() < 0.7:
            ids.append(pick(links))
        ids.append(pick(joints))
    if rng.random() < 0.5:
        ids.append(pick(links))
    ids.append(pick(eefs))
    try:
        return ModuleAssembly.from_serial_modules(db, ids)
    except Exception:
        return None

assemblies = []
for n in names:
    db = dbs[n]
    picked = []
    while len(picked) < 12:
        a = random_chain(db, rng.randint(1, 6))
        if a is not None:
            picked.append(a)
    if True:
        for a in picked:
            data = a.to_json_data()
            data["basePose"] = [random_pose().tolist()]
            data["moduleConnection"] = sorted(data["moduleConnection"])
            data = json.loads(json.dumps(data))
            a = ModuleAssembly.from_json_data(data, db)
            robot = a.robot
            model = robot.model
            q = []
            for j in range(1, model.njoints):
                lo = model.lowerPositionLimit[model.idx_qs[j]]
                hi = model.upperPositionLimit[model.idx_qs[j]]
                lo, hi = max(lo, -np.pi), min(hi, np.pi)
                q.append(rng.uniform(lo, hi))
            q = np.array(q)
            robot.update_configuration(q)
            pin.framesForwardKinematics(model, robot.data, q)
            internal = list(a.internal_module_ids)
            bodies = []
            joint_names = [model.names[j] for j in range(1, model.njoints)]
            for fid, f in enumerate(model.frames):
                if f.type != pin.FrameType.BODY:
                    continue
                mod, body = f.name.split(".", 1)
                bodies.append({"module": internal.index(mod), "body": body,
                               "transform": robot.data.oMf[fid].homogeneous.tolist()})
            # joints as (module index, joint ID), in Pinocchio's order
            joints = []
            for jn in joint_names:
                mod, jid = jn.split(".", 1)
                joints.append([internal.index(mod), jid])
            assemblies.append({
                "db": n,
                "assembly": data,
                "joints": joints,
                "q": q.tolist(),
                "bodies": bodies,
                "tcp": robot.data.oMf[robot.tcp].homogeneous.tolist(),
                "tcp_frame": model.frames[robot.tcp].name,
            })

doc = {
    "source": "benches/reference/timor_modules.sh (Timor-python " + getattr(timor, "__version__", "1.1.1")
              + ", Pinocchio " + pin.__version__ + "); do not edit",
    "liu": liu,
    "assemblies": assemblies,
}
out.write_text(json.dumps(doc, indent=1) + "\n")
print(f"wrote {out}: {len(liu)} counts, {len(assemblies)} assemblies")
