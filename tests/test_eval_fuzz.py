"""Seeded fuzz of `kindsl eval` over parameter values and state values (huge, tiny, NaN,
inf, negative): every run exits 0 with finite JSON, or 1/2 with a message, never a
traceback or a RuntimeWarning."""

from __future__ import annotations

import io
import json
import math
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest

from kindsl.algorithms.state import ALGORITHMS, FLOATING_ONLY
from kindsl.cli import main

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
FANCY = str(EXAMPLES / "fancy/fancy.kindsl")  # runtime parameters m1, ll
UR5 = str(EXAMPLES / "ur5/ur5.kindsl")
MASSLESS = str(Path(__file__).resolve().parent / "data/massless_leaf.kindsl")  # m2
NASTY = ["nan", "inf", "-inf", "1e400", "-1e400", "1e308", "-1e308", "1e200", "1e-320", "0",
         "-0", "-1", "-1e-300", "1e154", "2", "0.5", "NaN", "+inf", "1e", "", "0x10", "1_0"]
JSON_NASTY = [1e308, -1e308, 1e200, 1e154, -1e154, 1e-320, 0.0, -1.0, 1e30, 3.0,
              "NaN", "Infinity", "-Infinity"]  # the last three as the JSON text allows
ALGOS = [a for a in ALGORITHMS if a not in FLOATING_ONLY]


def _eval(monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str],
          args: list[str], text: str) -> tuple[int, str, str]:
    monkeypatch.setattr(sys, "stdin", io.StringIO(text))
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a RuntimeWarning fails the run
        rc = main(["eval", *args])
    out, err = capsys.readouterr()
    return rc, out, err


def _assert_clean(rc: int, out: str, err: str, what: str) -> None:
    assert "Traceback" not in err, what
    if rc == 0:
        numbers = _numbers(json.loads(out))  # NaN or Infinity would parse, then fail here
        assert all(math.isfinite(x) for x in numbers), what
    else:
        assert rc in (1, 2) and out == "" and "error" in err, (what, rc, err)


def _numbers(x: object) -> list[float]:
    if isinstance(x, dict):
        return [v for k in x.values() for v in _numbers(k)]
    if isinstance(x, list):
        return [v for k in x for v in _numbers(k)]
    return [float(x)] if isinstance(x, int | float) and not isinstance(x, bool) else []


def _state(rng: np.random.Generator, n: int) -> str:
    st = {k: rng.normal(size=n).tolist() for k in ("q", "qd", "qdd", "tau")}
    text = {k: [json.dumps(x) for x in v] for k, v in st.items()}
    for _ in range(int(rng.integers(1, 4))):  # a few entries made hostile
        key = ("q", "qd", "qdd", "tau")[int(rng.integers(4))]
        bad = JSON_NASTY[int(rng.integers(len(JSON_NASTY)))]
        text[key][int(rng.integers(n))] = bad if isinstance(bad, str) else repr(bad)
    return "{" + ", ".join(f'"{k}": [{", ".join(v)}]' for k, v in text.items()) + "}"


def test_fuzz_parameters(monkeypatch: pytest.MonkeyPatch,
                         capsys: pytest.CaptureFixture[str]) -> None:
    rng = np.random.default_rng(15)
    for _ in range(60):
        model, names = ((FANCY, ("m1", "ll")), (MASSLESS, ("m2",)))[int(rng.integers(2))]
        n = 5 if model == FANCY else 3
        params = [f"--param={nm}={NASTY[int(rng.integers(len(NASTY)))]}" for nm in names
                  if rng.random() < 0.8]
        algo = ALGOS[int(rng.integers(len(ALGOS)))]
        state = {"q": rng.normal(size=n).tolist(), "qd": rng.normal(size=n).tolist(),
                 "qdd": rng.normal(size=n).tolist(), "tau": rng.normal(size=n).tolist(),
                 "frames": ["fr_base0" if model == FANCY else "fr_base",
                            "fr_link5" if model == FANCY else "fr_tip"]}
        args = [model, "--algo", algo, *params]
        rc, out, err = _eval(monkeypatch, capsys, args, json.dumps(state))
        _assert_clean(rc, out, err, " ".join(args))


def test_fuzz_state_values(monkeypatch: pytest.MonkeyPatch,
                           capsys: pytest.CaptureFixture[str]) -> None:
    rng = np.random.default_rng(4)
    for k in range(80):
        algo = ALGOS[int(rng.integers(len(ALGOS)))]
        backend = "c" if k % 40 == 0 else "reference"  # a few through generated code
        text = _state(rng, 6)
        if algo in ("transform", "jacobian"):
            text = text[:-1] + ', "frames": ["fr_base", "fr_wrist_3"]}'
        args = [UR5, "--algo", algo, "--backend", backend]
        rc, out, err = _eval(monkeypatch, capsys, args, text)
        _assert_clean(rc, out, err, f"{' '.join(args)} <<< {text}")
