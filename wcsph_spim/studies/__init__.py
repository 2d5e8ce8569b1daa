"""Studies over runs, above the runner: convergence sweeps, the stability matrix, two runs compared."""
