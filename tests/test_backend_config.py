"""Each backend's Config owns its options and their checks; C and C++ share one
function-context builder (kindsl.backends.cfamily)."""

from __future__ import annotations

import dataclasses

import pytest

from kindsl.backends import c, cpp, octave, python
from kindsl.backends.cfamily import CFamilyBackend
from kindsl.backends.common import GenerateOptions, TemplateBackend, get_backend
from kindsl.backends.config import BACKENDS, ConfigError, config_class, config_for


def test_one_config_class_per_backend() -> None:
    classes = [config_class(b) for b in BACKENDS]
    assert classes == [c.Config, cpp.Config, python.Config, octave.Config]
    assert len(set(classes)) == len(BACKENDS)
    assert {f.name for f in dataclasses.fields(c.Config)} == {"scalar", "pairs", "loops"}
    assert {f.name for f in dataclasses.fields(cpp.Config)} == {"pairs", "loops", "eigen_hint"}
    assert dataclasses.fields(python.Config) == dataclasses.fields(octave.Config) == ()


@pytest.mark.parametrize(("backend", "setting", "message"), [
    ("cpp", {"scalar": "float"},
     "--float is for the C target (the C++ code is templated on the scalar)"),
    ("python", {"pairs": False}, "--no-pairs is for the C and C++ targets (the others have "
                                 "no pairs)"),
    ("octave", {"loops": False}, "--no-loops is for the C and C++ targets (the others have "
                                 "no loops)"),
    ("c", {"eigen_hint": ""}, "eigen_hint is for the C++ target"),
    ("c", {"scalar": "half"}, "the C scalar is double or float, not 'half'"),
    ("fortran", {}, "unknown backend 'fortran' (one of: c, cpp, python, octave)"),
])
def test_a_config_refuses_what_its_backend_lacks(backend: str, setting: dict[str, object],
                                                 message: str) -> None:
    with pytest.raises(ConfigError) as e:
        config_for(backend, **setting)
    assert str(e.value) == message


def test_a_backend_takes_only_its_own_config() -> None:
    assert get_backend("c", GenerateOptions()).config == c.Config()
    assert get_backend("c", GenerateOptions(config=config_for("c", scalar="float"))
                       ).config.scalar == "float"
    with pytest.raises(ConfigError, match="Config is not the cpp backend's options"):
        get_backend("cpp", GenerateOptions(config=c.Config()))


def test_c_and_cpp_share_one_function_context_builder() -> None:
    for backend in (c.CBackend, cpp.CppBackend):
        assert issubclass(backend, CFamilyBackend)
        assert "function_context" not in vars(backend)


@pytest.mark.parametrize("name", BACKENDS)
def test_every_backend_starts_alike(name: str) -> None:
    """Each backend's options and templates come from TemplateBackend (each wrote the
    same constructor)."""
    backend = get_backend(name, GenerateOptions())
    assert isinstance(backend, TemplateBackend)
    assert type(backend.config) is config_class(name)
    assert getattr(backend.env.loader, "package_name", None) == f"kindsl.backends.{name}"
    with pytest.raises(ConfigError, match="is not the"):
        get_backend(name, GenerateOptions(config=config_for("c" if name != "c" else "cpp")))
