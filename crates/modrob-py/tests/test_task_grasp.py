"""Task optimisation (thesis Ch. 6) and force closure (Ch. 7; Zheng & Qian 2005):
the Python results equal `modrob optimize|grasp ... --json`."""

import json

import numpy as np
import pytest

import modrob
from conftest import FIXTURES

STABLE = ["best", "evaluations", "search", "criterion", "space", "final_best", "history",
          "front", "escalation", "workspace_check", "base_port", "undecided_evaluations"]


def test_optimize_example_6_6_equals_cli(cli):
    want = cli("optimize", "--json")
    got = modrob.optimize()
    d = got.to_dict()
    assert {k: d[k] for k in STABLE} == {k: want[k] for k in STABLE}
    assert got.fitness == want["best"]["fitness"] > 0
    assert str(got.best) == want["best"]["aim"].strip()
    assert got.space == want["space"] and got.search == "exhaustive"


def test_optimize_file_and_dict_agree(cli):
    task = FIXTURES / "tasks" / "example-6.6.toml"
    want = cli("optimize", "--task", task, "--search", "ga", "--seed", 7, "--json")
    got = modrob.optimize(task, search="ga", seed=7)
    d = got.to_dict()
    assert {k: d[k] for k in STABLE} == {k: want[k] for k in STABLE}
    import tomllib
    spec = tomllib.loads(task.read_text())
    from_dict = modrob.optimize(spec, search="ga", seed=7).to_dict()
    assert {k: from_dict[k] for k in STABLE} == {k: d[k] for k in STABLE}


def test_optimize_errors():
    with pytest.raises(modrob.TaskError, match="unknown"):
        modrob.optimize({"task": {"criterion": "speed"}})
    with pytest.raises(modrob.TaskError):
        modrob.optimize(search="annealing-by-hand")


GRASPS = sorted(p.name for p in (FIXTURES / "grasps").glob("zq-*.json"))


@pytest.mark.parametrize("name", GRASPS)
@pytest.mark.parametrize("exact", [False, True])
def test_fc3d_file_equals_cli(cli, name, exact):
    f = FIXTURES / "grasps" / name
    args = ["grasp", "fc3d", "--input", f, "--json"] + (["--exact"] if exact else [])
    assert modrob.force_closure_3d_file(f, exact=exact) == cli(*args)


def test_fc3d_arrays_equal_file(tmp_path):
    # a grasp given by positions and normals, and the same grasp as a file
    p = np.array([[1.0, 0, 0], [-1.0, 0, 0], [0, 1.0, 0], [0, -1.0, 0]])
    n = -p
    r = modrob.force_closure_3d(p, n, 0.5, sides=6)
    frames = []
    for pi, ni in zip(p, n):
        helper = np.array([1.0, 0, 0]) if abs(ni[0]) < 0.9 else np.array([0, 1.0, 0])
        t1 = np.cross(ni, helper)
        t1 /= np.linalg.norm(t1)
        t2 = np.cross(ni, t1)
        frames.append({"position": pi.tolist(), "frame": np.column_stack([ni, t1, t2]).tolist()})
    f = tmp_path / "g.json"
    f.write_text(json.dumps({"mu": 0.5, "sides": 6, "contacts": frames}))
    assert r == modrob.force_closure_3d_file(f)
    assert r["force_closure"] is True
    # two antipodal contacts cannot resist torques about their axis
    assert modrob.force_closure_3d(p[:2], n[:2], 0.5)["force_closure"] is False


def test_fc3d_errors():
    with pytest.raises(modrob.GraspError, match="unit vector"):
        modrob.force_closure_3d([[1, 0, 0]], [[2, 0, 0]], 0.5)
    with pytest.raises(modrob.GraspError, match="2 contacts but 1 normals"):
        modrob.force_closure_3d([[1, 0, 0], [0, 1, 0]], [[1, 0, 0]], 0.5)
    with pytest.raises(modrob.GraspError):
        modrob.force_closure_3d([[1, 0, 0]], [[-1, 0, 0]], -1.0)


@pytest.mark.parametrize("obj,contacts,mu", [
    ("ellipse:2,1", [0.0, 3.14159], 0.3),
    ("ellipse:2,1", [0.0, 2.0, 4.0], 0.2),
    ("disk:1", [0.0, 1.0], 0.1),
    ("ellipse:3,1", [0.3, 1.9, 3.6, 5.0], 0.25),
])
def test_planar_equals_cli(cli, obj, contacts, mu):
    want = cli("grasp", "planar", "--object", obj, "--contacts", ",".join(map(str, contacts)),
               "--mu", mu, "--json")
    assert modrob.force_closure_planar(obj, contacts, mu) == want


def test_two_finger():
    assert modrob.two_finger("ellipse:2,1", 0.0, np.pi, 0.3) in ("squeezing", "expanding")
    assert modrob.two_finger("ellipse:2,1", 0.0, 0.5, 0.1) == "not_force_closure"
