"""Design: gain schedules and the exact gait model with its Jacobian (:mod:`.schedule`);
inverse design, the reachable set, reference paths and path following (:mod:`.planning`)."""
