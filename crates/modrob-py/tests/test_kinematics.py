"""Models, forward kinematics, Jacobians, IK and URDF (thesis Ch. 5), and assemblies
of real modules: the Python results equal `modrob fk|jacobian|ik|urdf --json`, and
the batch form equals the single calls."""

import numpy as np
import pytest

import modrob
from conftest import FIXTURES

ARM = FIXTURES / "aims" / "arm-6r.aim"
EX510 = FIXTURES / "aims" / "example-5.10.aim"
POSTURES = {ARM: [0.1, -0.4, 0.7, 0.2, -1.1, 0.5], EX510: [0.0, -np.pi / 6, 0.0]}


def csv(q):
    return ",".join(repr(float(x)) for x in q)


@pytest.mark.parametrize("aim", [ARM, EX510])
def test_fk_equals_cli(cli, aim):
    q = POSTURES[aim]
    want = cli("fk", "--aim", aim, "--angles", csv(q), "--json")
    m = modrob.Model(modrob.Aim.from_file(aim))
    got = m.fk(np.array(q))
    assert got.shape == (m.link_count, 4, 4)
    for link in want["links"]:
        np.testing.assert_array_equal(got[link["link"] - 1], np.array(link["transform"]))
        # one link alone is computed along its path: the whole tree's to rounding
        np.testing.assert_allclose(m.fk(q, link=link["link"]), got[link["link"] - 1],
                                   rtol=0, atol=1e-12)


@pytest.mark.parametrize("aim", [ARM, EX510])
def test_jacobians_equal_cli(cli, aim):
    q = POSTURES[aim]
    want = cli("jacobian", "--aim", aim, "--angles", csv(q), "--json")
    m = modrob.Model(aim.read_text())
    np.testing.assert_array_equal(m.jacobian(q), np.array(want["spatial"]))
    np.testing.assert_array_equal(m.jacobian(q, kind="end"), np.array(want["end_link"]))
    assert m.jacobian(q, kind="body").shape == (6, m.dof)
    assert m.jacobian(q, kind="end6").shape == (6, m.dof)
    np.testing.assert_array_equal(m.jacobian(q, kind="end6")[:3], m.jacobian(q, kind="end"))


def test_ik_equals_cli(cli):
    m = modrob.Model(modrob.Aim.from_file(ARM))
    target = m.fk(POSTURES[ARM], link=m.end_links[-1])[:3, 3]
    want = cli("ik", "--aim", ARM, "--target", csv(target), "--seed", 3, "--json")
    r = m.ik(target, seed=3)
    assert r.converged and want["converged"]
    np.testing.assert_array_equal(r.angles, np.array(want["angles"]))
    assert (r.residual, r.iterations) == (want["residual"], want["iterations"])
    np.testing.assert_allclose(m.fk(r.angles, link=m.end_links[-1])[:3, 3], target, atol=1e-6)


def test_ik_full_pose():
    m = modrob.Model(modrob.Aim.from_file(ARM))
    pose = m.fk(POSTURES[ARM], link=7)
    r = m.ik(pose, q0=np.array(POSTURES[ARM]) + 0.05)
    assert r.converged
    np.testing.assert_allclose(m.fk(r.angles, link=7), pose, atol=1e-6)


def test_urdf_equals_cli(cli):
    import subprocess
    from conftest import _cli_path
    want = subprocess.run([str(_cli_path()), "urdf", "--aim", str(ARM)], capture_output=True,
                          text=True, check=True).stdout.strip()
    assert modrob.Model(modrob.Aim.from_file(ARM)).to_urdf("arm-6r").strip() == want


def test_fk_many_equals_fk():
    m = modrob.Model(modrob.Aim.from_file(ARM))
    rng = np.random.default_rng(0)
    q = rng.uniform(-np.pi, np.pi, size=(1001, m.dof))
    many = m.fk_many(q)
    assert many.shape == (1001, m.link_count, 4, 4)
    for i in (0, 1, 500, 1000):
        np.testing.assert_array_equal(many[i], m.fk(q[i]))
    ends = m.fk_many(q, link=7)
    assert ends.shape == (1001, 4, 4)
    np.testing.assert_allclose(ends, many[:, 6], rtol=0, atol=1e-12)
    for i in (0, 999):
        np.testing.assert_array_equal(ends[i], m.fk(q[i], link=7))
    # a non-contiguous and an integer array are read as well
    np.testing.assert_array_equal(m.fk_many(q[::2]), many[::2])
    np.testing.assert_array_equal(m.fk_many(np.asfortranarray(q)), many)
    np.testing.assert_array_equal(m.fk_many(np.zeros((2, m.dof), dtype=int)),
                                  m.fk_many(np.zeros((2, m.dof))))
    assert m.fk_many(np.zeros((0, m.dof))).shape == (0, m.link_count, 4, 4)


def test_fk_many_errors():
    m = modrob.Model(modrob.Aim.from_file(ARM))
    with pytest.raises(modrob.KinematicsError, match="5 columns, the robot 6"):
        m.fk_many(np.zeros((3, 5)))
    q = np.zeros((4, 6))
    q[2, 3] = np.nan
    with pytest.raises(modrob.KinematicsError, match="row 2"):
        m.fk_many(q)


