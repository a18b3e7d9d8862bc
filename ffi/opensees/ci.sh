#!/usr/bin/env bash
# OpenSees integration tests: the lead-rubber element inside openseespy, run by pytest
# against the NEWEST and the OLDEST supported openseespy release (lead_rubber_opensees/
# _layouts.py; ffi/opensees/test_all_versions.sh runs every supported release).
#
#   ffi/opensees/ci.sh [pytest arguments]
#
# Installs what it needs and fails (never skips) when something cannot be had:
#  * Debian's libblas3 and liblapack3 (the openseespy wheels need them; apt-get when
#    missing, as root) and a C++ compiler (g++);
#  * two virtualenvs: LRB_OPENSEES_VENV (default .venv at the repository root) with the
#    NEWEST release (openseespy == openseespylinux == NEWEST) and pytest, and
#    LRB_OPENSEES_VENV_OLDEST (default .venv-opensees/OLDEST) with the OLDEST one;
#  * target/release/liblrb.so and target/release/lrb (the reference of the agreement
#    tests), by cargo build --release (a no-op when they are up to date);
#  * this repository's wheel, built once (the C++ shim for every layout, liblrb.so) and
#    installed into both virtualenvs.
# Then runs ffi/opensees/tests with pytest in each. Environment: LRB_OPENSEES_VENV,
# LRB_OPENSEES_VENV_OLDEST, PYTHON (the interpreter that makes the virtualenvs, default
# python3).
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/../.." && pwd)"
cd "$ROOT"
PYTHON="${PYTHON:-python3}"
# shellcheck source=lib.sh
. "$ROOT/ffi/opensees/lib.sh"
start=$(date +%s)

NEWEST=$(layouts_value NEWEST) || fail "cannot read NEWEST from lead_rubber_opensees/_layouts.py"
OLDEST=$(layouts_value OLDEST) || fail "cannot read OLDEST from lead_rubber_opensees/_layouts.py"
VENV="${LRB_OPENSEES_VENV:-$ROOT/.venv}"
VENV_OLDEST="${LRB_OPENSEES_VENV_OLDEST:-$ROOT/.venv-opensees/$OLDEST}"

prepare_artifacts

for release in "$NEWEST" "$OLDEST"; do
    venv="$VENV"
    [ "$release" = "$NEWEST" ] || venv="$VENV_OLDEST"
    step "openseespy $release: virtualenv $venv"
    release_venv "$release" "$venv"
    install_wheel "$venv" "$WHEEL"
    step "openseespy $release: pytest ffi/opensees/tests"
    run_pytest "$venv" "$@" || fail "the OpenSees tests failed with openseespy $release"
done
echo "== opensees: done in $(($(date +%s) - start)) s (openseespy $NEWEST and $OLDEST)"
