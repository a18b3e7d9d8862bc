#!/usr/bin/env bash
# Can a Tcl OpenSees from PyPI host LeadRubber.so? The evidence behind docs/opensees.md,
# "Tcl OpenSees", for the `opensees` package (xara, a Tcl-driven OpenSees run through
# Python's tkinter; `python -m opensees script.tcl`):
#
#   ffi/opensees/tools/check_tcl_opensees.sh [VERSION ...]   (default: 0.1.27 0.1.32)
#
# For each version it installs opensees==VERSION (without its dependencies, which the Tcl
# path does not need, plus numpy) into /tmp/lrb-tcl-opensees-VERSION and reports:
#  1. whether `element Foo` goes through the package loader: LD_DEBUG=libs shows a search
#     for Foo.so;
#  2. whether its Element vtable is a layout we know (dump_vtable.py --match);
#  3. which host symbols LeadRubber.so needs that its libOpenSeesRT.so does not define;
#  4. what `element LeadRubber ...` does with LeadRubber.so on LD_LIBRARY_PATH.
# Needs LeadRubber.so: from an installed lead_rubber_opensees (PYTHON, default .venv's) or
# built here with build_backend/lrbos_backend.py --tcl.
set -uo pipefail
ROOT="$(cd "$(dirname "$0")/../../.." && pwd)"
PY="${PYTHON:-$ROOT/.venv/bin/python}"
versions=("$@")
((${#versions[@]})) || versions=(0.1.27 0.1.32)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

tcl_lib=$("$PY" -c "import lead_rubber_opensees as l; print(l.tcl_library())" 2>/dev/null) || {
    mkdir -p "$work/tcl"
    tcl_lib=$(python3 "$ROOT/ffi/opensees/build_backend/lrbos_backend.py" --tcl "$work/tcl" 2>/dev/null | tail -n 1)
}
[ -f "$tcl_lib" ] || { echo "no LeadRubber.so (install lead_rubber_opensees or build it)"; exit 1; }
echo "LeadRubber.so: $tcl_lib"

cat >"$work/foo.tcl" <<'EOF'
model basic -ndm 2 -ndf 3
node 1 0 0
node 2 0 117
element Foo 1 1 2
EOF
cat >"$work/lrb.tcl" <<'EOF'
model basic -ndm 2 -ndf 3
node 1 0 0
node 2 0 117
element LeadRubber 1 1 2 -preset thesis-lrb
puts "element added: [getEleTags]"
EOF

for v in "${versions[@]}"; do
    echo
    echo "======== opensees $v"
    venv="/tmp/lrb-tcl-opensees-$v"
    [ -x "$venv/bin/python" ] || python3 -m venv "$venv"
    "$venv/bin/python" -m pip install -q --no-deps "opensees==$v" 2>/dev/null && "$venv/bin/python" -m pip install -q numpy \
        || { echo "cannot install opensees==$v"; continue; }
    rt=$("$venv/bin/python" -c "import opensees, pathlib; print(pathlib.Path(opensees.__file__).parent / 'libOpenSeesRT.so')")
    echo "-- 1. element Foo (the package loader?)"
    (cd "$work" && LD_DEBUG=libs "$venv/bin/python" -m opensees foo.tcl 2>&1) \
        | grep -E "checking library|not known|find library=Foo.so" | sort -u | head -4
    echo "-- 2. its Element vtable"
    python3 "$ROOT/ffi/opensees/tools/dump_vtable.py" --match "$rt" >"$work/match"
    head -n 8 "$work/match"
    echo "-- 3. host symbols LeadRubber.so needs that libOpenSeesRT.so lacks"
    nm -D --undefined-only "$tcl_lib" | awk '{print $2}' | grep -vE '@|^lrb_|^_ITM|^__gmon' | sort >"$work/need"
    nm -D --defined-only "$rt" | awk '{print $3}' | sort >"$work/have"
    comm -23 "$work/need" "$work/have" | c++filt | sed 's/^/   /'
    echo "-- 4. element LeadRubber with LeadRubber.so on LD_LIBRARY_PATH"
    (cd "$work" && LD_LIBRARY_PATH="$(dirname "$tcl_lib")" "$venv/bin/python" -m opensees lrb.tcl 2>&1) | head -4
    (cd "$work" && LD_LIBRARY_PATH="$(dirname "$tcl_lib")" "$venv/bin/python" - <<'EOF' 2>&1
import ctypes
import opensees.tcl as t
t.Interpreter()  # loads libOpenSeesRT.so into Tcl, as `python -m opensees` does
try:
    ctypes.CDLL("LeadRubber.so", mode=2)  # RTLD_NOW, as getLibraryFunction
    print("   dlopen(LeadRubber.so): loaded")
except OSError as e:
    print(f"   dlopen(LeadRubber.so) after the interpreter is up: {e}")
EOF
    )
done
