"""Where kindsl finds Eigen: the headers it compiles C++ against, and the CMake package
of the same Eigen, recorded in generated CMake files as a hint."""

from __future__ import annotations

import os
import sys
from pathlib import Path

# below an install prefix: where Eigen3Config.cmake lies (Eigen's own install, distributions)
_CMAKE_DIRS = ("share/eigen3/cmake", "lib/cmake/eigen3", "lib64/cmake/eigen3")


def eigen_include() -> str:
    """Eigen's headers: $KINDSL_EIGEN_INCLUDE, the cmeel (pip) prefix, or the system's."""
    env = os.environ.get("KINDSL_EIGEN_INCLUDE")
    if env:
        return env
    for root in (Path(sys.prefix), *map(Path, sys.path)):
        for sub in ("lib/python3.11/site-packages/cmeel.prefix/include/eigen3",
                    "cmeel.prefix/include/eigen3"):
            p = root / sub
            if (p / "Eigen" / "Core").is_file():
                return str(p)
    return "/usr/include/eigen3"


def eigen_cmake_dir() -> str:
    """The folder of Eigen3Config.cmake of the headers above (PREFIX/include/eigen3), or ""."""
    include = Path(eigen_include()).resolve()
    prefix = include.parent.parent if include.parent.name == "include" else include.parent
    for sub in _CMAKE_DIRS:
        if (prefix / sub / "Eigen3Config.cmake").is_file():
            return (prefix / sub).as_posix()
    return ""


def cmake_quoted(text: str) -> str:
    """`text` as a CMake quoted argument: backslashes, quotes and `$` escaped."""
    escaped = text.replace("\\", "\\\\").replace('"', '\\"').replace("$", "\\$")
    return f'"{escaped}"'
