"""Output: what is drawn where, as arrays (:mod:`.geometry`, numpy only), the scenario
catalogue (:mod:`.scenarios`), and rerun recordings with their sidecars (:mod:`.recording`)."""
