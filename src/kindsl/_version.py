"""kindsl's version: a leaf module, so that code inside the package (the generated
code's banner, the cache key) reads it without importing the package that imports it.
pyproject.toml reads it too ([tool.setuptools.dynamic])."""

__version__ = "0.1.0"
