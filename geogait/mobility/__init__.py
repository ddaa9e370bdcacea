"""Mobility: what one body (:mod:`.body`) can do with one gait (:mod:`.evaluator`,
:mod:`.extremes`, :mod:`.metrics`), the metrics over a grid of bodies on Dask
(:mod:`.sweep`) and the hind-limb claim over a sweep (:mod:`.claim`)."""
