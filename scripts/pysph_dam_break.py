"""PySPH's own 2D dam-break example (pysph.examples.dam_break_2d, WCSPH scheme, PEC integrator:
one force evaluation per step) with mass and h consistent with --dx: the stock example builds its
particles with m and h of dx = 0.03 whatever --dx says. Run by scripts/bench_vs_pysph.sh in
PySPH's own virtual environment; prints one JSON line with the counts and the wall time."""

import json
import time

from pysph.examples.dam_break_2d import DamBreak2D, ro


class ConsistentDamBreak2D(DamBreak2D):
    def create_particles(self):
        fluid, boundary = super().create_particles()
        for pa in (fluid, boundary):
            pa.m[:] = ro * self.dx ** 2      # m = rho0 dx^2
            pa.h[:] = self.hdx * self.dx     # h = 1.3 dx
        return [fluid, boundary]


if __name__ == "__main__":
    app = ConsistentDamBreak2D()
    app.setup(app.args)          # parses the command line, builds and compiles
    t0 = time.perf_counter()
    app.solver.solve(not app.options.quiet)
    wall = time.perf_counter() - t0
    fluid = next(pa for pa in app.particles if pa.name == "fluid")
    total = sum(pa.get_number_of_particles() for pa in app.particles)
    steps = app.solver.count
    n = fluid.get_number_of_particles()
    print("PYSPH_RESULT " + json.dumps({"fluid_particles": n, "all_particles": total, "steps": steps,
                                        "rhs_evaluations": steps, "wall_time_s": wall, "t_end_s": app.solver.t}))
