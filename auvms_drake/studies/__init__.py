"""Batches of runs: sweeps, Monte Carlo, their statistics and the Table 2 ranking."""
