"""Self-collision verdicts of `modrob collide` against Pinocchio + coal on the URDFs
`modrob urdf` writes (issue #22, item 4).

For each robot: the URDF with its collision geometry (link boxes, joint cylinders,
an assembly's boxes, cylinders, spheres and meshes), `pin.buildGeomFromUrdf`, meshes
replaced by their convex hulls (as modrob takes them), the pair set modrob checks (`modrob collide --list-pairs`), 1,000 postures
drawn by splitmix64 (the same stream `tests/coal_collisions.rs` draws in Rust), and
per posture coal's verdict (`computeCollisions` over those pairs) and least signed
distance (`computeDistances`) beside modrob's. Writes `fixtures/collision/coal-reference.json`,
which the Rust test reads (CI has no Python): per robot and posture coal's verdict,
its colliding pairs and its least distance.

A VRML convex decomposition (IMPROV's `convexDecompose/*.wrl`, which modrob checks
as one hull per piece) is read here too, its pieces added to the link as coal
convexes at the URDF collision origin (Pinocchio does not load VRML).

A mesh's hull is built by `coal.Convex.convexHull` over the mesh's distinct vertices,
not by the BVH's `buildConvexRepresentation`: that one keeps every vertex of the
mesh (14,267 for IMPROV's L9, whose hull has 1,657), and coal's GJK, whose support
walks from vertex to neighbouring vertex, then misses contacts: on the two IMPROV
assemblies it said "no collision" in 159 of 1,000 postures for pairs that do
intersect (each one confirmed by the independent test below), and agreed with modrob
on all 1,000 once it was given the hull.

Where coal and modrob still differ, the posture's record carries an independent
verdict of each differing pair (`independent`): whether the two convex sets meet,
decided by a linear programme (scipy's HiGHS) over their own vertices (boxes'
corners, meshes' distinct vertices, cylinders as 256-gon prisms inscribed in and
circumscribed about them: both must give the same answer, else `null`) or, for a
sphere, by the distance of its centre to the other set (a non-negative least-squares
problem). The Rust test requires modrob's verdict to equal it.

Usage: collide_coal.py ROOT OUT MODROB_BIN (the order of dynamics_pinocchio.py; run by
`cargo xtask fixtures`)
"""

import json
import math
import os
import re
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

import coal
import numpy as np
import pinocchio as pin
from scipy.optimize import linprog, nnls

POSTURES = 1000
SEED = 22
MASK = (1 << 64) - 1

# (name, modrob robot arguments, kind)
ROBOTS = [
    ("arm-3r (5.22)", ["--aim", "fixtures/aims/example-5.10.aim"], "aim"),
    ("arm-6r", ["--aim", "fixtures/aims/arm-6r.aim"], "aim"),
    ("hexapod-18", ["--aim", "fixtures/aims/hexapod-18.aim"], "aim"),
    ("improv-6dof", ["--catalog", "fixtures/modules/IMPROV/modules.json",
                     "--assembly", "fixtures/modules/assemblies/improv-6dof.json"], "assembly"),
    ("improv-upright", ["--catalog", "fixtures/modules/IMPROV/modules.json",
                        "--assembly", "fixtures/modules/assemblies/improv-upright.json"], "assembly"),
    ("primitives-3dof", ["--catalog", "fixtures/modules/geometric_primitive_modules/modules.json",
                         "--assembly", "fixtures/modules/assemblies/primitives-3dof.json"], "assembly"),
]


def splitmix(state):
    """splitmix64: (next state, 64-bit output)."""
    state = (state + 0x9E3779B97F4A7C15) & MASK
    z = state
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & MASK
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & MASK
    return state, z ^ (z >> 31)


def postures(seed, ranges, n):
    """n postures, joint k uniform in ranges[k]: lo + (hi − lo)·(z >> 11)·2⁻⁵³."""
    state, out = seed, []
    for _ in range(n):
        q = []
        for lo, hi in ranges:
            state, z = splitmix(state)
            q.append(lo + (hi - lo) * ((z >> 11) * 2.0 ** -53))
        out.append(q)
    return out


