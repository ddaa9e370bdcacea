"""Mobility: what one body can do with one gait (:mod:`.metrics`), and the metrics over a
grid of bodies on Dask with the hind-limb claim (:mod:`.sweep`)."""
