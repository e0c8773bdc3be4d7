"""The type stubs (modrob.pyi) describe the module as built: every public name and
method on both sides, and every public item has a docstring."""

import ast
import pathlib

import modrob

STUBS = pathlib.Path(__file__).resolve().parents[1] / "modrob.pyi"


def stub_names():
    tree = ast.parse(STUBS.read_text())
    names, classes = set(), {}
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            names.add(node.name)
        if isinstance(node, ast.ClassDef):
            members = set()
            for n in node.body:
                if isinstance(n, ast.FunctionDef):
                    members.add(n.name)
                elif isinstance(n, ast.AnnAssign) and isinstance(n.target, ast.Name):
                    members.add(n.target.id)
            classes[node.name] = {m for m in members if not m.startswith("_")}
    return names, classes


def test_stubs_name_every_public_item():
    names, classes = stub_names()
    import types
    public = {n for n in dir(modrob) if not n.startswith("_")
              and not isinstance(getattr(modrob, n), types.ModuleType)}
    assert names == public
    for cls, members in classes.items():
        built = {m for m in dir(getattr(modrob, cls)) if not m.startswith("_")}
        if issubclass(getattr(modrob, cls), BaseException):
            built -= set(dir(Exception))
        assert members == built, cls


def test_every_public_item_has_a_docstring():
    import types
    for n in dir(modrob):
        item = getattr(modrob, n)
        if n.startswith("_") or isinstance(item, types.ModuleType):
            continue
        assert (item.__doc__ or "").strip(), n
        if isinstance(item, type) and not issubclass(item, BaseException):
            for m in dir(item):
                if not m.startswith("_"):
                    assert (getattr(item, m).__doc__ or "").strip(), f"{n}.{m}"


def test_the_package_ships_its_stubs():
    here = pathlib.Path(modrob.__file__).parent
    assert (here / "py.typed").exists()
    assert (here / "__init__.pyi").read_text() == STUBS.read_text()
