"""The reproduction audit: the authors' bookkeeping emulated beside the exact values, and
the published readings (:mod:`.emulation`)."""
