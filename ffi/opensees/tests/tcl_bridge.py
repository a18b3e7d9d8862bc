"""Runs a Tcl OpenSees script in Python's Tcl interpreter (tkinter) with openseespy's
OpenSees behind its commands, and Tcl OpenSees's package loader emulated for unknown
element types (test stand-in for Tcl OpenSees, which is not runnable here with our ABI:
docs/opensees.md, "Tcl OpenSees"):

    LD_LIBRARY_PATH=<dir of LeadRubber.so> python tcl_bridge.py SCRIPT.tcl [args...]

Every OpenSees command of the script (`model`, `node`, `element`, `analyze`,
`eleResponse`, ...) calls the openseespy function of the same name, its words turned into
numbers where they are numbers; `pattern ... {body}` runs its body after making the
pattern, as Tcl OpenSees does. `element TYPE ...` first tries openseespy's built-in
types; an unknown TYPE is resolved as Tcl OpenSees's getLibraryFunction
(SRC/api/packages.cpp) does: dlopen("TYPE.so", RTLD_NOW) -- found on LD_LIBRARY_PATH --
then OPS_TYPE() with the words after the type as the current input of the host's
elementAPI (OPS_GetNumRemainingInputArgs, OPS_GetString: openseespy's own, left on those
words by its failed `element` call), and the returned Element is added to the domain
(Domain::addElement). A NULL return is a Tcl error, as in Tcl OpenSees. The package
library binds to openseespy's opensees.so, which is put in the global scope for it (the
Tcl OpenSees executable exports its symbols the same way).
"""

from __future__ import annotations

import ctypes
import os
import re
import sys
import tkinter

import openseespy.opensees as ops
import openseespylinux.opensees as host

COMMANDS = (
    "wipe", "model", "node", "fix", "mass", "element", "timeSeries", "pattern", "load",
    "sp", "system", "numberer", "constraints", "test", "algorithm", "integrator",
    "analysis", "analyze", "loadConst", "eleResponse", "nodeDisp", "eleType", "getEleTags",
    "rayleigh", "eigen", "remove", "reset", "printModel", "getTime", "setTime",
)
_NUMBER = re.compile(r"^[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$")

_host = ctypes.CDLL(host.__file__, mode=ctypes.RTLD_GLOBAL)  # global scope, as -rdynamic
_host._Z14ops_getdomain_v.restype = ctypes.c_void_p
_add_element = _host._ZN6Domain10addElementEP7Element
_add_element.restype = ctypes.c_bool
_add_element.argtypes = [ctypes.c_void_p, ctypes.c_void_p]
_packages: dict[str, ctypes._CFuncPtr] = {}


class TclCommandError(Exception):
    pass


def _value(word: str):
    if _NUMBER.match(word):
        return int(word) if re.match(r"^[+-]?\d+$", word) else float(word)
    return word


def _result(value) -> str:
    if value is None:
        return ""
    if isinstance(value, (list, tuple)):
        return " ".join(_result(v) for v in value)
    return repr(value) if isinstance(value, float) else str(value)


def _package_element(words: tuple[str, ...]) -> None:
    """Tcl OpenSees's path for an element type it does not know."""
    kind = words[0]
    if kind not in _packages:
        try:
            lib = ctypes.CDLL(f"{kind}.so", mode=os.RTLD_NOW)
            func = getattr(lib, f"OPS_{kind}")
        except (OSError, AttributeError) as e:
            raise TclCommandError(f"element of type {kind} not known ({e})") from e
        func.restype = ctypes.c_void_p
        func.argtypes = []
        _packages[kind] = func
    strings = tuple(words)  # kept alive: openseespy's input points into this tuple
    try:
        ops.element(*strings)  # an unknown type: leaves the input on the words after it
    except Exception:
        pass
    else:
        return
    ele = _packages[kind]()
    if not ele:
        raise TclCommandError(f"element {' '.join(words)}: the package returned no element")
    if not _add_element(_host._Z14ops_getdomain_v(), ele):
        raise TclCommandError(f"element {' '.join(words)}: the domain refused it")


def _command(name: str, tcl):
    def run(*words):
        try:
            if name == "pattern" and len(words) > 3 and re.search(r"\s", words[-1]):
                # pattern Plain $tag $tsTag {body}: the body is a script run in the pattern
                ops.pattern(*(_value(w) for w in words[:-1]))
                tcl.eval(words[-1])
                return ""
            if name == "element":
                try:
                    return _result(ops.element(*(_value(w) for w in words)))
                except Exception:
                    _package_element(words)
                    return ""
            return _result(getattr(ops, name)(*(_value(w) for w in words)))
        except TclCommandError as e:
            print(f"ERROR {e}", file=sys.stderr)  # tkinter does not pass the message on
            raise
        except Exception as e:
            print(f"ERROR {name} {' '.join(words)}: {e}", file=sys.stderr)
            raise TclCommandError(f"{name} {' '.join(words)}: {e}") from e
    return run


def run_script(path: str, args: list[str]) -> None:
    tcl = tkinter.Tcl()
    for name in COMMANDS:
        tcl.createcommand(name, _command(name, tcl))
    tcl.setvar("argv0", path)
    tcl.setvar("argc", str(len(args)))
    tcl.eval("set argv {}")
    for a in args:
        tcl.eval(f"lappend argv {{{a}}}")
    try:
        tcl.evalfile(path)
    except tkinter.TclError as e:
        print(f"Tcl error: {e}\n{tcl.getvar('errorInfo')}", file=sys.stderr)
        sys.exit(1)


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    run_script(sys.argv[1], sys.argv[2:])
