#!/usr/bin/env bash
# Side-by-side run of modrob's stacked IK (solve_ik_many: the 18-DOF hexapod's six
# feet at once, the 60-DOF snake's end pose) against Pinocchio's Jacobians with a
# numpy damped least-squares step per iteration (PyPI `pin`), in this one run:
#   1. modrob: the timed Rust example ik_many_side_by_side, which also writes the
#      targets it solved;
#   2. the URDFs exported by `modrob urdf` of fixtures/aims/{hexapod-18,snake-60}.aim;
#   3. ik_many_pinocchio.py: the same targets from the same zero posture in Pinocchio.
# Creates (or reuses) the scratch venv benches/reference/.venv (git-ignored); never
# needed by CI. Prints `uptime` before and after: figures mean little on a loaded
# machine. Runs from any target directory, a fresh one included.
#
# usage: bash benches/reference/ik_many_pinocchio.sh
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
target="$(cd "$root" && cargo metadata --format-version 1 --no-deps | sed -n 's/.*"target_directory":"\([^"]*\)".*/\1/p')"
[ -n "$target" ] || { echo "ik_many_pinocchio.sh: cannot read the target directory from cargo metadata" >&2; exit 1; }
out="$here/out"
mkdir -p "$out"
# shellcheck source=venv.sh
. "$here/venv.sh"
echo "== $(date -u '+%Y-%m-%d %H:%M UTC'), CPU: $(sed -n 's/^model name\s*: //p' /proc/cpuinfo | head -1), load: $(uptime)"
echo "== building modrob (release)"
(cd "$root" && cargo build -q --release -p modrob -p modrob-benches --bin modrob --example ik_many_side_by_side)
echo "== modrob (examples/ik_many_side_by_side)"
"$target/release/examples/ik_many_side_by_side" "$out/ik_many_modrob.json"
for robot in hexapod-18 snake-60; do
    "$target/release/modrob" urdf --aim "$root/fixtures/aims/$robot.aim" -o "$out/$robot.urdf"
done
echo "== Pinocchio $("$venv/bin/python" -c 'import pinocchio; print(pinocchio.__version__)') + numpy (Python)"
"$venv/bin/python" "$here/ik_many_pinocchio.py" "$out/ik_many_modrob.json" "$out"
echo "== load after: $(uptime)"
