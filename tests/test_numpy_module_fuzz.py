"""Seeded fuzz of the pure-NumPy module's calls: every function, one state and a batch of
two, with inputs holding inf, NaN or values whose products overflow. One state gives a
finite result or NonFiniteResultError / SingularInertiaError; a batch returns or raises
SingularInertiaError; never another exception, never a RuntimeWarning."""

from __future__ import annotations

import warnings
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import kindsl
from kindsl.codegen.functions import build_functions

ROOT = Path(__file__).resolve().parents[1]
HOSTILE = (0.0, -2.5, 1e154, -1e200, 1e308, np.inf, -np.inf, np.nan)


def _calls(mod: Any, fn: Any, args: dict[str, np.ndarray]) -> list[str]:
    """What went wrong calling fn on one state and on a batch of two (nothing: [])."""
    wrong = []
    for batch in (False, True):
        given = {k: np.stack([v, v]) if batch else v for k, v in args.items()}
        try:
            result = fn(**given)
        except (mod.NonFiniteResultError, mod.SingularInertiaError):
            continue
        except Exception as e:  # any other is the bug this looks for
            wrong.append(f"{fn.__name__}(batch={batch}): {type(e).__name__}: {e}")
            continue
        results = result if isinstance(result, tuple) else (result,)
        if not batch and not all(np.isfinite(r).all() for r in results):
            wrong.append(f"{fn.__name__}: a non-finite result returned")
    return wrong


@pytest.mark.parametrize("model", ["tests/data/massless_leaf.kindsl",
                                   "examples/fancy/fancy.kindsl"])
def test_numpy_module_on_hostile_states(model: str, tmp_path: Path) -> None:
    robot = kindsl.load(ROOT / model)
    mod: Any = kindsl.compile(robot, defaults=False, backend="python", cache=tmp_path)
    rng = np.random.default_rng(20240515)
    wrong: list[str] = []
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for f in build_functions(robot, ()):
            for _ in range(12):
                args = {}
                for a in f.inputs:
                    x = rng.normal(size=a.size)
                    if a.kind == "params":
                        x = np.abs(x) + 0.5  # physical; parameters' own checks are eval's
                    if rng.random() < 0.7:
                        x[rng.integers(a.size)] = HOSTILE[rng.integers(len(HOSTILE))]
                    args[a.name] = x
                wrong += _calls(mod, getattr(mod, f.ident), args)
    assert not wrong, "\n".join(wrong[:10])
