"""navlang: a compiler for robot navigation programs over named landmarks."""

# The one place the version is written: pyproject.toml reads it (`[tool.setuptools.dynamic]`),
# and `--version`, SARIF, the language server and the caches' keys use it.
__version__ = "0.1.0"
