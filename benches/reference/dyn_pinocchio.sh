#!/usr/bin/env bash
# Side-by-side run of modrob's inverse dynamics (RNEA, generalized gravity, CRBA)
# against Pinocchio (PyPI `pin`) on the 6-DOF arm (fixtures/aims/arm-6r.aim over
# fixtures/catalogs/thesis-masses.toml) and the 6-DOF IMPROV assembly
# (fixtures/modules/assemblies/improv-6dof.json), all in this one run:
#   1. modrob: the timed Rust example dyn_side_by_side (release);
#   2. the URDFs exported by `modrob urdf`;
#   3. Pinocchio in C++ (dyn_pinocchio.cpp, built with g++ -O3 against the wheel's
#      headers and libraries when g++ is present) and from Python (dyn_pinocchio.py,
#      which first checks Pinocchio against `modrob dynamics --json`).
# Uses the scratch venv of venv.sh (benches/reference/.venv); never needed by CI.
# Prints `uptime` before and after: the figures mean little on a loaded machine.
#
# usage: bash benches/reference/dyn_pinocchio.sh [CALLS]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
calls="${1:-200000}"
target="$(cd "$root" && cargo metadata --format-version 1 --no-deps | sed -n 's/.*"target_directory":"\([^"]*\)".*/\1/p')"
[ -n "$target" ] || { echo "dyn_pinocchio.sh: cannot read the target directory from cargo metadata" >&2; exit 1; }
out="$here/out"
mkdir -p "$out"
. "$here/venv.sh"
echo "== $(date -u '+%Y-%m-%d %H:%M UTC'), load: $(uptime)"
echo "== building modrob (release)"
(cd "$root" && cargo build -q --release -p modrob -p modrob-benches --bin modrob --example dyn_side_by_side)
echo "== modrob (examples/dyn_side_by_side, $calls calls per round)"
"$target/release/examples/dyn_side_by_side" "$calls" | tee "$out/dyn_modrob.json"
arm_aim="$root/fixtures/aims/arm-6r.aim"; arm_cat="$root/fixtures/catalogs/thesis-masses.toml"
db="$root/fixtures/modules/IMPROV/modules.json"; asm="$root/fixtures/modules/assemblies/improv-6dof.json"
"$target/release/modrob" urdf --aim "$arm_aim" --catalog "$arm_cat" -o "$out/arm-6r-masses.urdf"
"$target/release/modrob" urdf --catalog "$db" --assembly "$asm" -o "$out/improv-6dof.urdf"
cpp_json="-"
if build_pinocchio_cpp "$here/dyn_pinocchio.cpp" "$out/dyn_pinocchio"; then
    echo "== Pinocchio (C++), $calls calls per round"
    "$out/dyn_pinocchio" "$out/arm-6r-masses.urdf" "$out/improv-6dof.urdf" "$calls" | tee "$out/dyn_pinocchio_cpp.json"
    cpp_json="$out/dyn_pinocchio_cpp.json"
fi
echo "== Pinocchio $("$venv/bin/python" -c 'import pinocchio; print(pinocchio.__version__)') (Python), checked against modrob dynamics"
"$venv/bin/python" "$here/dyn_pinocchio.py" "$out/arm-6r-masses.urdf" "$arm_aim" "$arm_cat" \
    "$out/improv-6dof.urdf" "$db" "$asm" "$target/release/modrob" "$out/dyn_modrob.json" "$cpp_json" "$((calls / 2))"
echo "== done, load: $(uptime)"
