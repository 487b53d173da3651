"""kindsl: robot kinematics and dynamics described once, generated as fast code."""

from kindsl.loader import LoadOptions, load

__version__ = "0.1.0"
__all__ = ["LoadOptions", "__version__", "load"]
