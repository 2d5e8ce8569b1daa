"""A rigid wedge dropped on calm water: the paper's case 1.

Zhao, Faltinsen & Aarsnes (1996), "Water entry of arbitrary two-dimensional sections with and
without flow separation": a 30 deg wedge of 241 kg/m, 0.5 m breadth, enters at 6.15 m/s and slows
down. The run's vertical force is plotted against the drop test and against generalized Wagner
theory, which every run of a wedge case writes beside itself (theory.csv).

    python examples/wedge_drop.py            # dx 0.005 (the paper's), about 2 min on 2 cores
"""

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import wcsph_spim as w  # noqa: E402


def main(out: Path = Path("runs/example_wedge_drop"), dx_m: float = 0.005, end_time_s: float = 0.03) -> Path:
    # -- the case: the shipped case 1, at the spacing asked for ------------------------------------
    case = w.load_case("zhao_wedge", set=[f"discretisation.dx_m={dx_m}", f"time.end_time_s={end_time_s}",
                                          "output.field_interval_s=null"])

    # -- the run: the same folder `wcsph-spim run` writes ------------------------------------------
    run = w.run(case, out=out, overwrite=True)
    print(f"{run.summary['status']} in {run.summary['wall_time_s']:.1f} s wall")

    # -- what it measured, beside the theory -------------------------------------------------------
    force = run.probes["body_force_y_N_per_m"]
    fig, ax = plt.subplots(figsize=(6, 3.5))
    ax.plot(force.index * 1e3, force / 1e3, lw=0.8, label=f"wcsph-spim, dx {dx_m} m")
    theory = run.theory
    if theory is not None and "body_force_y_N_per_m" in theory:
        ax.plot(theory.index * 1e3, theory["body_force_y_N_per_m"] / 1e3, "k--", label=run.summary["theory"]["label"])
    ax.set_xlabel("time from first contact [ms]")
    ax.set_ylabel("vertical force [kN/m]")
    ax.legend(fontsize=7)
    fig.tight_layout()
    picture = Path(out) / "force.png"
    fig.savefig(picture, dpi=120)
    plt.close(fig)
    print(run.errors[["column", "reference", "relative_l2"]].to_string(index=False))
    return picture


if __name__ == "__main__":
    main()
