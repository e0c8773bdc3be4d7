"""Pinocchio's inverse dynamics of robots that modrob exports, for the fixture
`fixtures/dynamics/pinocchio-reference.json` (read by
crates/modrob-kinematics/tests/pinocchio_dynamics.rs).

Robots, all drawn with one seeded generator (SEED), so the file is the same on every
run with the same Pinocchio:
  - AIM trees: configurations listed by `modrob enumerate --list --json` of two
    inventories over the thesis catalog (every tree shape, several branching), a
    seeded sample of them preferring trees with several end links, plus the 6-DOF arm
    of the kinematics benches (fixtures/aims/arm-6r.aim); each over a catalog with
    random masses, centres of mass and inertias for L, B and FB, written as TOML;
  - CoBRA assemblies: the random assemblies of fixtures/modules/timor-reference.json
    (IMPROV and the geometric primitive modules) with their databases' own masses.
Each robot is exported by `modrob urdf`, loaded by `pinocchio.buildModelFromUrdf`,
and at seeded random q, q̇, q̈ and gravity gives `rnea`, `crba` (upper triangle,
symmetrised) and `computeGeneralizedGravity`. Pinocchio orders joints depth first in
the URDF tree; values are mapped by joint name into modrob's order (AIM columns, a C
joint's two motions `e{k}_0`, `e{k}_1`; an assembly's moduleOrder, then each module's
joints in file order).

usage: python dynamics_pinocchio.py ROOT OUT.json MODROB_BINARY
Run by `cargo xtask fixtures` where benches/reference/.venv has Pinocchio (made by
benches/reference/venv.sh); never by CI.
"""
import json, os, random, subprocess, sys, tempfile

import numpy as np
import pinocchio as pin

SEED = 20261217
root, out, modrob = sys.argv[1], sys.argv[2], sys.argv[3]
rng = random.Random(SEED)


def run(*args):
    return subprocess.run([modrob, *args], check=True, capture_output=True, text=True).stdout


def num(x):
    return repr(float(x))


def vec(v):
    return "[" + ", ".join(num(x) for x in v) + "]"


def random_inertia():
    """Mass, centre of mass and a physical inertia tensor (R diag(a, b, c) Rᵀ with the
    triangle inequality) about the centre of mass."""
    mass = rng.uniform(0.2, 5.0)
    com = [rng.uniform(-0.5, 0.5) for _ in range(3)]
    a, b = rng.uniform(0.05, 1.0), rng.uniform(0.05, 1.0)
    c = rng.uniform(abs(a - b) + 0.01, a + b)
    axis = np.array([rng.gauss(0, 1) for _ in range(3)])
    r = pin.exp3(axis / np.linalg.norm(axis) * rng.uniform(0, np.pi))
    tensor = r @ np.diag([a, b, c]) @ r.T
    tensor = (tensor + tensor.T) / 2
    return mass, com, tensor.tolist()


def catalog_with_masses(path):
    """The thesis catalog with random masses for its link types; returns them."""
    text = open(os.path.join(root, "fixtures/catalogs/thesis.toml")).read()
    masses = {}
    for link in ["L", "B", "FB"]:
        mass, com, tensor = random_inertia()
        masses[link] = {"mass": mass, "com": com, "inertia": tensor}
        key = f'name = "{link}"\n'
        at = text.index(key) + len(key)
        fields = f"mass = {num(mass)}\ncom = {vec(com)}\ninertia = [{', '.join(vec(r) for r in tensor)}]\n"
        text = text[:at] + fields + text[at:]
    open(path, "w").write(text)
    return masses


def sample(n):
    return [rng.uniform(-np.pi, np.pi) for _ in range(n)], [rng.uniform(-2, 2) for _ in range(n)], [
        rng.uniform(-3, 3) for _ in range(n)
    ]