def mesh_hull(bvh):
    """The convex hull of a coal BVH mesh's distinct vertices, as a coal convex."""
    points = coal.StdVec_Vec3s()
    for p in np.unique(np.array([np.array(v) for v in bvh.vertices()]), axis=0):
        points.append(p)
    return coal.Convex.convexHull(points, False, None)


def vrml_pieces(path):
    """The convex pieces of a VRML 2.0 convex decomposition: the points of each
    `point [ ... ]` list (boundingmesh's flat output; no transforms)."""
    text = open(path).read()
    assert text.startswith("#VRML V2.0"), path
    assert not re.search(r"\b(Transform|DEF|USE|Inline|PROTO)\b", text), path
    return [np.array([float(x) for x in re.split(r"[\s,]+", body.strip()) if x]).reshape(-1, 3)
            for body in re.findall(r"\bpoint\s*\[([^\]]*)\]", text)]


RING = 256


def vertex_sets(shape):
    """A shape in its own frame for the independent test: ("sphere", radius) or
    ("points", inscribed vertices, circumscribed vertices)."""
    if isinstance(shape, coal.Sphere):
        return ("sphere", shape.radius)
    if isinstance(shape, coal.Box):
        h = np.array(shape.halfSide)
        corners = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)]) * h
        return ("points", corners, corners)
    if isinstance(shape, coal.Cylinder):
        t = np.linspace(0.0, 2.0 * math.pi, RING, endpoint=False)
        def prism(r):
            ring = np.stack([r * np.cos(t), r * np.sin(t)], 1)
            return np.vstack([np.c_[ring, np.full(RING, -shape.halfLength)],
                              np.c_[ring, np.full(RING, shape.halfLength)]])
        return ("points", prism(shape.radius), prism(shape.radius / math.cos(math.pi / RING)))
    points = np.array([np.array(p) for p in shape.points()])
    return ("points", points, points)


def sets_meet(a, b):
    """Whether two placed sets meet: (kind, data) with kind "sphere" (centre, radius)
    or "points" (world vertices)."""
    if a[0] == "sphere" and b[0] == "sphere":
        return bool(np.linalg.norm(a[1][0] - b[1][0]) < a[1][1] + b[1][1])
    if a[0] == "sphere":
        a, b = b, a
    if b[0] == "sphere":
        # distance of the centre to the hull: min |V^T l - c|, l in the simplex
        V, (c, r) = a[1], b[1]
        heavy = 1e4
        l, _ = nnls(np.vstack([V.T, heavy * np.ones(len(V))]), np.r_[c, heavy], maxiter=20000)
        return bool(np.linalg.norm(V.T @ l - c) < r)
    A, B = a[1], b[1]
    na, nb = len(A), len(B)
    eq = np.zeros((5, na + nb))
    eq[:3, :na], eq[:3, na:], eq[3, :na], eq[4, na:] = A.T, -B.T, 1.0, 1.0
    return linprog(np.zeros(na + nb), A_eq=eq, b_eq=[0, 0, 0, 1, 1], bounds=(0, None), method="highs").status == 0


def meet(shapes_a, shapes_b, places_a, places_b):
    """Independent verdict: do two bodies (lists of shapes and world placements)
    meet? None when the inscribed and circumscribed cylinders disagree."""
    def placed(shape, M, outer):
        if shape[0] == "sphere":
            return ("sphere", (M.translation.copy(), shape[1]))
        pts = shape[2] if outer else shape[1]
        return ("points", pts @ M.rotation.T + M.translation)
    verdicts = {any(sets_meet(placed(sa, Ma, outer), placed(sb, Mb, outer))
                    for sa, Ma in zip(shapes_a, places_a) for sb, Mb in zip(shapes_b, places_b))
                for outer in (False, True)}
    return verdicts.pop() if len(verdicts) == 1 else None


def run(modrob, root, args):
    return subprocess.run([modrob, *args], cwd=root, check=True, capture_output=True, text=True).stdout


