"""Shared fixtures: the repository root and the `modrob` CLI built by cargo in the
same target directory, whose `--json` output the Python results are compared with."""

import json
import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[3]
FIXTURES = ROOT / "fixtures"


def _cli_path() -> pathlib.Path:
    if os.environ.get("MODROB_BIN"):
        return pathlib.Path(os.environ["MODROB_BIN"])
    target = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    if not target.is_absolute():
        target = ROOT / target
    return target / "debug" / "modrob"


@pytest.fixture(scope="session")
def cli():
    """Runs `modrob ARGS... --json` and returns the parsed JSON (or, with
    `fail=True`, the message the CLI printed on stderr, without its `modrob: `;
    `unconverged=True`: the JSON of an IK that did not converge, exit code 1)."""
    path = _cli_path()
    if not path.exists():
        pytest.fail(
            f"the modrob CLI is not at {path}: build it with `cargo build -p modrob` "
            "(or set MODROB_BIN); the suite compares Python results with it"
        )

    def run(*args, fail=False, lines=False, unconverged=False):
        p = subprocess.run(
            [str(path), *map(str, args)], capture_output=True, text=True, cwd=ROOT
        )
        if fail:
            assert p.returncode == 1, (p.returncode, p.stdout, p.stderr)
            msg = p.stderr.strip().splitlines()[-1]
            assert msg.startswith("modrob: "), msg
            return msg[len("modrob: "):]
        # an IK that does not converge prints its JSON and exits 1
        assert p.returncode == (1 if unconverged else 0), p.stderr
        if lines:
            return [json.loads(x) for x in p.stdout.splitlines() if x.strip()]
        return json.loads(p.stdout)

    return run
