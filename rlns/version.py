"""The version of rlns (as pyproject.toml's ``[project] version``), recorded in every result row."""

__version__ = "0.1.0"
