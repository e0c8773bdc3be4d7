"""Loads the URDF that `modrob urdf --catalog modules.json --assembly a.json` wrote into
Pinocchio and compares every body frame's pose with `modrob fk --json` at the same
joint values (0.3,-0.4,0.5,0.2,-0.6,0.1). Run by benches/reference/timor_modules.sh
after the reference fixture; never by CI.

usage: python pinocchio_urdf_check.py robot.urdf fk.json
"""
import json, sys, numpy as np, pinocchio as pin
urdf, fkf = sys.argv[1], sys.argv[2]
model = pin.buildModelFromUrdf(urdf)
data = model.createData()
q = np.array([0.3,-0.4,0.5,0.2,-0.6,0.1])
assert model.nq == 6, model.nq
pin.framesForwardKinematics(model, data, q)
fk = json.load(open(fkf))
worst = 0
names = {}
for fid, f in enumerate(model.frames):
    if f.type == pin.FrameType.BODY and f.name.startswith("m"):
        m, mod, body = f.name.split(".", 2)
        names[(int(m[1:]), body)] = fid
n = 0
for b in fk["bodies"]:
    fid = names[(b["module"], b["body"])]
    worst = max(worst, np.abs(data.oMf[fid].homogeneous - np.array(b["transform"])).max()); n += 1
print(f"Pinocchio {pin.__version__}: {n} bodies, largest difference {worst:.2e}")
