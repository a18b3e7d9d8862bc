#!/usr/bin/env bash
# OpenSees integration tests: the lead-rubber element inside openseespy, run by pytest.
#
#   ffi/opensees/ci.sh [pytest arguments]
#
# Installs what it needs and fails (never skips) when something cannot be had:
#  * Debian's libblas3 and liblapack3 (the openseespy wheel needs them; apt-get when
#    missing, as root) and a C++ compiler (g++);
#  * a virtualenv, LRB_OPENSEES_VENV (default .venv at the repository root), holding the
#    PINNED openseespy==3.7.1.2 / openseespylinux==3.7.1.2 and pytest;
#  * target/release/liblrb.so and target/release/lrb (the reference of the agreement
#    tests), by cargo build --release (a no-op when they are up to date);
#  * this repository's package, pip install ./ffi/opensees, which compiles the C++ shim
#    and packs target/release/liblrb.so.
# Then runs ffi/opensees/tests with pytest. Environment: LRB_OPENSEES_VENV, PYTHON (the
# interpreter that makes the virtualenv, default python3).
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/../.." && pwd)"
cd "$ROOT"
VENV="${LRB_OPENSEES_VENV:-$ROOT/.venv}"
PYTHON="${PYTHON:-python3}"
OPENSEESPY=3.7.1.2
PYTEST=9.2.0
export PYTHONDONTWRITEBYTECODE=1 PIP_DISABLE_PIP_VERSION_CHECK=1

fail() {
    echo "ffi/opensees/ci.sh: FAILED: $*" >&2
    exit 1
}
step() { echo "== opensees: $*"; }
start=$(date +%s)

step "system packages"
missing=()
for p in libblas3 liblapack3; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
command -v g++ >/dev/null 2>&1 || missing+=(g++)
if ((${#missing[@]})); then
    command -v apt-get >/dev/null 2>&1 || fail "missing ${missing[*]} and no apt-get to install them"
    [ "$(id -u)" = 0 ] || fail "missing ${missing[*]}: install them (apt-get needs root)"
    echo "installing ${missing[*]}"
    apt-get update -qq || fail "apt-get update failed"
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}" \
        >/dev/null || fail "apt-get install ${missing[*]} failed"
fi

step "virtualenv $VENV with openseespy==$OPENSEESPY"
if [ ! -x "$VENV/bin/python" ]; then
    "$PYTHON" -m venv "$VENV" || fail "cannot create the virtualenv $VENV with $PYTHON (python3-venv missing?)"
fi
"$VENV/bin/python" -m pip install -q "openseespy==$OPENSEESPY" "openseespylinux==$OPENSEESPY" \
    "pytest==$PYTEST" || fail "cannot install the openseespy $OPENSEESPY wheel (or pytest) from PyPI"
"$VENV/bin/python" - <<EOF || fail "openseespy $OPENSEESPY is installed but cannot be imported (see the error above)"
import importlib.metadata as m
for d in ("openseespy", "openseespylinux"):
    v = m.version(d)
    assert v == "$OPENSEESPY", f"{d} {v} installed, $OPENSEESPY expected"
import openseespy.opensees as ops
print("openseespy", m.version("openseespy"), "OpenSees", ops.version())
EOF

step "Rust artifacts (liblrb.so, lrb)"
# Always through cargo: a no-op when they are up to date, a rebuild when stale.
cargo build --release -p lead-rubber-ffi -p lrb-cli \
    || fail "cargo build --release -p lead-rubber-ffi -p lrb-cli failed"

step "pip install ./ffi/opensees"
"$VENV/bin/python" -m pip install -q --force-reinstall --no-deps ./ffi/opensees \
    || fail "building or installing ffi/opensees failed"

step "pytest ffi/opensees/tests"
LRB_REPO_ROOT="$ROOT" "$VENV/bin/python" -m pytest -p no:cacheprovider -q ffi/opensees/tests "$@"
echo "== opensees: done in $(($(date +%s) - start)) s"
