"""Rotation groups, patterns, AIMs and RobotEnumerate (thesis Ch. 3-4): the Python
results equal the CLI's `--json` output on the thesis' examples."""

import pytest

import modrob
from conftest import FIXTURES

# (links, joints, base, topology, rules): Example 4.17/4.18-like inventories.
INVENTORIES = [
    (["L", "L", "L"], ["R", "R", "R"], "FB", "serial", ["different-ends"]),
    (["L", "L", "L"], ["R", "R", "R"], "FB", "serial", []),
    (["L", "L", "L", "L"], ["R", "R", "R"], None, "all", []),
    (["L", "B", "L"], ["R", "P"], None, "all", ["no-collinear"]),
    (["L", "L", "L", "L"], ["R", "R", "R"], None, "star", []),
    (["L", "L"], ["R", "H"], "FB", "all", ["different-ends", "no-collinear"]),
]


def cli_args(links, joints, base, topology, rules):
    a = ["enumerate", "--links", ",".join(links), "--joints", ",".join(joints),
         "--topology", topology, "--json"]
    if base:
        a += ["--base", base]
    if rules:
        a += ["--rule", ",".join(rules)]
    return a


def test_done_when():
    assert modrob.count(links=["L", "L", "L"], joints=["R", "R", "R"], base="FB",
                        topology="serial", rules=["different-ends"]) == 98


@pytest.mark.parametrize("inv", INVENTORIES)
def test_count_equals_cli(cli, inv):
    links, joints, base, topology, rules = inv
    want = cli(*cli_args(*inv), "--count")
    got = modrob.counts(links=links, joints=joints, base=base, topology=topology, rules=rules)
    assert got == want
    assert modrob.count(links=links, joints=joints, base=base, topology=topology,
                        rules=rules) == want["distinct"]


@pytest.mark.parametrize("inv", INVENTORIES[:4])
def test_enumerate_equals_cli_listing(cli, inv):
    links, joints, base, topology, rules = inv
    want = cli(*cli_args(*inv), "--list", lines=True)
    got = modrob.enumerate(links=links, joints=joints, base=base, topology=topology, rules=rules)
    got = [{"links": a.links, "joints": a.joints, "matrix": a.matrix} for a in got]
    assert got == want
    assert len(got) == modrob.count(links=links, joints=joints, base=base,
                                    topology=topology, rules=rules)


def test_enumerate_is_lazy_and_stops():
    it = modrob.enumerate(links=["L"] * 6, joints=["R"] * 5, topology="all")
    first = [next(it) for _ in range(3)]
    assert len({str(a) for a in first}) == 3
    del it  # the producing thread stops when the iterator goes


@pytest.mark.parametrize("link", ["L", "B", "FB"])
def test_rotation_group_equals_cli(cli, link):
    want = cli("group", "--link", link, "--json")
    g = modrob.Catalog.thesis().link(link).rotation_group()
    assert g.order == want["order"] == len(g)
    assert g.elements == want["elements"]
    assert [{"count": c, "cycle_type": t} for c, t in g.cycle_index] == want["cycle_index"]


@pytest.mark.parametrize("joints,labelled", [(["R", "H"], False), (["R", "R"], False),
                                             (["R", "P", "H"], True), (["Rl", "R"], False)])
def test_patterns_equal_cli(cli, joints, labelled):
    args = ["patterns", "--link", "L", "--joints", ",".join(joints), "--list", "--json"]
    if labelled:
        args.append("--labelled")
    want = cli(*args)
    got = modrob.patterns("L", joints, labelled=labelled, list=True)
    assert got == want


def test_aim_text_round_trip_and_canonical(cli, tmp_path):
    aims = list(modrob.enumerate(links=["L", "L", "L"], joints=["R", "R"], topology="all"))
    for a in aims[:10]:
        assert modrob.Aim.parse(str(a)) == a
        f = tmp_path / "a.aim"
        f.write_text(str(a) + "\n")
        canon = cli("aim", "canon", f, "--json")
        c = a.canonical()
        assert {"links": c.links, "joints": c.joints, "matrix": c.matrix} == canon
        shown = cli("aim", "show", f, "--hashed", "--json")
        assert a.hashed() == shown["hashed"]
        assert [[list(p) for p in row] for row in a.ev_list] == shown["ev_list"]
    # distinct configurations are pairwise inequivalent, and each is equivalent to
    # its canonical form
    assert aims[0].equivalent(aims[0].canonical())
    assert not aims[0].equivalent(aims[1])
    assert len({a.canonical() for a in aims}) == len(aims)


def test_aim_equivalence_equals_cli(cli, tmp_path):
    a = modrob.Aim.from_file(FIXTURES / "aims" / "example-5.10.aim")
    b = a.canonical()
    fa, fb = tmp_path / "a.aim", tmp_path / "b.aim"
    fa.write_text(str(a) + "\n")
    fb.write_text(str(b) + "\n")
    assert cli("aim", "equiv", fa, fb, "--json") == {"equivalent": a.equivalent(b)} == {"equivalent": True}


def test_catalog_from_toml_file_equals_cli(cli):
    for f in sorted((FIXTURES / "catalogs").glob("*.toml"))[:3]:
        c = modrob.Catalog.from_file(f)
        assert not c.is_module_db
        for link in c.links[:2]:
            want = cli("group", "--catalog", f, "--link", link, "--json")
            assert c.link(link).rotation_group().elements == want["elements"]


def test_module_database_rotation_groups():
    db = modrob.Catalog.from_file(FIXTURES / "modules" / "IMPROV" / "modules.json")
    assert db.is_module_db and len(db.links) == 16
    for m in db.links:
        g = db.link(m).rotation_group()
        assert g.order >= 1 and len(g.elements) == g.order
