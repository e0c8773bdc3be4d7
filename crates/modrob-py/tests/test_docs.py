"""The examples of the docs run and print what the docs say they print."""

import re
import subprocess
import sys

from conftest import ROOT


def blocks(text, lang):
    return re.findall(r"```" + lang + r"\n(.*?)```", text, re.S)


def test_python_md_worked_example():
    text = (ROOT / "docs" / "python.md").read_text()
    section = text.split("## A worked example", 1)[1]
    code = blocks(section, "python")[0]
    printed = blocks(section, "text")[0]
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT)
    assert p.returncode == 0, p.stderr
    assert p.stdout == printed


def test_readme_examples_run():
    for readme in (ROOT / "README.md", ROOT / "crates" / "modrob-py" / "README.md"):
        code = blocks(readme.read_text().split("## Python", 1)[-1], "python")[0]
        p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT)
        assert p.returncode == 0, (readme, p.stderr)
        lines = p.stdout.split("\n")
        assert lines[0] == "98" and lines[-2] == "True", (readme, p.stdout)
