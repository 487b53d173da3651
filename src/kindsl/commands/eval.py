"""`kindsl eval MODEL --algo ALGO`: a JSON state on stdin, the JSON result on stdout."""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

BACKENDS = ("reference", "c", "cpp")


def register(subparsers: Any) -> None:
    from kindsl.algorithms import reference
    from kindsl.algorithms.state import ALGORITHMS
    from kindsl.commands._options import add_model_options

    p = subparsers.add_parser(
        "eval", help="evaluate dynamics on a JSON state (stdin) and print JSON",
        description="Read a JSON state on stdin (q, qd, qdd, tau, gravity, base_velocity, "
                    "base_acceleration, frames) and write the algorithm's result as JSON.",
        epilog=(reference.__doc__ or "").split("\n\n", 1)[-1],
        formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("model", help=".kindsl or .urdf file")
    add_model_options(p)
    p.add_argument("--algo", required=True, choices=ALGORITHMS)
    p.add_argument("--param", action="append", default=[], metavar="NAME=VALUE",
                   help="a runtime parameter's value (repeatable)")
    p.add_argument("--backend", choices=BACKENDS, default="reference",
                   help="who computes the numbers (default: the NumPy reference)")
    p.add_argument("--indent", type=int, default=None, help="pretty-print the JSON")
    p.set_defaults(func=run)


def _error(msg: str) -> int:
    print(f"kindsl eval: error: {msg}", file=sys.stderr)
    return 2


def parse_params(items: list[str]) -> dict[str, float]:
    """NAME=VALUE strings -> {name: float}; ValueError with a message."""
    out: dict[str, float] = {}
    for item in items:
        name, sep, value = item.partition("=")
        if not sep or not name.strip():
            raise ValueError(f"--param '{item}': expected NAME=VALUE")
        try:
            out[name.strip()] = float(value)
        except ValueError:
            raise ValueError(f"--param '{item}': '{value}' is not a number") from None
    return out


def _read_state() -> Any:
    """The JSON state on stdin; ValueError with a located message."""
    from kindsl.io.json_input import load_json

    try:
        text = sys.stdin.read()
    except UnicodeDecodeError as e:
        raise ValueError(f"<stdin>: not UTF-8 text (byte 0x{e.object[e.start]:02x})") from None
    return load_json(text, "<stdin>")


def run(args: argparse.Namespace) -> int:
    from kindsl.algorithms import StateError, evaluate
    from kindsl.algorithms.guards import NonFiniteResult
    from kindsl.commands._options import load_options_from_args
    from kindsl.loader import load

    try:
        params = parse_params(args.param)
    except ValueError as e:
        return _error(str(e))
    try:
        inputs = _read_state()
    except ValueError as e:
        return _error(str(e))
    options = load_options_from_args(args)
    robot = load(args.model, options)  # KindslError: the CLI reports it
    allow = options.allow_nonphysical
    try:
        if args.backend == "reference":
            result: dict[str, Any] | None = evaluate(robot, args.algo, inputs, params,
                                                     allow_nonphysical=allow)
        else:
            result = _backend(robot, args.algo, inputs, params, args.backend, allow)
        if result is None:
            return _error(f"backend '{args.backend}' not available")
    except NonFiniteResult as e:  # the input's values, not its form: exit 1
        print(f"kindsl eval: error: {e}", file=sys.stderr)
        return 1
    except StateError as e:
        return _error(str(e))
    json.dump(result, sys.stdout, indent=args.indent)
    sys.stdout.write("\n")
    return 0


def _backend(robot: Any, algo: str, inputs: Any, params: dict[str, float],
             backend: str, allow_nonphysical: bool) -> dict[str, Any] | None:
    try:
        from kindsl.backends.runner import evaluate as backend_evaluate
    except ImportError:
        return None
    result: dict[str, Any] = backend_evaluate(robot, algo, inputs, params, backend,
                                              allow_nonphysical=allow_nonphysical)
    return result
