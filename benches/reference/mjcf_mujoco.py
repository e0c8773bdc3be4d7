"""MuJoCo check of `modrob mjcf` (issue #18 item 3): for each AIM given, load the MJCF
that modrob wrote into MuJoCo, set seeded random joint values (by joint name: `e{k}`,
`e{k}_{n}` for the motions of a C joint, in AIM column order) and compare every body's
pose after mj_kinematics with `modrob fk --json` at the same values.

usage: python mjcf_mujoco.py MODROB OUTDIR AIM... ; exit 1 on any difference > 1e-9."""
import json, random, re, subprocess, sys

import mujoco
import numpy as np

modrob, out, aims = sys.argv[1], sys.argv[2], sys.argv[3:]
worst = 0.0
for aim in aims:
    name = re.sub(r"\W", "_", aim.rsplit("/", 1)[-1])
    xml = f"{out}/{name}.xml"
    subprocess.run([modrob, "mjcf", "--aim", aim, "-o", xml], check=True)
    m = mujoco.MjModel.from_xml_path(xml)
    d = mujoco.MjData(m)
    joints = [m.joint(i).name for i in range(m.njnt)]
    def order(n):
        k = re.fullmatch(r"e(\d+)(?:_(\d+))?", n)
        return (int(k.group(1)), int(k.group(2) or 0))
    by_aim = sorted(joints, key=order)
    rng = random.Random(7)
    for trial in range(20):
        q = [rng.uniform(-3.0, 3.0) for _ in by_aim]
        for j, v in zip(by_aim, q):
            jnt = m.joint(j)
            if jnt.limited:
                lo, hi = jnt.range
                v = min(max(v, lo), hi)
            d.qpos[jnt.qposadr[0]] = v
        q = [float(d.qpos[m.joint(j).qposadr[0]]) for j in by_aim]
        mujoco.mj_kinematics(m, d)
        fk = json.loads(subprocess.run(
            [modrob, "fk", "--aim", aim, "--json", "--angles", ",".join(repr(x) for x in q)],
            check=True, capture_output=True, text=True).stdout)
        for link in fk["links"]:
            t = np.array(link["transform"])
            b = m.body(f"v{link['link']}").id
            err = max(np.abs(d.xpos[b] - t[:3, 3]).max(),
                      np.abs(d.xmat[b].reshape(3, 3) - t[:3, :3]).max())
            worst = max(worst, err)
    print(f"{aim}: {m.njnt} joints, {m.nbody - 1} bodies, 20 postures")
print(f"largest difference from modrob fk: {worst:.3e}")
sys.exit(0 if worst < 1e-9 else 1)
