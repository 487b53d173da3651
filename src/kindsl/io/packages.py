"""ROS package lookup: where xacro's `$(find pkg)` points (and, once meshes are read,
URDF `package://pkg/...` paths).

The search path is the `--package-path` folders (in order), then the folders of
the ROS environment variable ROS_PACKAGE_PATH. As in ROS 1's rospack, a package
is a folder holding a `package.xml`, found at or below a search folder (the
walk does not descend into a package); its name is the folder's name.
"""

from __future__ import annotations

import os
from collections.abc import Iterable, Sequence
from pathlib import Path

ROS_PACKAGE_PATH = "ROS_PACKAGE_PATH"


def search_path(extra: Iterable[str | Path] = ()) -> list[Path]:
    """The folders to search: `extra` first, then those of $ROS_PACKAGE_PATH."""
    env = os.environ.get(ROS_PACKAGE_PATH, "")
    return [Path(p) for p in (*extra, *env.split(os.pathsep)) if str(p)]


def find_package(name: str, roots: Sequence[Path]) -> Path | None:
    """The folder of package `name` (the first found along `roots`), or None."""
    for root in roots:
        if not root.is_dir():
            continue
        for folder, subdirs, files in os.walk(root, followlinks=True):
            here = Path(folder)
            if "package.xml" in files:
                if here.name == name:
                    return here.resolve()
                subdirs.clear()  # a package's own folders hold no other packages
                continue
            subdirs[:] = sorted(d for d in subdirs if not d.startswith("."))
    return None

