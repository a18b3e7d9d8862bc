#!/usr/bin/env python3
"""Prints the vtable slots of OpenSees classes in a shared library, and compares a host
library's binary layout with the layouts the shim knows (maintainer tool for adding an
openseespy release; docs/opensees.md, "Adding an openseespy release").

    # which known layout does this opensees.so have? (exit 0: one matches, 1: none)
    python ffi/opensees/tools/dump_vtable.py --match .venv/lib/python3*/site-packages/openseespylinux/opensees.so
    python ffi/opensees/tools/dump_vtable.py --match --installed     # this interpreter's openseespylinux

    # the layout record of a library, in the form of LAYOUTS in lead_rubber_opensees/_layouts.py
    python ffi/opensees/tools/dump_vtable.py --layout SO

    # every slot of some vtables (default _ZTV7Element _ZTV11TwoNodeLink)
    python ffi/opensees/tools/dump_vtable.py SO [_ZTV7Element _ZTV11TwoNodeLink ...]

It reads the ELF file itself (64-bit little-endian x86-64; no readelf needed, about a
second for the 170 MB openseespylinux library): the symbol tables (.dynsym, and .symtab
when present) for the vtables and the functions, and the dynamic relocations (.rela.dyn):
the words of a vtable in a shared object are relocations, R_X86_64_RELATIVE to a function
address or R_X86_64_64 to a symbol; words without a relocation are constants (the
offset-to-top, or 0 where an abstract class's vtable has no destructor). Slot 0 is the
first virtual function (after offset-to-top and typeinfo). Names are demangled with
c++filt (binutils), which --layout and --match require.

The layout record is the host's Element vtable, entry by entry: its primary table (the
virtual functions of TaggedObject, DomainComponent and Element, in the host's slot order)
and its MovableObject secondary table. It is what the shim's declarations
(src/ops_min_abi.h) must reproduce; the data layout (class sizes, member offsets) is not
in it and is probed by the runtime ABI guard.
"""

from __future__ import annotations

import argparse
import importlib.util
import mmap
import re
import shutil
import signal
import struct
import subprocess
import sys
from pathlib import Path

R_X86_64_64 = 1
R_X86_64_RELATIVE = 8
LAYOUT_TABLE = "_ZTV7Element"
DEFAULT_TABLES = ("_ZTV7Element", "_ZTV11TwoNodeLink")
LAYOUTS_PY = Path(__file__).resolve().parents[1] / "lead_rubber_opensees" / "_layouts.py"


