"""The walk-through of docs/python.md runs as written: its ```python blocks, in order, in
one namespace, from the repository root. Blocks that use matplotlib are skipped (and
counted by pytest) when it is not installed."""

import importlib.util
import os
import re

import pytest

from conftest import REPO

BLOCKS = re.findall(r"```python\n(.*?)```", (REPO / "docs/python.md").read_text(), re.S)
NAMESPACE = {}


def test_the_walk_through_has_blocks():
    assert len(BLOCKS) >= 6


@pytest.mark.parametrize("i", range(len(BLOCKS)))
def test_walk_through_block_runs(i, monkeypatch):
    code = BLOCKS[i]
    if ("matplotlib" in code or "plt." in code) and importlib.util.find_spec("matplotlib") is None:
        pytest.skip("matplotlib not installed: figure block skipped")
    monkeypatch.chdir(REPO)
    exec(compile(code, f"docs/python.md block {i + 1}", "exec"), NAMESPACE)
    if "savefig" in code:
        for name in re.findall(r'"(\w+\.png)"', code):
            assert os.path.getsize(os.path.join(NAMESPACE["out"], name)) > 1000
