#!/usr/bin/env bash
# Self-collision verdicts of `modrob collide` against Pinocchio + coal (hpp-fcl's
# successor, PyPI `coal`, which `pin` depends on) on 1,000 seeded postures each of
# thesis AIMs (fixtures/aims: the arm of (5.22), the 6-DOF arm, the 18-DOF hexapod)
# and assemblies (IMPROV 6-DOF and upright, the geometric primitives' 3-DOF), over
# the URDFs `modrob urdf` writes and the pair set modrob checks. Writes
# fixtures/collision/coal-reference.json, which
# crates/modrob-kinematics/tests/coal_collisions.rs checks in CI (no Python there).
# Uses the scratch venv of venv.sh (benches/reference/.venv); never needed by CI.
#
# usage: bash benches/reference/collide_coal.sh
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
target="$(cd "$root" && cargo metadata --format-version 1 --no-deps | sed -n 's/.*"target_directory":"\([^"]*\)".*/\1/p')"
[ -n "$target" ] || { echo "collide_coal.sh: cannot read the target directory from cargo metadata" >&2; exit 1; }
. "$here/venv.sh"
"$venv/bin/python" -c 'import coal' 2>/dev/null || "$venv/bin/pip" install --quiet coal
echo "== building modrob (debug)"
(cd "$root" && cargo build -q --bin modrob)
"$venv/bin/python" "$here/collide_coal.py" "$root" "$root/fixtures/collision/coal-reference.json" "$target/debug/modrob"
