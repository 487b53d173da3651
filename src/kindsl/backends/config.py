"""Each backend's options: a frozen dataclass per backend (`Config` in its module)
that owns its fields, their checks and the command-line flag that sets each.

A field's metadata names its flag ("flag") and why the backends without the field
have none ("others"), so that `config_for` can refuse a setting a backend lacks with
the names of the backends that have it.
"""

from __future__ import annotations

import dataclasses
import importlib
from dataclasses import dataclass, field
from typing import TypeVar

BACKENDS = ("c", "cpp", "python", "octave")
_TITLES = {"c": "C", "cpp": "C++", "python": "Python", "octave": "Octave"}


class ConfigError(ValueError):
    """A setting that the chosen backend does not have, or a value it does not take."""


@dataclass(frozen=True)
class BackendConfig:
    """Options of a backend without any (Python, Octave)."""


@dataclass(frozen=True)
class CFamilyConfig(BackendConfig):
    """What the C and C++ backends share (kindsl.backends.cfamily)."""

    # mirrored limbs two at a time (SSE2 pairs; kindsl.ir.pairs)
    pairs: bool = field(default=True, metadata={"flag": "--no-pairs",
                                                "others": "the others have no pairs"})
    # a large M's base-frame dot products as a loop (DotLoop); the FD derivatives' solves
    # (ProductLoop) are a loop either way: they have no straight-line form
    loops: bool = field(default=True, metadata={"flag": "--no-loops",
                                                "others": "the others have no loops"})


def config_class(backend: str) -> type[BackendConfig]:
    """The Config dataclass of a backend (kindsl.backends.<backend>.Config)."""
    if backend not in BACKENDS:
        raise ConfigError(f"unknown backend '{backend}' (one of: {', '.join(BACKENDS)})")
    cls: type[BackendConfig] = importlib.import_module(f"kindsl.backends.{backend}").Config
    return cls


def config_for(backend: str, **settings: object) -> BackendConfig:
    """The backend's Config with these settings; ConfigError for one it does not have,
    naming the flag and the backends that have it."""
    cls = config_class(backend)
    have = {f.name for f in dataclasses.fields(cls)}
    for name in settings:
        if name not in have:
            raise ConfigError(_not_here(name))
    return cls(**settings)


def _not_here(name: str) -> str:
    owners = []
    meta: dict[str, str] = {}
    for b in BACKENDS:
        for f in dataclasses.fields(config_class(b)):
            if f.name == name:
                owners.append(_TITLES[b])
                meta = dict(f.metadata)
    if not owners:
        return f"no backend has the option '{name}'"
    which = " and ".join(owners) + (" targets" if len(owners) > 1 else " target")
    why = f" ({meta['others']})" if "others" in meta else ""
    return f"{meta.get('flag', name)} is for the {which}{why}"


Config = TypeVar("Config", bound=BackendConfig)


def own_config(options_config: BackendConfig | None, cls: type[Config], backend: str) -> Config:
    """A backend's config: the one given (of its own class), else its defaults."""
    if options_config is None:
        return cls()
    if type(options_config) is not cls:
        raise ConfigError(f"{type(options_config).__name__} is not the {backend} backend's "
                          f"options ({cls.__name__})")
    return options_config