def test_fk_many_out_writes_the_buffer():
    m = modrob.Model(modrob.Aim.from_file(ARM))
    rng = np.random.default_rng(3)
    q = rng.uniform(-np.pi, np.pi, size=(37, m.dof))
    buf = np.full((37, m.link_count, 4, 4), np.nan)
    got = m.fk_many(q, out=buf)
    assert got is buf
    np.testing.assert_array_equal(buf, m.fk_many(q))
    for i in (0, 36):
        np.testing.assert_array_equal(buf[i], m.fk(q[i]))
    # reused: every number overwritten, from another Q
    q2 = rng.uniform(-np.pi, np.pi, size=(37, m.dof))
    m.fk_many(q2, out=buf)
    np.testing.assert_array_equal(buf, m.fk_many(q2))
    one = np.full((37, 4, 4), np.nan)
    assert m.fk_many(q, link=7, out=one) is one
    np.testing.assert_array_equal(one, m.fk_many(q, link=7))
    np.testing.assert_array_equal(one[5], m.fk(q[5], link=7))
    # a C-contiguous view (rows of a larger array) is a buffer too
    big = np.zeros((50, 4, 4))
    m.fk_many(q, link=7, out=big[10:47])
    np.testing.assert_array_equal(big[10:47], one)
    assert not big[:10].any() and not big[47:].any()
    assert m.fk_many(q[:0], out=np.empty((0, m.link_count, 4, 4))).shape == (0, m.link_count, 4, 4)


def test_fk_many_out_errors():
    m = modrob.Model(modrob.Aim.from_file(ARM))
    q = np.zeros((5, m.dof))
    expected = r"out: expected a writeable, C-contiguous float64 array of shape \(5, 7, 4, 4\)"
    with pytest.raises(modrob.KinematicsError, match=expected + r", found shape \(5, 4, 4\)"):
        m.fk_many(q, out=np.empty((5, 4, 4)))
    with pytest.raises(modrob.KinematicsError, match=expected + r", found shape \(6, 7, 4, 4\)"):
        m.fk_many(q, out=np.empty((6, 7, 4, 4)))
    with pytest.raises(modrob.KinematicsError, match=expected + ", found dtype float32"):
        m.fk_many(q, out=np.empty((5, 7, 4, 4), dtype=np.float32))
    with pytest.raises(modrob.KinematicsError, match=expected + ", found an array that is not C-contiguous"):
        m.fk_many(q, out=np.empty((5, 7, 4, 4), order="F"))
    with pytest.raises(modrob.KinematicsError, match="not C-contiguous"):
        m.fk_many(q, out=np.empty((10, 7, 4, 4))[::2])
    with pytest.raises(modrob.KinematicsError, match=expected + ", found a list"):
        m.fk_many(q, out=[[0.0]])
    with pytest.raises(modrob.KinematicsError, match=r"shape \(5, 4, 4\), found shape \(5, 7, 4, 4\)"):
        m.fk_many(q, link=7, out=np.empty((5, 7, 4, 4)))
    frozen = np.empty((5, 4, 4))
    frozen.flags.writeable = False
    with pytest.raises(modrob.KinematicsError, match="out: the array is not writeable"):
        m.fk_many(q, link=7, out=frozen)
    # out sharing memory with Q: refused, Q left as it was
    shared = np.zeros((5 * 16,))
    qv = shared[: 5 * m.dof].reshape(5, m.dof)
    with pytest.raises(modrob.KinematicsError, match="out: shares memory with Q"):
        m.fk_many(qv, link=7, out=shared.reshape(5, 4, 4))
    assert not shared.any()
    # a bad row of Q is named, out given or not
    buf = np.full((5, 4, 4), 7.0)
    q[3, 1] = np.inf
    with pytest.raises(modrob.KinematicsError, match="row 3"):
        m.fk_many(q, link=7, out=buf)


ASSEMBLIES = [("IMPROV", "improv-6dof.json"), ("geometric_primitive_modules", "primitives-3dof.json")]


@pytest.mark.parametrize("db,assembly", ASSEMBLIES)
def test_assembly_equals_cli(cli, db, assembly):
    dbf = FIXTURES / "modules" / db / "modules.json"
    af = FIXTURES / "modules" / "assemblies" / assembly
    catalog = modrob.Catalog.from_file(dbf)
    model = modrob.Assembly.from_file(af, catalog).model()
    q = np.linspace(-0.5, 0.5, model.dof)
    want = cli("fk", "--catalog", dbf, "--assembly", af, "--angles", csv(q), "--json")
    poses = model.fk(q)
    assert [(m, b) for m, b in model.body_names] == [(b["module"], b["body"]) for b in want["bodies"]]
    for got, b in zip(poses, want["bodies"]):
        np.testing.assert_array_equal(got, np.array(b["transform"]))
    np.testing.assert_array_equal(model.tcp(q), np.array(want["tcp"]))
    jac = cli("jacobian", "--catalog", dbf, "--assembly", af, "--angles", csv(q), "--json")
    np.testing.assert_array_equal(model.jacobian(q), np.array(jac["spatial"]))
    target = model.tcp(q)[:3, 3]
    r = model.ik(target)
    ik = cli("ik", "--catalog", dbf, "--assembly", af, "--target", csv(target), "--json",
             unconverged=not r.converged)
    assert r.converged == ik["converged"]
    np.testing.assert_array_equal(r.angles, np.array(ik["angles"]))
    assert "<robot" in model.to_urdf()
