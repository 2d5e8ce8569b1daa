"""What is made of runs and for them: reference curves and error measures (`reference`), rigid-wedge
slamming theory (`slamming_theory`), the semi-analytical hydroelastic model (`hydroelastic/`),
convergence sweeps, probe plots and field snapshots, and the stability matrix."""
