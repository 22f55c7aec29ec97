"""BEM: Capytaine solves, the coefficient cache, NetCDF and NEMOH import and export (SPEC section 2)."""
