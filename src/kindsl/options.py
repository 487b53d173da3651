"""How to load a model (kindsl.LoadOptions): a leaf module, so that the readers
(kindsl.dsl, kindsl.io) take their options without importing kindsl.loader, which
imports them."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class LoadOptions:
    """How strictly to read: warnings as errors, physical errors as warnings."""

    strict: bool = False
    allow_nonphysical: bool = False
    floating_base: bool = False  # URDF: make the root a floating base
    mimic: bool = False  # URDF: couple mimic joints (else independent, with a warning)
    # xacro: the (name, value) of `<xacro:arg>`s, and the folders where `$(find pkg)`
    # looks before ROS_PACKAGE_PATH's (kindsl.io.packages)
    xacro_args: tuple[tuple[str, str], ...] = ()
    package_path: tuple[str, ...] = ()
