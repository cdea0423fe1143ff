"""Graham's rigid-block MII model and the Rice up-crossing rate (thesis §2.5)."""
