"""Seeded fuzz of the JSON state that `kindsl eval` reads: a valid state, mutated
(truncated, nested, huge numbers, wrong types and lengths, odd strings), run through
kindsl.cli.main. Exit 0 with finite JSON, or exit 2 with `kindsl eval: error:`; never
an exception."""

from __future__ import annotations

import io
import json
import math
import re
import sys
from pathlib import Path
from typing import Any

import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from kindsl.algorithms.state import ALGORITHMS
from kindsl.cli import main

MODEL = """Robot R {
RobotBase b { children { l1 via j1 } }
link l1 { id = 1 inertia_params { mass = 1.0 CoM = (0.1, 0.0, 0.0)
  Ix = 0.1 Iy = 0.2 Iz = 0.2 Ixy = 0.0 Ixz = 0.0 Iyz = 0.0 } children { l2 via j2 } }
link l2 { id = 2 inertia_params { mass = 0.5 CoM = (0.0, 0.0, 0.2)
  Ix = 0.1 Iy = 0.1 Iz = 0.05 Ixy = 0.0 Ixz = 0.0 Iyz = 0.0 } children {}
  frames { tip { translation = (0.0, 0.0, 0.4) rotation = (0.0, 0.0, 0.0) } } }
r_joint j1 { ref_frame { translation = (0.0, 0.0, 0.1) rotation = (0.0, 0.0, 0.0) } }
p_joint j2 { ref_frame { translation = (0.3, 0.0, 0.0) rotation = (PI/2.0, 0.0, 0.0) } }
}
"""
VALID: dict[str, Any] = {"q": [0.3, 0.1], "qd": [0.5, -0.2], "qdd": [1.0, 0.0],
                         "tau": [0.2, 0.1], "gravity": [0.0, 0.0, -9.81],
                         "frames": ["fr_b", "tip"], "f_ext": {"l2": [0.0] * 6}}
# Numbers a double cannot hold, and numbers the dynamics take (large only for q).
NUMBER = re.compile(r"-?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?")
HUGE = ["1" * 400, "-" + "9" * 5000, "1e400", "-1e309", "NaN", "Infinity", "-Infinity"]
ODD = [None, True, "x", "[[[[", '"', "\\", "\u00e9\u2028", {}, [], [[0.0]], 1e-320, -0.0]


@st.composite
def mutated(draw: st.DrawFn) -> str:
    state = json.loads(json.dumps(VALID))
    for _ in range(draw(st.integers(1, 3))):
        key = draw(st.sampled_from([*sorted(state), "unknown"]))
        kind = draw(st.sampled_from(["type", "length", "number", "drop", "nest"]))
        old = state.get(key)
        if kind == "drop":
            state.pop(key, None)
        elif kind == "type":
            state[key] = draw(st.sampled_from(ODD))
        elif kind == "length" and isinstance(old, list):
            state[key] = old[:draw(st.integers(0, len(old)))] + [0.0] * draw(st.integers(0, 3))
        elif kind == "number" and isinstance(old, list) and old:
            k = draw(st.integers(0, len(old) - 1))
            big = 1e300 if key == "q" else 1e6
            old[k] = draw(st.one_of(st.floats(-big, big), st.integers(-10**6, 10**6)))
        elif kind == "nest":
            n = draw(st.integers(1, 70))
            state[key] = json.loads("[" * n + "0" + "]" * n)
    return _text_mutation(draw, json.dumps(state))


def _text_mutation(draw: st.DrawFn, text: str) -> str:
    kind = draw(st.sampled_from(["none", "truncate", "number", "number", "nest", "nest",
                                 "bytes"]))
    if kind == "truncate":
        return text[:draw(st.integers(0, len(text)))]
    if kind == "number":
        m = draw(st.sampled_from(list(NUMBER.finditer(text))))
        return text[:m.start()] + draw(st.sampled_from(HUGE)) + text[m.end():]
    if kind == "nest":
        n = draw(st.sampled_from([100000, 1000, 65, 63, 1]))
        at = draw(st.integers(0, len(text)))
        return text[:at] + "[" * n + text[at:at + 1] + "]" * draw(st.sampled_from([0, n]))
    if kind == "bytes":
        at = draw(st.integers(0, len(text)))
        return text[:at] + draw(st.text(max_size=4)) + text[at:]
    return text


@pytest.fixture(scope="module")
def model_path(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("fuzz") / "two.kindsl"
    path.write_text(MODEL)
    return path


def _finite(out: str) -> bool:
    def no_constant(name: str) -> float:
        raise AssertionError(f"{name} in the output")
    values = [json.loads(out, parse_constant=no_constant)]
    while values:
        v = values.pop()
        if isinstance(v, dict):
            values.extend(v.values())
        elif isinstance(v, list):
            values.extend(v)
        elif isinstance(v, float) and not math.isfinite(v):
            return False
    return True


@settings(max_examples=120, deadline=None, derandomize=True, database=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(text=mutated(), algo=st.sampled_from(ALGORITHMS))
def test_mutated_states_give_json_or_a_clean_error(
        text: str, algo: str, model_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.setattr(sys, "stdin", io.StringIO(text))
    rc = main(["eval", str(model_path), "--algo", algo])
    out, err = capsys.readouterr()
    event("exit 0" if rc == 0 else "invalid JSON" if "invalid JSON" in err else "bad state")
    if rc == 0:
        assert err == "" and _finite(out), (text, out)
    else:
        assert rc == 2 and out == "" and err.startswith("kindsl eval: error: "), (text, err)
        assert err.count("\n") == 1
