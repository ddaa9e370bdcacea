"""The version of geogait, in one place (the sidecars, caches and numbers files carry it)."""

__version__ = "0.1.0"
