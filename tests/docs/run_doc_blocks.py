#!/usr/bin/env python3
"""Runs the ```sh command blocks of the user-facing docs as written, the way a new user
on a fresh clone would: in the repository root, with a scratch home directory (so
``~/.local`` is a fresh install prefix) and a fresh virtualenv activated (for ``pip``).

Each file is one terminal session: its blocks run in order, one ``bash -e -o pipefail``
each, and the exported variables and the working directory of a block carry over to the
next. A block preceded by the comment ``<!-- ci: skip (reason) -->`` is not run (the
reason is printed). Any other block that exits non-zero fails the run.

usage: python3 tests/docs/run_doc_blocks.py [--list] [FILE.md ...]
       (default files: README.md docs/ffi.md docs/opensees.md docs/ida.md)
"""

from __future__ import annotations

import os
import re
import shlex
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
FILES = ("README.md", "docs/ffi.md", "docs/opensees.md", "docs/ida.md")
SKIP = re.compile(r"^<!--\s*ci:\s*skip\s*\((.+)\)\s*-->\s*$")


def blocks(path: Path):
    """The ```sh blocks of `path`: (first line number, text, skip reason or None)."""
    lines = path.read_text().splitlines()
    out, i = [], 0
    while i < len(lines):
        if lines[i].strip() == "```sh":
            start, body = i + 1, []
            i += 1
            while i < len(lines) and lines[i].strip() != "```":
                body.append(lines[i])
                i += 1
            prev = next((lines[j] for j in range(start - 2, -1, -1) if lines[j].strip()), "")
            m = SKIP.match(prev.strip())
            out.append((start + 1, "\n".join(body) + "\n", m.group(1) if m else None))
        i += 1
    return out


def environment(scratch: Path) -> dict[str, str]:
    """The user's environment with a scratch HOME; the toolchains that live under the real
    home (cargo, rustup, pyenv) and pip's download cache stay where they are."""
    env = dict(os.environ)
    real_home = Path(os.environ.get("HOME", "/root"))
    for var, sub in (("CARGO_HOME", ".cargo"), ("RUSTUP_HOME", ".rustup"),
                     ("PYENV_ROOT", ".pyenv")):
        if var not in env and (real_home / sub).exists():
            env[var] = str(real_home / sub)
    env.setdefault("PIP_CACHE_DIR", str(real_home / ".cache" / "pip"))
    home = scratch / "home"
    (home / ".local" / "bin").mkdir(parents=True)
    env["HOME"] = str(home)
    # What a fresh shell does not have (CARGO_TARGET_DIR stays: the build is reused).
    for var in ("LD_LIBRARY_PATH", "PKG_CONFIG_PATH", "LRB_GROUND_MOTIONS", "VIRTUAL_ENV"):
        env.pop(var, None)
    python = os.environ.get("PYTHON", sys.executable)
    venv = scratch / "venv"
    subprocess.run([python, "-m", "venv", str(venv)], check=True)
    env["VIRTUAL_ENV"] = str(venv)
    # ~/.local/bin as a login shell puts it on PATH when it exists; the venv activated.
    env["PATH"] = f"{venv / 'bin'}:{home / '.local' / 'bin'}:{env.get('PATH', '')}"
    return env


def run_file(doc: Path, env: dict[str, str], state: Path, ran: list, skipped: list) -> bool:
    state.write_text(f"cd {shlex.quote(str(ROOT))}\n")
    ok = True
    for line, text, reason in blocks(doc):
        where = f"{doc.relative_to(ROOT)}:{line}"
        if reason is not None:
            skipped.append((where, reason))
            print(f"-- skip {where}: {reason}", flush=True)
            continue
        print(f"-- run  {where}", flush=True)
        script = (f"set -eo pipefail\nsource {shlex.quote(str(state))}\n{text}"
                  f"\n{{ export -p; echo \"cd $(printf %q \"$PWD\")\"; }} > {shlex.quote(str(state))}\n")
        t0 = time.monotonic()
        r = subprocess.run(["bash", "-c", script], env=env, cwd=ROOT, stdin=subprocess.DEVNULL)
        dt = time.monotonic() - t0
        ran.append((where, dt, r.returncode))
        if r.returncode != 0:
            print(f"-- FAILED {where} (exit {r.returncode}, {dt:.1f} s):\n{text}", flush=True)
            ok = False
            break  # the later blocks of this file build on this one
        print(f"-- ok   {where} ({dt:.1f} s)", flush=True)
    return ok


def untracked() -> set[str]:
    """Untracked, not ignored files of the checkout (a doc block should write under out/)."""
    r = subprocess.run(["git", "status", "--porcelain", "--untracked-files=all"], cwd=ROOT,
                       capture_output=True, text=True)
    return {line[3:] for line in r.stdout.splitlines() if line.startswith("??")}


def main(argv: list[str]) -> int:
    files = [a for a in argv if not a.startswith("-")] or list(FILES)
    docs = [(ROOT / f).resolve() for f in files]
    if "--list" in argv:
        for d in docs:
            for line, text, reason in blocks(d):
                print(f"{d.relative_to(ROOT)}:{line}: {'skip (' + reason + ')' if reason else 'run'}")
        return 0
    ran, skipped, ok = [], [], True
    before = untracked()
    with tempfile.TemporaryDirectory(prefix="lrb-docs-") as tmp:
        scratch = Path(tmp)
        env = environment(scratch)
        for d in docs:
            ok = run_file(d, env, scratch / "state.sh", ran, skipped) and ok
    left = sorted(untracked() - before)
    if left:
        print(f"-- FAILED: the blocks left files in the checkout (write under out/): {left}")
        ok = False
    failed = [r for r in ran if r[2] != 0]
    print(f"== doc blocks ({sum(r[1] for r in ran):.0f} s); skipped ones are marked "
          "<!-- ci: skip (reason) --> in the docs:")
    for where, reason in skipped:
        print(f"   skipped {where}: {reason}")
    for where, dt, rc in failed:
        print(f"   FAILED  {where} (exit {rc})")
    print(f"docs: {len(ran) - len(failed)} passed, {len(failed)} failed, {len(skipped)} skipped")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
