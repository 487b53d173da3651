"""Code generation backends: one folder per target language (see README.md)."""

from kindsl.backends.common import GenerateOptions, generate_files, get_backend
from kindsl.backends.config import BACKENDS, ConfigError, config_for

__all__ = ["BACKENDS", "ConfigError", "GenerateOptions", "config_for", "generate_files",
           "get_backend"]
