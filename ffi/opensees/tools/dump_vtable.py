#!/usr/bin/env python3
"""Prints the vtable slots of OpenSees classes in a shared library (maintainer tool, for
checking src/ops_min_abi.h against a new openseespy wheel before bumping the pin):

    python ffi/opensees/tools/dump_vtable.py .venv/lib/python3*/site-packages/openseespylinux/opensees.so \\
        _ZTV7Element _ZTV11TwoNodeLink

It reads the symbol table and the dynamic relocations with binutils' readelf (the entries
of a vtable in a shared object are relocations: R_X86_64_RELATIVE to a function address,
or R_X86_64_64 to a symbol) and names every slot; slot 0 is the first virtual function
(after offset-to-top and typeinfo). Demangles with c++filt when available.
"""

import re
import shutil
import subprocess
import sys


def main(so, names):
    syms, funcs = {}, {}
    for line in subprocess.run(["readelf", "-sW", so], capture_output=True, text=True,
                               check=True).stdout.splitlines():
        p = line.split()
        if len(p) >= 8 and p[0].endswith(":"):
            try:
                addr = int(p[1], 16)
                size = int(p[2], 0)
            except ValueError:
                continue
            syms.setdefault(p[7], (addr, size))
            if p[3] == "FUNC" and addr:
                funcs.setdefault(addr, p[7])
    rel = {}
    for line in subprocess.run(["readelf", "-rW", so], capture_output=True, text=True,
                               check=True).stdout.splitlines():
        p = line.split()
        if len(p) >= 4 and re.fullmatch(r"[0-9a-f]{16}", p[0]):
            if p[2] == "R_X86_64_RELATIVE":
                rel[int(p[0], 16)] = funcs.get(int(p[3], 16), f"?{p[3]}")
            elif p[2] == "R_X86_64_64":
                rel[int(p[0], 16)] = p[4].split("@")[0]
    demangle = shutil.which("c++filt")
    for name in names:
        addr, size = syms[name]
        print(f"== {name}: {size // 8} words")
        for i in range(size // 8):
            entry = rel.get(addr + 8 * i, "(constant)")
            pretty = entry
            if demangle and entry.startswith("_Z"):
                pretty = subprocess.run([demangle, entry], capture_output=True,
                                        text=True).stdout.strip()
            print(f"{i:4d}  slot {i - 2:3d}  {pretty}")


if __name__ == "__main__":
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2:])
