"""The gaits: subgaits with their scaling and sliding inputs, two-beat gaits, trajectories
and the exact per-cycle displacement (:mod:`.subgaits`); displacement fields, direction
gains, anisotropy and the paper's labelled gaits (:mod:`.control`)."""

from . import control, subgaits

__all__ = ["control", "subgaits"]
