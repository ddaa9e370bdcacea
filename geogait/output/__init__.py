"""Output: what is drawn where, as arrays (:mod:`.geometry`, numpy only), the scenarios
(:mod:`.scenario`, :mod:`.scenarios`), and rerun recordings (:mod:`.rerun_log`, :mod:`.recording`)."""
