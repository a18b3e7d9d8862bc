"""pytest configuration of the OpenSees tests (run by ffi/opensees/ci.sh).

A missing or unimportable openseespy, or a shim that does not load or whose ABI guard
refuses, makes the whole run fail (collection error), never skip.
"""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))

try:
    import openseespy.opensees as ops  # noqa: E402,F401
except Exception as e:  # pragma: no cover - the failure is the message
    raise RuntimeError(
        "the OpenSees tests need a supported openseespy importable (ffi/opensees/ci.sh "
        f"installs one): {e}"
    ) from e

import lead_rubber_opensees as lro  # noqa: E402

lro.library()  # loads the shim and runs the ABI guard: errors fail the run here
lro.set_warnings(False)  # failed trials are provoked on purpose in some tests


@pytest.fixture(autouse=True)
def _clean_domain():
    """Every test starts and ends with an empty domain."""
    ops.wipe()
    yield
    ops.wipe()