def evaluate(urdf, names, samples):
    """Pinocchio's rnea, crba and gravity at each sample, in the order of `names`."""
    model = pin.buildModelFromUrdf(urdf)
    data = model.createData()
    assert model.nv == len(names), (model.nv, names)
    # each named joint's velocity index, and its configuration slot: an angle, a
    # translation, or (cos, sin) for a continuous joint (nq = 2)
    joint = {model.names[j]: model.joints[j] for j in range(1, model.njoints)}
    perm = [joint[n].idx_v for n in names]
    results = []
    for q, qd, qdd, g in samples:
        def to_pin(x):
            y = np.zeros(model.nv)
            y[perm] = x
            return y

        pq = np.zeros(model.nq)
        for n, x in zip(names, q):
            j = joint[n]
            if j.nq == 2:
                pq[j.idx_q], pq[j.idx_q + 1] = np.cos(x), np.sin(x)
            else:
                pq[j.idx_q] = x
        model.gravity.linear = np.array(g)
        pqd, pqdd = to_pin(qd), to_pin(qdd)
        tau = pin.rnea(model, data, pq, pqd, pqdd)[perm]
        grav = pin.computeGeneralizedGravity(model, data, pq)[perm]
        m = pin.crba(model, data, pq)
        m = np.triu(m) + np.triu(m, 1).T
        m = m[np.ix_(perm, perm)]
        results.append(
            {
                "q": q,
                "qd": qd,
                "qdd": qdd,
                "gravity_vector": g,
                "tau": tau.tolist(),
                "gravity": grav.tolist(),
                "mass_matrix": m.tolist(),
            }
        )
    return results


def random_gravity():
    return [rng.uniform(-3, 3), rng.uniform(-3, 3), -9.81 + rng.uniform(-1, 1)]


cases = []
with tempfile.TemporaryDirectory() as tmp:
    # AIM trees
    trees = []
    for links, joints in [("B,L,L", "R,C,P"), ("B,L,L,L", "R,R,P,R")]:
        listed = run("enumerate", "--links", links, "--joints", joints, "--base", "FB", "--list", "--json")
        configs = [json.loads(l) for l in listed.splitlines() if l.strip()]
        branched = [c for c in configs if sum(1 for row in c["matrix"][1:] if sum(1 for e in row if e) == 1) >= 2]
        trees += rng.sample(branched, 5) + rng.sample(configs, 2)
    arm = open(os.path.join(root, "fixtures/aims/arm-6r.aim")).read()
    aims = []
    for c in trees:
        rows = [" ".join(str(e) for e in row) + " " + link for row, link in zip(c["matrix"], c["links"])]
        aims.append(("\n".join(rows) + "\n" + " ".join(c["joints"]) + " 0\n", c["joints"]))
    aims.append((arm, arm.strip().splitlines()[-1].split()[:-1]))
    for k, (aim, joint_types) in enumerate(aims):
        aim_path, cat_path, urdf = (os.path.join(tmp, f"t{k}.{e}") for e in ["aim", "toml", "urdf"])
        open(aim_path, "w").write(aim)
        masses = catalog_with_masses(cat_path)
        run("urdf", "--aim", aim_path, "--catalog", cat_path, "-o", urdf)
        names = []
        for j, t in enumerate(joint_types):
            names += [f"e{j + 1}_0", f"e{j + 1}_1"] if t == "C" else [f"e{j + 1}"]
        samples = [(*sample(len(names)), random_gravity()) for _ in range(2)]
        cases.append({"aim": aim, "masses": masses, "joints": names, "samples": evaluate(urdf, names, samples)})
    # CoBRA assemblies
    reference = json.load(open(os.path.join(root, "fixtures/modules/timor-reference.json")))
    dbs = {}
    for k, a in enumerate(reference["assemblies"]):
        name = a["db"]
        if name not in dbs:
            dbs[name] = {m["header"]["ID"]: m for m in json.load(open(os.path.join(root, f"fixtures/modules/{name}/modules.json")))["modules"]}
        assembly = a["assembly"]
        names = []
        for i, mid in enumerate(assembly["moduleOrder"]):
            for j in dbs[name][mid].get("joints", []):
                names.append(f"m{i}.{mid}.{j['ID']}")
        if not names:
            continue
        a_path, urdf = os.path.join(tmp, f"a{k}.json"), os.path.join(tmp, f"a{k}.urdf")
        json.dump(assembly, open(a_path, "w"))
        db_path = os.path.join(root, f"fixtures/modules/{name}/modules.json")
        run("urdf", "--catalog", db_path, "--assembly", a_path, "-o", urdf)
        samples = [(*sample(len(names)), random_gravity()) for _ in range(2)]
        cases.append({"db": name, "assembly": assembly, "joints": names, "samples": evaluate(urdf, names, samples)})

doc = {
    "source": f"benches/reference/dynamics_pinocchio.py (seed {SEED}), Pinocchio {pin.__version__}: rnea, crba (symmetrised), computeGeneralizedGravity of the URDFs `modrob urdf` writes",
    "cases": cases,
}
os.makedirs(os.path.dirname(out), exist_ok=True)
with open(out, "w") as f:
    json.dump(doc, f, indent=1)
    f.write("\n")
print(f"{out}: {len(cases)} robots, {sum(len(c['samples']) for c in cases)} samples (Pinocchio {pin.__version__})")
