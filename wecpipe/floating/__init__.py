"""Floating bodies in SPH (SPEC section 5, "Bodies"): the heave-constrained body with its PTO
(`body`) and the free decay test (`decay`)."""
