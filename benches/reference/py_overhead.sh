#!/usr/bin/env bash
# Side-by-side run of the Python package (crates/modrob-py, issue #16) against
# Pinocchio's Python bindings on the 6-DOF modular arm (fixtures/aims/arm-6r.aim):
#   1. per-call cost of modrob.Model.fk (every link's pose as an (7, 4, 4) array, and
#      one link's (4, 4)) and of pinocchio.forwardKinematics, from Python;
#   2. Model.fk_many over 10^5 postures against a Python loop of Model.fk.
# Uses the scratch venv of kin_pinocchio.sh (benches/reference/.venv, git-ignored;
# made here when missing), installs maturin into it and the package built in release
# (the workspace's target directory). Never needed by CI.
# Prints `uptime` before and after: the figures mean little on a loaded machine.
# With BENCH_JSON=FILE, py_overhead.py also writes the figures there as JSON.
#
# usage: bash benches/reference/py_overhead.sh [CALLS]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
calls="${1:-200000}"
venv="$here/.venv"
target="$(cd "$root" && cargo metadata --format-version 1 --no-deps | sed -n 's/.*"target_directory":"\([^"]*\)".*/\1/p')"
[ -n "$target" ] || { echo "py_overhead.sh: cannot read the target directory from cargo metadata" >&2; exit 1; }
out="$here/out"
mkdir -p "$out"
if [ ! -x "$venv/bin/python" ]; then
    python3 -m venv "$venv"
fi
if ! "$venv/bin/python" -c 'import pinocchio' 2>/dev/null; then
    "$venv/bin/pip" install --quiet pin
fi
"$venv/bin/pip" install --quiet maturin
echo "== $(date -u '+%Y-%m-%d %H:%M UTC'), load: $(uptime)"
echo "== building the modrob wheel (release)"
rm -rf "$out/wheels"
(cd "$root" && "$venv/bin/maturin" build --quiet --release -m crates/modrob-py/Cargo.toml \
    --out "$out/wheels" --interpreter "$venv/bin/python")
"$venv/bin/pip" install --quiet --force-reinstall --no-deps "$out"/wheels/modrob-*.whl
echo "== CPU: $(sed -n 's/^model name\s*: //p' /proc/cpuinfo | head -1), $(nproc) cores"
"$venv/bin/python" "$here/py_overhead.py" "$root/fixtures/aims/arm-6r.aim" "$calls"
echo "== done, load: $(uptime)"
