# Shell functions shared by ffi/opensees/ci.sh and ffi/opensees/test_all_versions.sh
# (sourced, not run). They fail (never skip) with a message when something cannot be had.
# Expects ROOT (the repository) and PYTHON (the interpreter that makes virtualenvs).

PYTEST_VERSION=9.2.0
export PYTHONDONTWRITEBYTECODE=1 PIP_DISABLE_PIP_VERSION_CHECK=1

fail() {
    echo "ffi/opensees: FAILED: $*" >&2
    exit 1
}
step() { echo "== opensees: $*"; }

# A value of lead_rubber_opensees/_layouts.py (the release table), e.g. NEWEST, OLDEST,
# or RELEASES (the supported releases, one per line).
layouts_value() {
    "$PYTHON" - "$ROOT/ffi/opensees/lead_rubber_opensees/_layouts.py" "$1" <<'EOF'
import importlib.util, sys
spec = importlib.util.spec_from_file_location("_layouts", sys.argv[1])
mod = importlib.util.module_from_spec(spec)
spec.loader.exec_module(mod)
value = getattr(mod, sys.argv[2])
print("\n".join(value) if isinstance(value, dict) else value)
EOF
}

# Debian's libblas3 and liblapack3 (the openseespy wheels need them) and g++.
system_packages() {
    local missing=() p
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
}

# target/release/liblrb.so and target/release/lrb (the reference of the agreement tests),
# always through cargo: a no-op when they are up to date, a rebuild when stale.
rust_artifacts() {
    cargo build --release -p lead-rubber-ffi -p lrb-cli \
        || fail "cargo build --release -p lead-rubber-ffi -p lrb-cli failed"
}

# Builds this repository's wheel (the shims for every layout and liblrb) into $1 once;
# prints its path. The in-tree backend needs only the standard library and g++.
build_wheel() {
    local out="$1" name
    mkdir -p "$out"
    name=$(LRB_REPO_ROOT="$ROOT" "$PYTHON" "$ROOT/ffi/opensees/build_backend/lrbos_backend.py" "$out" \
        | tail -n 1) || fail "building the lead-rubber-opensees wheel failed"
    echo "$out/$name"
}

# A virtualenv $2 holding openseespy and openseespylinux release $1 and pytest; checks that
# the installed versions are $1 and that openseespy imports.
release_venv() {
    local release="$1" venv="$2"
    if [ ! -x "$venv/bin/python" ]; then
        "$PYTHON" -m venv "$venv" || fail "cannot create the virtualenv $venv with $PYTHON (python3-venv missing?)"
    fi
    "$venv/bin/python" -m pip install -q "openseespy==$release" "openseespylinux==$release" \
        "pytest==$PYTEST_VERSION" || fail "cannot install openseespy $release (or pytest) from PyPI into $venv"
    "$venv/bin/python" - "$release" <<'EOF' || fail "openseespy $release is installed in $venv but cannot be imported (see the error above)"
import importlib.metadata as m, sys
for d in ("openseespy", "openseespylinux"):
    v = m.version(d)
    assert v == sys.argv[1], f"{d} {v} installed, {sys.argv[1]} expected"
import openseespy.opensees as ops
print("openseespy", m.version("openseespy"), "openseespylinux", m.version("openseespylinux"),
      "OpenSees", ops.version())
EOF
}

# Installs the wheel $2 into the virtualenv $1 (without touching its openseespy).
install_wheel() {
    "$1/bin/python" -m pip install -q --force-reinstall --no-deps "$2" \
        || fail "installing $2 into $1 failed"
}

# Runs the pytest suite in the virtualenv $1 with the remaining arguments.
run_pytest() {
    local venv="$1"
    shift
    LRB_REPO_ROOT="$ROOT" "$venv/bin/python" -m pytest -p no:cacheprovider -q "$ROOT/ffi/opensees/tests" "$@"
}

# What every run needs before its virtualenvs: the system packages, the Rust artifacts and
# the wheel, built into WHEELS (a temporary directory removed on exit); sets WHEEL.
prepare_artifacts() {
    step "system packages"
    system_packages
    step "Rust artifacts (liblrb.so, lrb)"
    rust_artifacts
    step "build the lead-rubber-opensees wheel"
    WHEELS=$(mktemp -d)
    trap 'rm -rf "$WHEELS"' EXIT
    WHEEL=$(build_wheel "$WHEELS")
}
