"""kindsl: robot kinematics and dynamics described once, generated as fast code."""

from typing import TYPE_CHECKING

from kindsl._version import __version__
from kindsl.loader import LoadOptions, load

if TYPE_CHECKING:  # for type checkers; at run time these are imported on first use
    from kindsl.codegen.functions import Request
    from kindsl.compiled import compile

__all__ = ["LoadOptions", "Request", "__version__", "compile", "load"]


def __getattr__(name: str) -> object:
    if name == "compile":  # lazy: `import kindsl` stays fast (no cffi, no code generator)
        from kindsl.compiled import compile

        return compile
    if name == "Request":  # a transform or Jacobian for kindsl.compile(requests=...)
        from kindsl.codegen.functions import Request

        return Request
    raise AttributeError(f"module 'kindsl' has no attribute '{name}'")
