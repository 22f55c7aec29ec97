"""Analysis of time series and studies: harmonic fits ([FH-1]..[FH-4]) and Richardson extrapolation."""
