"""The package version (also the wheel's, read by setuptools from here)."""

__version__ = "1.1.0"
