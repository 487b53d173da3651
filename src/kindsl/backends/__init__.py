"""Code generation backends: one folder per target language (see README.md)."""

from kindsl.backends.common import BACKENDS, GenerateOptions, generate_files, get_backend

__all__ = ["BACKENDS", "GenerateOptions", "generate_files", "get_backend"]
