"""A spacing sweep with a plot: the paper's case 3, the elastic wedge at 30 m/s (Scolan 2004).

Shi, Zhang, Wang & Hu (2020) run case 3 at dx 0.02, 0.01 and 0.005 m. Here each spacing is one run,
and the mid-span deflection B's relative L2 error against the semi-analytical solution is plotted
against the spacing and against the wall time: what a halving of dx buys.

    python examples/dx_sweep.py              # dx 0.02, 0.01, 0.005: about 5 min on 2 cores
"""

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import wcsph_spim as w  # noqa: E402


def main(out: Path = Path("runs/example_dx_sweep"), spacings_m=(0.02, 0.01, 0.005)) -> Path:
    # -- one run per spacing ------------------------------------------------------------------------
    rows = []
    for dx in spacings_m:
        case = w.load_case("scolan_wedge", set=[f"discretisation.dx_m={dx}", "output.field_interval_s=null"])
        run = w.run(case, out=Path(out) / f"dx_{dx:g}", overwrite=True)
        errors = run.errors
        b = errors[(errors["column"] == "B_deflection_m") & (errors["reference"] == "semi-analytical (Scolan-type)")]
        rows.append((dx, float(b["relative_l2"].iloc[0]), run.summary["wall_time_s"]))
        print(f"dx {dx:g} m: B relative L2 {rows[-1][1]:.1%} in {rows[-1][2]:.1f} s")

    # -- the picture: error against spacing and against wall time ------------------------------------
    dx, err, wall = zip(*rows)
    fig, (a, b) = plt.subplots(1, 2, figsize=(8, 3.2))
    a.loglog(dx, err, "o-")
    a.set_xlabel("dx [m]")
    a.set_ylabel("B relative L2 error [-]")
    b.loglog(wall, err, "s-")
    b.set_xlabel("wall time [s]")
    for ax in (a, b):
        ax.grid(alpha=0.3, which="both")
    fig.tight_layout()
    picture = Path(out) / "dx_sweep.png"
    fig.savefig(picture, dpi=120)
    plt.close(fig)
    return picture


if __name__ == "__main__":
    main()
