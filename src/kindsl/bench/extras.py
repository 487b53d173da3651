"""What the benchmark needs beyond kindsl's own dependencies: the `bench` extra
(`pip install 'kindsl[bench]'`, pyproject.toml), checked before a run starts so
that a plain install gets a sentence, not a ModuleNotFoundError."""

from __future__ import annotations

import importlib.util
from collections.abc import Iterable

# Pinocchio's Python (PyPI pin), which brings cmeel: the prefix of its headers.
NEEDED = ("pinocchio", "cmeel")
INSTALL = "pip install 'kindsl[bench]'"


def missing_extra(modules: Iterable[str] = NEEDED) -> str:
    """'' when every module imports, else the error sentence that names the extra."""
    missing = [m for m in modules if importlib.util.find_spec(m) is None]
    if not missing:
        return ""
    return (f"the benchmark needs the Python module{'s' if len(missing) > 1 else ''} "
            f"{', '.join(missing)}, of kindsl's bench extra: {INSTALL}")
