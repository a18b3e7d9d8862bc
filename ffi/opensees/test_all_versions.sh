#!/usr/bin/env bash
# The OpenSees pytest suite against EVERY supported openseespy release (RELEASES in
# lead_rubber_opensees/_layouts.py), each in its own virtualenv, and the refusal of a
# release that is not in the table. ffi/opensees/ci.sh runs the newest and the oldest only.
#
#   ffi/opensees/test_all_versions.sh [pytest arguments]
#
# Virtualenvs: $LRB_OPENSEES_VERSIONS_DIR/<release> (default .venv-opensees/ at the
# repository root; kept between runs). The refusal check installs openseespylinux
# $UNLISTED (default 3.5.1.11, the release before the oldest supported one) next to the
# package and expects OpenSeesVersionError with the supported releases. Prints one line per
# release and a summary; exits non-zero if any release fails. Takes about 30 s per release
# with warm pip caches (the wheels are 15-60 MB each the first time).
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/../.." && pwd)"
cd "$ROOT"
PYTHON="${PYTHON:-python3}"
# shellcheck source=lib.sh
. "$ROOT/ffi/opensees/lib.sh"
DIR="${LRB_OPENSEES_VERSIONS_DIR:-$ROOT/.venv-opensees}"
UNLISTED="${UNLISTED:-3.5.1.11}"
start=$(date +%s)

mapfile -t RELEASES < <(layouts_value RELEASES)
((${#RELEASES[@]})) || fail "no release in lead_rubber_opensees/_layouts.py"

prepare_artifacts

results=()
failed=0
for release in "${RELEASES[@]}"; do
    t0=$(date +%s)
    venv="$DIR/$release"
    step "openseespy $release"
    log="$WHEELS/pytest-$release.log"
    if (release_venv "$release" "$venv" && install_wheel "$venv" "$WHEEL" \
        && run_pytest "$venv" "$@") >"$log" 2>&1; then
        status=ok
    else
        status=FAILED
        failed=$((failed + 1))
        tail -n 30 "$log"
    fi
    # (no summary line with pytest -qq, e.g. `test_all_versions.sh -q`: not an error)
    summary=$(grep -E '^[0-9]+ (passed|failed)|^=+ .*(passed|failed|error).* =+$' "$log" | tail -n 1 || true)
    opensees=$(grep -m1 '^openseespy ' "$log" | sed 's/.*OpenSees /OpenSees /')
    results+=("$(printf '%-10s %-15s %-7s %s (%d s)' "$release" "$opensees" "$status" \
        "$summary" $(($(date +%s) - t0)))")
    echo "${results[-1]}"
done

step "openseespylinux $UNLISTED (not in the table): refused"
venv="$DIR/unlisted-$UNLISTED"
if [ ! -x "$venv/bin/python" ]; then
    "$PYTHON" -m venv "$venv" || fail "cannot create $venv"
fi
"$venv/bin/python" -m pip install -q "openseespy==$UNLISTED" "openseespylinux==$UNLISTED" \
    || fail "cannot install openseespylinux $UNLISTED"
install_wheel "$venv" "$WHEEL"
refusal=$("$venv/bin/python" - <<'EOF' 2>&1
import lead_rubber_opensees as lro
try:
    lro.library()
except lro.OpenSeesVersionError as e:
    print("REFUSED:", e)
else:
    print("LOADED (expected a refusal)")
EOF
) || true
echo "$refusal"
supported=$(IFS=,; echo "${RELEASES[*]}" | sed 's/,/, /g')
if [[ "$refusal" == "REFUSED: lead-rubber-opensees does not know the binary layout of openseespylinux $UNLISTED"* \
    && "$refusal" == *"Supported openseespylinux releases: $supported"* ]]; then
    results+=("$(printf '%-10s %-15s %-7s %s' "$UNLISTED" "(not listed)" ok "refused with the supported releases")")
else
    results+=("$(printf '%-10s %-15s %-7s %s' "$UNLISTED" "(not listed)" FAILED "not refused as expected")")
    failed=$((failed + 1))
fi

echo
echo "== openseespy releases ($(($(date +%s) - start)) s)"
printf '%-10s %-15s %-7s %s\n' "release" "reports" "status" "pytest"
printf '%s\n' "${results[@]}"
((failed == 0)) || fail "$failed of $((${#RELEASES[@]} + 1)) checks failed"
echo "== all ${#RELEASES[@]} supported releases passed; $UNLISTED refused"
