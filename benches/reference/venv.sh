# Sourced by the Pinocchio reference scripts: makes (once) the scratch venv
# benches/reference/.venv (git-ignored; never needed by CI) with Pinocchio (PyPI `pin`)
# and sets `venv` to it. `cargo xtask fixtures` uses the same venv when it is there.
here="${here:-$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)}"
venv="$here/.venv"
if [ ! -x "$venv/bin/python" ]; then
    python3 -m venv "$venv"
fi
if ! "$venv/bin/python" -c 'import pinocchio' 2>/dev/null; then
    "$venv/bin/pip" install --quiet pin
fi

# build_pinocchio_cpp SRC OUT: compiles a C++ timing program against the wheel's
# Pinocchio (headers the wheel lacks — Eigen, urdfdom_headers — from cmeel packages),
# when g++ is present and OUT is missing or older than SRC; false without g++.
build_pinocchio_cpp() {
    local src="$1" exe="$2" prefix
    command -v g++ >/dev/null || return 1
    "$venv/bin/pip" install --quiet cmeel-eigen cmeel-urdfdom-headers
    prefix="$("$venv/bin/python" -c 'import cmeel, sys; print(cmeel.__path__[0] + ".prefix")' 2>/dev/null || true)"
    [ -d "$prefix" ] || prefix="$("$venv/bin/python" -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')/cmeel.prefix"
    if [ ! -x "$exe" ] || [ "$src" -nt "$exe" ]; then
        echo "== building $(basename "$src") (g++ -O3)"
        g++ -O3 -DNDEBUG -std=c++17 \
            -DBOOST_MPL_LIMIT_LIST_SIZE=30 -DBOOST_MPL_LIMIT_VECTOR_SIZE=30 \
            -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS -DPINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION \
            -DPINOCCHIO_WITH_URDFDOM \
            -I"$prefix/include" -I"$prefix/include/eigen3" -I"$prefix/include/urdfdom_headers" \
            "$src" -o "$exe" \
            -L"$prefix/lib" -Wl,-rpath,"$prefix/lib" -lpinocchio_parsers -lpinocchio_default
    fi
}