def main():
    root, out_path, modrob = sys.argv[1], sys.argv[2], sys.argv[3]
    robots = []
    with tempfile.TemporaryDirectory() as tmp:
        for name, args, kind in ROBOTS:
            urdf_path = os.path.join(tmp, "robot.urdf")
            run(modrob, root, ["urdf", *args, "-o", urdf_path])
            text = open(urdf_path).read()
            decompositions = []
            if kind == "assembly":
                db_dir = os.path.dirname(os.path.join(root, args[args.index("--catalog") + 1]))
                text = re.sub(r'filename="(?!/)([^"]+)"',
                              lambda m: 'filename="%s"' % os.path.join(db_dir, m.group(1)), text)
                # as modrob checks them (collision::checked_geometry): VRML convex
                # decompositions (IMPROV's .wrl) are taken out of the URDF, which
                # Pinocchio cannot load, and added below as one coal convex per piece;
                # a link whose collision meshes are in any other format than STL is
                # checked with its visual geometry
                tree = ET.fromstring(text)
                for link in tree.findall("link"):
                    cs = link.findall("collision")
                    meshes = [m.get("filename", "") for c in cs for m in c.iter("mesh")]
                    if meshes and all(f.lower().endswith(".wrl") for f in meshes):
                        for c in cs:
                            m = c.find("geometry/mesh")
                            o = c.find("origin")
                            xyz = [float(x) for x in (o.get("xyz", "0 0 0") if o is not None else "0 0 0").split()]
                            rpy = [float(x) for x in (o.get("rpy", "0 0 0") if o is not None else "0 0 0").split()]
                            scale = [float(x) for x in (m.get("scale") or "1 1 1").split()]
                            decompositions.append((link.get("name"), xyz, rpy, scale, m.get("filename")))
                            link.remove(c)
                    elif any(not f.lower().endswith(".stl") for f in meshes) and link.findall("visual"):
                        for c in cs:
                            link.remove(c)
                        for v in link.findall("visual"):
                            c = ET.SubElement(link, "collision")
                            for child in v:
                                if child.tag != "material":
                                    c.append(child)
                text = ET.tostring(tree, encoding="unicode")
                open(urdf_path, "w").write(text)
            model = pin.buildModelFromUrdf(urdf_path)
            geom = pin.buildGeomFromUrdf(model, urdf_path, pin.COLLISION)
            for g in geom.geometryObjects:
                if hasattr(g.geometry, "buildConvexRepresentation"):
                    g.geometry = mesh_hull(g.geometry)
            for link, xyz, rpy, scale, filename in decompositions:
                fid = model.getFrameId(link)
                frame = model.frames[fid]
                origin = pin.SE3(pin.rpy.rpyToMatrix(*rpy), np.array(xyz))
                for k, piece in enumerate(vrml_pieces(filename)):
                    points = coal.StdVec_Vec3s()
                    for p in piece * np.array(scale):
                        points.append(p)
                    geom.addGeometryObject(pin.GeometryObject(
                        f"{link}_piece{k}", frame.parentJoint, fid, frame.placement * origin,
                        coal.Convex.convexHull(points, False, None)))
            shapes = [vertex_sets(g.geometry) for g in geom.geometryObjects]
            listed = json.loads(run(modrob, root, ["collide", *args, "--list-pairs", "--json"]))
            bodies, ranges, joint_names = listed["bodies"], listed["ranges"], listed["joints"]
            # body → geometry objects: by the URDF collision name (AIM: v_i, e_k) or
            # the link the geometry hangs on (assembly bodies are URDF links)
            by_body = {b: [] for b in bodies}
            collision_names = {
                link.get("name"): [c.get("name") for c in link.findall("collision")]
                for link in ET.fromstring(text).findall("link")
            }
            seen = {}
            for k, g in enumerate(geom.geometryObjects):
                frame = model.frames[g.parentFrame].name
                index = seen.get(frame, 0)
                seen[frame] = index + 1
                body = collision_names[frame][index] if kind == "aim" else frame
                if body in by_body:
                    by_body[body].append(k)
            missing = [b for b in bodies if not by_body[b] and kind == "aim"]
            assert not missing, f"{name}: no coal geometry for {missing}"
            pairs = listed["pairs"]
            geom.removeAllCollisionPairs()
            pair_of = []
            for a, b in pairs:
                for ga in by_body[a]:
                    for gb in by_body[b]:
                        geom.addCollisionPair(pin.CollisionPair(ga, gb))
                        pair_of.append((a, b))
            gdata = pin.GeometryData(geom)
            for req in gdata.collisionRequests:
                req.security_margin = 0.0
            data = model.createData()
            qs = postures(SEED, ranges, POSTURES)
            # modrob's answers, through one process
            posture_file = os.path.join(tmp, "postures.txt")
            with open(posture_file, "w") as f:
                for q in qs:
                    f.write(",".join(repr(x) for x in q) + "\n")
            ours = json.loads(run(modrob, root, ["collide", *args, "--postures", posture_file, "--json"]))["postures"]
            rows, agree, disagreements, max_diff = [], 0, [], 0.0
            for i, q in enumerate(qs):
                qp = pin.neutral(model)
                for v, jn in enumerate(joint_names):
                    jid = model.getJointId(jn)
                    j = model.joints[jid]
                    if j.nq == 2:
                        qp[j.idx_q], qp[j.idx_q + 1] = math.cos(q[v]), math.sin(q[v])
                    else:
                        qp[j.idx_q] = q[v]
                pin.computeCollisions(model, data, geom, gdata, qp, False)
                pin.computeDistances(model, data, geom, gdata, qp)
                hits = sorted({pair_of[k] for k, r in enumerate(gdata.collisionResults) if r.isCollision()})
                dmin = min((r.min_distance for r in gdata.distanceResults), default=float("inf"))
                mine = ours[i]
                my_hits = sorted(tuple(p) for p in mine["pairs"])
                same = (len(hits) > 0) == mine["self_collision"] and hits == my_hits
                if same:
                    agree += 1
                else:
                    # coal's own signed distance of each pair the two verdicts differ on
                    pair_d = {}
                    for k, r in enumerate(gdata.distanceResults):
                        p = pair_of[k]
                        pair_d[p] = min(pair_d.get(p, float("inf")), r.min_distance)
                    differ = sorted(set(hits) ^ set(my_hits))
                    pin.updateGeometryPlacements(model, data, geom, gdata)
                    independent = [[a, b, meet([shapes[k] for k in by_body[a]], [shapes[k] for k in by_body[b]],
                                               [gdata.oMg[k] for k in by_body[a]], [gdata.oMg[k] for k in by_body[b]])]
                                   for a, b in differ]
                    disagreements.append({"posture": i, "coal_pairs": hits, "modrob_pairs": my_hits,
                                          "coal_min_distance": dmin, "modrob_min_distance": mine["min_distance"],
                                          "coal_distance_of_differing_pairs": [[a, b, pair_d[(a, b)]] for a, b in differ],
                                          "independent": independent})
                if dmin > 1e-6 and mine["min_distance"] is not None:
                    max_diff = max(max_diff, abs(dmin - mine["min_distance"]))
                rows.append({"collision": len(hits) > 0, "pairs": [list(p) for p in hits], "min_distance": dmin})
            print(f"{name}: {len(pairs)} pairs, {POSTURES} postures, {sum(r['collision'] for r in rows)} "
                  f"colliding (coal), verdicts agree on {agree}, max |Δ min distance| {max_diff:.2e} "
                  f"(postures apart)")
            robots.append({"name": name, "args": args, "pairs": len(pairs), "seed": SEED, "ranges": ranges,
                           "agree": agree, "max_min_distance_difference": max_diff,
                           "disagreements": disagreements, "postures": rows})
    doc = {
        "about": "Self-collision verdicts of Pinocchio %s + coal on `modrob urdf` output, per posture; "
                 "written by benches/reference/collide_coal.sh, checked by "
                 "crates/modrob-kinematics/tests/coal_collisions.rs" % pin.__version__,
        "postures_per_robot": POSTURES,
        "robots": robots,
    }
    os.makedirs(os.path.dirname(out_path), exist_ok=True)
    with open(out_path, "w") as f:
        json.dump(doc, f, indent=None, separators=(",", ":"))
        f.write("\n")


if __name__ == "__main__":
    main()
