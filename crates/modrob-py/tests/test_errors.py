"""The exception hierarchy and its messages: the same words the CLI prints."""

import pytest

import modrob
from conftest import FIXTURES


def test_hierarchy():
    for e in (modrob.GroupsError, modrob.AimError, modrob.KinematicsError,
              modrob.TaskError, modrob.GraspError):
        assert issubclass(e, modrob.ModrobError)
    assert issubclass(modrob.ModrobError, Exception)


@pytest.mark.parametrize("kw", [
    dict(topology="loop"),
    dict(rules=["nope"]),
    dict(joints=["R"]),
    dict(links=["L", "Q", "L"]),
    dict(base="L"),
])
def test_enumerate_errors_equal_cli(cli, kw):
    args = dict(links=["L", "L", "L"], joints=["R", "R", "R"], base="FB", topology="serial",
                rules=["different-ends"])
    args.update(kw)
    a = ["enumerate", "--links", ",".join(args["links"]), "--joints", ",".join(args["joints"]),
         "--base", args["base"], "--topology", args["topology"], "--rule",
         ",".join(args["rules"]), "--count"]
    msg = cli(*a, fail=True)
    with pytest.raises(modrob.AimError) as e:
        modrob.count(**args)
    assert str(e.value) == msg
    with pytest.raises(modrob.AimError) as e:
        modrob.enumerate(**args)
    assert str(e.value) == msg


def test_aim_parse_error_equals_cli(cli, tmp_path):
    f = tmp_path / "bad.aim"
    f.write_text("1 0 L\n2 x L\nR 0\n")
    msg = cli("fk", "--aim", f, fail=True)
    with pytest.raises(modrob.AimError) as e:
        modrob.Aim.from_file(f)
    assert str(e.value) == msg


def test_catalog_errors(cli, tmp_path):
    f = tmp_path / "bad.toml"
    f.write_text("[[link]]\nname = \"X\"\nports = 3\n")
    msg = cli("group", "--catalog", f, "--link", "X", fail=True)
    with pytest.raises(modrob.AimError) as e:
        modrob.Catalog.from_file(f)
    assert str(e.value) == msg
    with pytest.raises(modrob.AimError, match="unknown link type `Q`"):
        modrob.Catalog.thesis().link("Q")
    db = modrob.Catalog.from_file(FIXTURES / "modules" / "IMPROV" / "modules.json")
    with pytest.raises(modrob.AimError, match="module database"):
        modrob.count(links=["L", "L"], joints=["R"], catalog=db)


def test_kinematics_errors(cli):
    arm = FIXTURES / "aims" / "arm-6r.aim"
    msg = cli("fk", "--aim", arm, "--angles", "0,0", fail=True)
    m = modrob.Model(modrob.Aim.from_file(arm))
    with pytest.raises(modrob.KinematicsError) as e:
        m.fk([0.0, 0.0])
    assert str(e.value) == msg
    with pytest.raises(modrob.KinematicsError, match="unknown Jacobian kind"):
        m.jacobian([0.0] * 6, kind="hybrid")
    with pytest.raises(modrob.KinematicsError, match="numbered from 1"):
        m.fk([0.0] * 6, link=0)
    with pytest.raises(modrob.KinematicsError, match="not a rotation"):
        m.ik([[2, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])
