"""Frequency- and time-domain models of the heaving body and the sweeps built on them (SPEC sections 3 and 4)."""
