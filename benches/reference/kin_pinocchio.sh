#!/usr/bin/env bash
# Side-by-side run of modrob's forward kinematics and FK + spatial Jacobian of the
# 6-DOF modular arm (fixtures/aims/arm-6r.aim) against the k crate and Pinocchio
# (PyPI `pin`), all in this one run:
#   1. modrob and k: the timed Rust example kin_side_by_side (k loads modrob's URDF;
#      both are checked to agree before timing);
#   2. the URDF exported by `modrob urdf`;
#   3. Pinocchio in C++ (kin_pinocchio.cpp, built against the wheel's headers and
#      libraries when g++ is present) and from Python (kin_pinocchio.py, which first
#      checks Pinocchio's FK and WORLD Jacobian against `modrob fk/jacobian --json`).
# Creates a scratch venv in benches/reference/.venv (git-ignored); never needed by CI.
# Prints `uptime` before and after: the figures mean little on a loaded machine.
#
# Runs from any target directory, a fresh one included (CARGO_TARGET_DIR or cargo's
# own choice, read from `cargo metadata`). With BENCH_JSON=FILE, kin_pinocchio.py also
# writes the figures there as JSON (read by `cargo xtask bench --side-by-side`).
#
# usage: bash benches/reference/kin_pinocchio.sh [CALLS]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
calls="${1:-200000}"
target="$(cd "$root" && cargo metadata --format-version 1 --no-deps | sed -n 's/.*"target_directory":"\([^"]*\)".*/\1/p')"
[ -n "$target" ] || { echo "kin_pinocchio.sh: cannot read the target directory from cargo metadata" >&2; exit 1; }
out="$here/out"
mkdir -p "$out"
# the scratch venv with Pinocchio: $venv
. "$here/venv.sh"
echo "== $(date -u '+%Y-%m-%d %H:%M UTC'), load: $(uptime)"
echo "== building modrob (release)"
# Both targets named: with `--example` alone cargo builds only the example, not the
# modrob binary. One invocation, so both share one resolution of the dependencies'
# features (two separate builds would compile the dependencies twice).
(cd "$root" && cargo build -q --release -p modrob -p modrob-benches --bin modrob --example kin_side_by_side)
echo "== modrob and k (examples/kin_side_by_side, $calls calls per round)"
"$target/release/examples/kin_side_by_side" "$calls" | tee "$out/kin_modrob.json"
echo "== URDF: modrob urdf --aim fixtures/aims/arm-6r.aim -o $out/arm-6r.urdf"
"$target/release/modrob" urdf --aim "$root/fixtures/aims/arm-6r.aim" -o "$out/arm-6r.urdf"
cpp_json="-"
if build_pinocchio_cpp "$here/kin_pinocchio.cpp" "$out/kin_pinocchio"; then
    echo "== Pinocchio (C++), $calls calls per round"
    "$out/kin_pinocchio" "$out/arm-6r.urdf" "$calls" | tee "$out/kin_pinocchio_cpp.json"
    cpp_json="$out/kin_pinocchio_cpp.json"
else
    echo "== no g++: Pinocchio timed from Python only"
fi
echo "== Pinocchio $("$venv/bin/python" -c 'import pinocchio; print(pinocchio.__version__)') (Python), checked against modrob fk/jacobian"
"$venv/bin/python" "$here/kin_pinocchio.py" "$out/arm-6r.urdf" "$target/release/modrob" \
    "$root/fixtures/aims/arm-6r.aim" "$out/kin_modrob.json" "$cpp_json" "$((calls / 2))"
echo "== done, load: $(uptime)"
