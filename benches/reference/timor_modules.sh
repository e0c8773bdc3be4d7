#!/usr/bin/env bash
# Regenerates fixtures/modules/timor-reference.json, the Timor-python reference
# numbers of modrob's module-database tests (Science2019 counts; body and TCP poses
# of seeded random assemblies at random joint positions, the same bytes on every
# run, which `cargo xtask fixtures --check` compares), with Timor-python 1.1.1 in a
# scratch venv (TIMOR_VENV, default /tmp/timorvenv) built offline by
# ../shared/tools/timor-venv.sh. Never needed by CI: the JSON it writes is committed.
#
# Then checks that Pinocchio, loading the URDF modrob writes for the 6-DOF IMPROV
# fixture assembly, gives the body poses of `modrob fk` (prints the largest difference).
#
# usage: bash benches/reference/timor_modules.sh
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
tools="${TIMOR_VENV_SCRIPT:-$root/../../shared/tools/timor-venv.sh}"
[ -f "$tools" ] || tools=/work/shared/tools/timor-venv.sh
python="$(bash "$tools")"
"$python" "$here/timor_modules.py" "$root" "$root/fixtures/modules/timor-reference.json" 2> >(grep -v "WARNING\|INFO" >&2)
# Pinocchio loading modrob's URDF of the 6-DOF IMPROV fixture gives modrob's body poses.
cd "$root"
cargo build -q -p modrob
modrob="$(cargo metadata --format-version 1 --no-deps | sed -n 's/.*"target_directory":"\([^"]*\)".*/\1/p')/debug/modrob"
out="$(mktemp -d)"
db=fixtures/modules/IMPROV/modules.json
asm=fixtures/modules/assemblies/improv-6dof.json
"$modrob" urdf --catalog "$db" --assembly "$asm" -o "$out/robot.urdf"
"$modrob" fk --json --catalog "$db" --assembly "$asm" --angles 0.3,-0.4,0.5,0.2,-0.6,0.1 > "$out/fk.json"
"$python" "$here/pinocchio_urdf_check.py" "$out/robot.urdf" "$out/fk.json"