class Elf:
    """The parts of an ELF64 x86-64 shared object this tool needs."""

    def __init__(self, path: str | Path):
        self.path = str(path)
        with open(path, "rb") as f:
            self.data = mmap.mmap(f.fileno(), 0, access=mmap.ACCESS_READ)
        d = self.data
        if d[:4] != b"\x7fELF" or d[4] != 2 or d[5] != 1:
            raise ValueError(f"{path}: not a 64-bit little-endian ELF file")
        (e_machine,) = struct.unpack_from("<H", d, 18)
        if e_machine != 62:
            raise ValueError(f"{path}: not an x86-64 ELF file (e_machine {e_machine})")
        e_shoff, = struct.unpack_from("<Q", d, 0x28)
        e_shentsize, e_shnum, e_shstrndx = struct.unpack_from("<HHH", d, 0x3A)
        self.sections = []
        for i in range(e_shnum):
            (name, typ, flags, addr, off, size, link, info, align,
             entsize) = struct.unpack_from("<IIQQQQIIQQ", d, e_shoff + i * e_shentsize)
            self.sections.append(dict(name=name, type=typ, addr=addr, off=off, size=size,
                                      link=link, entsize=entsize))
        shstr = self.sections[e_shstrndx]
        for s in self.sections:
            s["name"] = self._cstr(shstr["off"] + s["name"])
        self.symbols: dict[str, tuple[int, int]] = {}  # name -> (address, size)
        self.functions: dict[int, str] = {}            # address -> first name seen
        dynsym_names: list[str] = []
        for sec_name in (".dynsym", ".symtab"):
            sec = self.section(sec_name)
            if sec is None:
                continue
            strtab = self.sections[sec["link"]]
            names = []
            for off in range(sec["off"], sec["off"] + sec["size"], 24):
                st_name, st_info, _other, st_shndx, st_value, st_size = struct.unpack_from(
                    "<IBBHQQ", d, off)
                name = self._cstr(strtab["off"] + st_name) if st_name else ""
                names.append(name)
                if not name or st_shndx == 0:
                    continue
                self.symbols.setdefault(name, (st_value, st_size))
                if st_info & 0xF in (1, 2) and st_value:  # STT_OBJECT (typeinfo), STT_FUNC
                    self.functions.setdefault(st_value, name)
            if sec_name == ".dynsym":
                dynsym_names = names
        self.relocs: dict[int, str] = {}  # address -> what the word points at
        for sec in self.sections:
            if sec["type"] != 4:  # SHT_RELA
                continue
            for r_offset, r_info, r_addend in struct.iter_unpack(
                    "<QQq", d[sec["off"]:sec["off"] + sec["size"]]):
                kind = r_info & 0xFFFFFFFF
                if kind == R_X86_64_RELATIVE:
                    self.relocs[r_offset] = self.functions.get(r_addend, f"?{r_addend:#x}")
                elif kind == R_X86_64_64:
                    sym = r_info >> 32
                    name = dynsym_names[sym] if sym < len(dynsym_names) else f"?sym{sym}"
                    self.relocs[r_offset] = name + (f"+{r_addend}" if r_addend else "")

    def _cstr(self, off: int) -> str:
        end = self.data.find(b"\0", off)
        return self.data[off:end].decode("utf-8", "replace")

    def section(self, name: str):
        return next((s for s in self.sections if s["name"] == name), None)

    def word(self, addr: int) -> int:
        """The 8 bytes stored in the file at virtual address `addr` (signed)."""
        for s in self.sections:
            if s["addr"] <= addr < s["addr"] + s["size"] and s["type"] != 8:  # not NOBITS
                (v,) = struct.unpack_from("<q", self.data, s["off"] + addr - s["addr"])
                return v
        return 0

    def vtable(self, name: str) -> list[str]:
        """The entries of vtable `name`: a symbol (mangled) or a constant ("0", "-16")."""
        if name not in self.symbols:
            raise KeyError(f"{self.path} has no symbol {name}")
        addr, size = self.symbols[name]
        return [self.relocs.get(addr + 8 * i, str(self.word(addr + 8 * i)))
                for i in range(size // 8)]


def demangle(names: list[str]) -> list[str]:
    """c++filt of each name (unchanged without c++filt)."""
    cxxfilt = shutil.which("c++filt")
    if cxxfilt is None or not names:
        return list(names)
    out = subprocess.run([cxxfilt], input="\n".join(names) + "\n", capture_output=True,
                         text=True, check=True).stdout.splitlines()
    return out if len(out) == len(names) else list(names)


def layout_of(so: str | Path) -> tuple[str, ...]:
    """The layout record of a host library: its Element vtable, demangled."""
    if shutil.which("c++filt") is None:
        raise SystemExit("c++filt (binutils) is needed to compare layouts")
    return tuple(demangle(Elf(so).vtable(LAYOUT_TABLE)))


def known_layouts() -> dict:
    """LAYOUTS of lead_rubber_opensees/_layouts.py (loaded by path: no openseespy needed)."""
    spec = importlib.util.spec_from_file_location("_lrbos_layouts", LAYOUTS_PY)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def installed_host() -> Path:
    """openseespylinux/opensees.so of this interpreter (found without importing it)."""
    spec = importlib.util.find_spec("openseespylinux")
    if spec is None or not spec.submodule_search_locations:
        raise SystemExit("openseespylinux is not installed for this interpreter")
    return Path(list(spec.submodule_search_locations)[0]) / "opensees.so"


def release_of(so: str | Path) -> str | None:
    """The openseespylinux version of an installed opensees.so (its dist-info beside the
    package), or None."""
    pkg = Path(so).resolve().parent
    for info in pkg.parent.glob(f"{pkg.name}-*.dist-info"):
        m = re.fullmatch(re.escape(pkg.name) + r"-(.+)\.dist-info", info.name)
        if m:
            return m.group(1)
    return None


def print_tables(so: str, names: list[str]) -> None:
    elf = Elf(so)
    for name in names:
        entries = elf.vtable(name)
        print(f"== {name}: {len(entries)} words")
        for i, pretty in enumerate(demangle(entries)):
            print(f"{i:4d}  slot {i - 2:3d}  {pretty}")


def print_layout(so: str) -> None:
    entries = layout_of(so)
    print(f"# {LAYOUT_TABLE} of {so}: {len(entries)} words")
    print("element_vtable=(")
    for e in entries:
        print(f"    {e!r},")
    print("),")


def same_layout(known: tuple[str, ...], entries: tuple[str, ...]) -> bool:
    """`entries` is the `known` record, a pure virtual slot holding 0 counting as
    __cxa_pure_virtual (the compiler references it weakly: an executable linked with
    -static-libstdc++, such as the CMake build of Tcl OpenSees, has 0 there)."""
    return len(known) == len(entries) and all(
        a == b or (a == "__cxa_pure_virtual" and b == "0") for a, b in zip(known, entries))


def match(so: str) -> int:
    mod = known_layouts()
    entries = layout_of(so)
    for name, layout in mod.LAYOUTS.items():
        if same_layout(tuple(layout.element_vtable), entries):
            releases = [v for v, lay in mod.RELEASES.items() if lay == name]
            print(f"{so}: layout {name!r} ({layout.summary}); releases with it: "
                  f"{', '.join(releases) or 'none yet'}")
            release = release_of(so)
            if release is not None and mod.RELEASES.get(release) == name:
                print(f"openseespylinux {release} is in RELEASES with this layout: supported.")
            elif release is not None:
                print(f"To support openseespylinux {release}, add \"{release}\": {name!r} to "
                      f"RELEASES in {LAYOUTS_PY}, then run ffi/opensees/test_all_versions.sh.")
            else:
                print("Not an installed openseespylinux release. An openseespylinux release "
                      f"with this layout is added as \"<version>\": {name!r} to RELEASES in "
                      f"{LAYOUTS_PY}; a Tcl OpenSees with it can load LeadRubber.so (built for "
                      f"layout {name!r}).")
            return 0
    print(f"{so}: its {LAYOUT_TABLE} ({len(entries)} words) matches no known layout.")
    for name, layout in mod.LAYOUTS.items():
        known = tuple(layout.element_vtable)
        print(f"-- differences from layout {name!r} ({len(known)} words): word, known, this")
        for i in range(max(len(known), len(entries))):
            a = known[i] if i < len(known) else "(none)"
            b = entries[i] if i < len(entries) else "(none)"
            if a != b:
                print(f"   {i:3d} (slot {i - 2:3d})  {a}  |  {b}")
    print("A new layout needs its own declarations in src/ops_min_abi.h (a new LRBOS_LAYOUT), "
          "a LAYOUTS entry (--layout prints its element_vtable) and the release in RELEASES.")
    return 1


def main(argv=None) -> int:
    signal.signal(signal.SIGPIPE, signal.SIG_DFL)  # `| head` ends the output quietly
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("so", nargs="?", help="the host library (openseespylinux/opensees.so)")
    ap.add_argument("tables", nargs="*", help="vtable symbols to print (default: "
                    + " ".join(DEFAULT_TABLES) + ")")
    ap.add_argument("--installed", action="store_true",
                    help="the opensees.so of this interpreter's openseespylinux")
    ap.add_argument("--layout", action="store_true", help="print the layout record")
    ap.add_argument("--match", action="store_true",
                    help="name the known layout the library has (exit 1 if none)")
    args = ap.parse_args(argv)
    if args.installed:
        if args.so:
            args.tables.insert(0, args.so)
        args.so = str(installed_host())
    if not args.so:
        ap.error("give the library or --installed")
    if args.match:
        return match(args.so)
    if args.layout:
        print_layout(args.so)
        return 0
    print_tables(args.so, args.tables or list(DEFAULT_TABLES))
    return 0


if __name__ == "__main__":
    sys.exit(main())
