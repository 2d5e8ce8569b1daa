"""Case schema: every field of a case file, with its unit and physical range.

A case is data. These pydantic models reject unknown keys, check each number against a physical
range, and run the cross-field checks that a single field cannot (a wall thinner than the kernel
support, water outside the tank, a probe outside the domain). Warnings that do not stop a run
(a sound speed too low for weak compressibility) come from `case_warnings`.
"""

from __future__ import annotations

import math
from typing import Literal, Optional

from pydantic import Field, model_validator

from . import cross_checks
from . import geometry_checks as checks
from .body_schema import Body
from .schema_base import Strict
from .probe_schema import (BodyMotionProbe, BodyPressureProbe, DeflectionProbe, FluidMomentumProbe,  # noqa: F401
                           FrontProbe, ImpulseProbe, KineticEnergyProbe, PressureProbe, Probe, ProbeBase,
                           SolidEnergyProbe, SolidPressureProbe, SurfaceProfileProbe, TankForceProbe)
from .solid_schema import Solid


class Box(Strict):
    """An axis-aligned rectangle [x_min, x_max] x [y_min, y_max] in metres."""

    x_min_m: float = Field(description="left edge [m]", ge=-1e3, le=1e3)
    x_max_m: float = Field(description="right edge [m]", ge=-1e3, le=1e3)
    y_min_m: float = Field(description="bottom edge [m]", ge=-1e3, le=1e3)
    y_max_m: float = Field(description="top edge [m]", ge=-1e3, le=1e3)

    @model_validator(mode="after")
    def _ordered(self) -> "Box":
        if self.x_max_m <= self.x_min_m:
            raise ValueError(f"x_max_m ({self.x_max_m}) must be greater than x_min_m ({self.x_min_m})")
        if self.y_max_m <= self.y_min_m:
            raise ValueError(f"y_max_m ({self.y_max_m}) must be greater than y_min_m ({self.y_min_m})")
        return self

    def contains(self, other: "Box", tol: float = 1e-12) -> bool:
        return (other.x_min_m >= self.x_min_m - tol and other.x_max_m <= self.x_max_m + tol
                and other.y_min_m >= self.y_min_m - tol and other.y_max_m <= self.y_max_m + tol)


class DensityDiffusion(Strict):
    """delta-SPH density diffusion (Molteni & Colagrossi 2009), NUMERICS.md section 1."""

    delta: float = Field(0.1, description="diffusion coefficient delta [-]", ge=0.0, le=1.0)
    hydrostatic_correction: bool = Field(
        True, description="subtract the hydrostatic density difference (Fourtakas et al. 2019)")


class Shifting(Strict):
    """Particle shifting of delta-plus-SPH (Sun et al. 2017): after every step each particle moves by
    dr = -CFL Ma (2h)^2 sum_b [1 + R (W_ab / W(dx))^n] grad_a W_ab V_b (CFL `cfl`, Ma = max|v|/c0),
    the density and velocity carried with it to first order; beside a wall and near the free surface
    only along them, on the free surface not at all (docs/NUMERICS-notes.md item 13). Off by default:
    on case 3 it lowers the keel pressure by 15-20 % and doubles the run time (VALIDATION.md)."""

    cfl: float = Field(0.25, description="the shift's CFL factor of Sun et al. (2017) [-]; its own, so that "
                       "changing the time step's time.cfl leaves the shift as it was", gt=0.0, le=1.0)
    r: float = Field(0.2, description="anti-clustering coefficient R [-]", ge=0.0, le=1.0)
    exponent: int = Field(4, description="anti-clustering exponent n [-]", ge=1, le=8)
    interior_kernel_sum: float = Field(
        0.95, description="kernel sum at and above which a particle shifts freely; between the free-surface "
        "threshold and this, only along the surface [-]", ge=0.8, le=1.0)


class Fluid(Strict):
    formulation: Literal["default", "paper"] = Field(
        "default", description="'paper': the seed paper's method (Shi et al. 2020), for its own comparison: the "
        "predictor-corrector integrator and no particle shifting, the walls as in the default; 'default': "
        "what measures best (docs/NUMERICS-notes.md item 14)")
    density_kg_per_m3: float = Field(1000.0, description="reference density rho0 [kg/m^3]", ge=500.0, le=2000.0)
    sound_speed_m_per_s: float = Field(description="artificial sound speed c0 [m/s]", ge=1.0, le=5000.0)
    gravity_m_per_s2: float = Field(9.81, description="gravity magnitude, acting along -y [m/s^2]", ge=0.0, le=100.0)
    artificial_viscosity_alpha: float = Field(
        0.02, description="Monaghan artificial viscosity alpha [-]", ge=0.0, le=2.0)
    density_diffusion: Optional[DensityDiffusion] = Field(
        default_factory=DensityDiffusion, description="delta-SPH term; null switches it off")
    shifting: Optional[Shifting] = Field(
        None, description="particle shifting (delta-plus-SPH); null (the default) switches it off")
    free_surface_threshold: Optional[float] = Field(
        0.8, description="kernel sum below which a particle is on the free surface and gets p = 0 [-]; "
        "null switches detection off", ge=0.5, le=0.99)
    expected_max_speed_m_per_s: Optional[float] = Field(
        None, description="largest flow speed expected [m/s], for the c0 >= 10 max|v| check; "
        "default sqrt(2 g H) of the tallest water block", gt=0.0, le=1000.0)
    blocks: list[Box] = Field(description="rectangles filled with water at rest: the whole cells of dx from each "
                              "lower-left corner (a cell that does not fit stays empty; the loader warns)", min_length=1)

    @model_validator(mode="after")
    def _shifting_sees_the_surface(self) -> "Fluid":
        if self.shifting is None:
            return self
        if self.free_surface_threshold is None:
            raise ValueError("shifting needs free_surface_threshold (it must not move the free surface outward)")
        if self.shifting.interior_kernel_sum <= self.free_surface_threshold:
            raise ValueError(f"shifting.interior_kernel_sum = {self.shifting.interior_kernel_sum} must be above "
                             f"free_surface_threshold = {self.free_surface_threshold}")
        return self


class Tank(Strict):
    """Open-topped rectangular tank: walls on the left, right and bottom of this box."""

    x_min_m: float = Field(description="inner face of the left wall [m]", ge=-1e3, le=1e3)
    x_max_m: float = Field(description="inner face of the right wall [m]", ge=-1e3, le=1e3)
    y_min_m: float = Field(description="inner face of the bottom [m]", ge=-1e3, le=1e3)
    y_max_m: float = Field(description="top of the side walls [m]", ge=-1e3, le=1e3)

    @model_validator(mode="after")
    def _ordered(self) -> "Tank":
        if self.x_max_m <= self.x_min_m or self.y_max_m <= self.y_min_m:
            raise ValueError("tank needs x_max_m > x_min_m and y_max_m > y_min_m")
        return self

    @property
    def box(self) -> Box:
        return Box(x_min_m=self.x_min_m, x_max_m=self.x_max_m, y_min_m=self.y_min_m, y_max_m=self.y_max_m)


class Refinement(Strict):
    """A box of finer water, graded to dx by factors of two over bands of `band_supports` kernel
    supports per level (docs/NUMERICS-notes.md item 28). A start lattice: particles keep their
    spacing as they move, so the box must hold the water that the slam reaches."""

    dx_m: float = Field(description="fine spacing in the box [m]; dx / dx_m must be 2, 4, 8 or 16", gt=0.0, le=1.0)
    x_min_m: float = Field(description="box left edge [m]", ge=-1e3, le=1e3)
    x_max_m: float = Field(description="box right edge [m]", ge=-1e3, le=1e3)
    y_min_m: float = Field(description="box bottom edge [m]", ge=-1e3, le=1e3)
    y_max_m: float = Field(description="box top edge [m]", ge=-1e3, le=1e3)
    band_supports: int = Field(4, description="width of each intermediate level's band, in its kernel supports 2h "
                               "[-]; at least 3, so that a coarser level's kernel never reaches a level two "
                               "halvings finer (a pair takes the coarser h)", ge=3, le=10)
    follows: Optional[str] = Field(None, description="name of a body or solid the box moves with (its edges are "
                                   "where the box starts; needs split_merge); null: the box stays")

    @model_validator(mode="after")
    def _ordered(self) -> "Refinement":
        if self.x_max_m <= self.x_min_m or self.y_max_m <= self.y_min_m:
            raise ValueError("refinement box needs x_max_m > x_min_m and y_max_m > y_min_m")
        return self


class SplitMerge(Strict):
    """Particle splitting and merging (docs/NUMERICS-notes.md item 29): water keeps the spacing of the
    refinement map where it goes, for runs whose water crosses the bands (a dam break)."""

    interval_steps: int = Field(10, description="time steps between split-and-merge passes [-]", ge=1, le=10000)


class Discretisation(Strict):
    dx_m: float = Field(description="particle spacing dx [m]", gt=0.0, le=1.0)
    refinement: list[Refinement] = Field(
        default_factory=list, description="boxes of finer water (a graded start lattice); none: uniform dx")
    split_merge: Optional[SplitMerge] = Field(
        None, description="split water entering finer water and merge water leaving it; null (the default): "
        "particles keep their start spacing (enough for a short impact inside a box)")
    time_steps_by_level: bool = Field(
        False, description="each level of refinement at its own stable step, a power-of-two multiple of the "
        "finest, the levels meeting at the coarsest (docs/NUMERICS-notes.md, 'Time steps by level'); false: every "
        "particle takes the finest level's step")
    smoothing_length_ratio: float = Field(
        1.3, description="smoothing length h / dx [-] (kernel support 2h)", ge=1.0, le=2.0)
    wall_layers: Optional[int] = Field(
        None, description="layers of dummy particles in every wall [-]; default ceil(2h/dx)", ge=1, le=10)

    @property
    def h_m(self) -> float:
        return self.smoothing_length_ratio * self.dx_m

    @property
    def resolved_wall_layers(self) -> int:
        if self.wall_layers is not None:
            return self.wall_layers
        return int(math.ceil(2.0 * self.smoothing_length_ratio - 1e-9))


class TimeControl(Strict):
    end_time_s: float = Field(description="simulated time at which the run ends [s]", gt=0.0, le=1000.0)
    cfl: float = Field(0.25, description="CFL number of the acoustic step h/(c0+|v|) [-]", gt=0.0, le=1.0)
    fixed_dt_s: Optional[float] = Field(
        None, description="fixed time step [s]; null for the adaptive CFL and force step", gt=0.0, le=1.0)
    reorder_interval_steps: int = Field(
        25, description="steps between cell-order sorts of the fluid particles (memory locality) [-]",
        ge=1, le=100000)
    integrator: Literal["predict_evaluate_correct", "predictor_corrector"] = Field(
        "predict_evaluate_correct", description="time integrator: 'predict_evaluate_correct' (PySPH's PEC, one "
        "rate evaluation a step) or 'predictor_corrector' (Monaghan 1989, the paper's, two a step); both second order")


class Output(Strict):
    probe_interval_s: float = Field(description="simulated time between probe samples [s]", gt=0.0, le=100.0)
    field_interval_s: Optional[float] = Field(
        None, description="simulated time between particle field frames [s]; null writes none", gt=0.0, le=100.0)
    checkpoint_interval_steps: Optional[int] = Field(
        1000, description="steps between checkpoints (run --resume continues from the last); null: only on "
        "SIGINT / SIGTERM", ge=1, le=10**9)


class Theory(Strict):
    """The semi-analytical hydroelastic reference (docs/HYDROELASTIC.md) set beside a run of an
    elastic wedge or panel, and the rigid-wedge theory beside a rigid wedge: `wcsph-spim theory` and
    every run's summary use these options."""

    enabled: bool = Field(True, description="compute the theory for runs of this case where a model fits it")
    stiffness: Literal["plane_strain", "beam"] = Field(
        "plane_strain", description="plate bending stiffness: E h^3 / (12 (1 - nu^2)) or E h^3 / 12 (E4)")
    beam_theory: Literal["EB", "Timoshenko"] = Field("EB", description="dry modes: Euler-Bernoulli or Timoshenko (E3)")
    modes: int = Field(10, description="number of dry modes (E5)", ge=1, le=40)
    pressure_form: Literal["gw", "composite", "outer"] = Field(
        "gw", description="pressure in the probe columns: outer - rho phi_x^2 / 2 (E25), jet-root composite "
        "(E27) or linear outer (E23)")
    modal_load: Literal["outer", "gw"] = Field(
        "outer", description="pressure that drives the modes: the linear outer one (E23, the published model) or "
        "the GW form (E25; a study, symmetric wedge only: load_forms.py)")
    geometry: Literal["exact", "projected"] = Field(
        "exact", description="plate kinematics: exact slope (E7) or the beam laid along x")
    after_wetting: Literal["stop", "frozen"] = Field(
        "stop", description="at chine / full wetting stop, or go on with the contact frozen (E39, indicative)")
    dt_s: Optional[float] = Field(None, description="RK4 step [s]; default min(0.2 us (30 / V), 0.3 / omega_N)",
                                  gt=0.0, le=1e-3)
    output_interval_s: Optional[float] = Field(
        None, description="time between theory rows [s]; default 5 steps", gt=0.0, le=1.0)


class ReferenceCurve(Strict):
    """A reference history to compare one probe column with (CASES.md, 'Error measures')."""

    column: str = Field(description="probe column compared, e.g. front_x_m")
    file: str = Field(description="CSV file, relative to the case file; '#' lines are comments")
    label: str = Field(description="what the curve is, e.g. 'Koshizuka & Oka 1996 experiment'")
    time_column: int = Field(0, description="column index of time in the file", ge=0, le=50)
    value_column: int = Field(1, description="column index of the value in the file", ge=0, le=50)
    time_scale_s: float = Field(1.0, description="file time x this = time [s]", gt=0.0)
    value_scale: float = Field(1.0, description="file value x this = probe value in the column's unit")
    window_s: Optional[tuple[float, float]] = Field(
        None, description="[start, end] of the compared time range [s]; default the reference's range")


class Case(Strict):
    name: str = Field(description="case name, also the default run folder", pattern=r"^[a-z0-9_]+$")
    description: str = Field("", description="one line shown by `wcsph-spim cases`")
    fluid: Optional[Fluid] = Field(None, description="the water; null for a solid-only case")
    tank: Optional[Tank] = Field(None, description="the tank; required with fluid")
    discretisation: Discretisation
    time: TimeControl
    bodies: list[Body] = Field(default_factory=list)
    solids: list[Solid] = Field(default_factory=list)
    probes: list[Probe] = Field(default_factory=list)
    output: Output
    references: list[ReferenceCurve] = Field(default_factory=list)
    theory: Theory = Field(default_factory=Theory, description="semi-analytical reference options")

    @model_validator(mode="before")
    @classmethod
    def _paper_formulation_steps_with_its_integrator(cls, data):
        """`fluid.formulation: paper` resolves time.integrator to the paper's predictor-corrector (its
        1.1.2) before validation, and refuses another integrator or shifting with the fields named."""
        fluid, time = (data.get("fluid"), data.get("time")) if isinstance(data, dict) else (None, None)
        if not (isinstance(fluid, dict) and fluid.get("formulation") == "paper" and isinstance(time, dict)):
            return data
        given = time.get("integrator")
        if given is not None and given != "predictor_corrector":
            raise ValueError(f"fluid.formulation 'paper' steps with time.integrator 'predictor_corrector' "
                             f"(the paper's), not '{given}': drop time.integrator or use fluid.formulation 'default'")
        if fluid.get("shifting") is not None:
            raise ValueError("fluid.formulation 'paper' has no particle shifting: set fluid.shifting to null "
                             "or use fluid.formulation 'default'")
        return {**data, "time": {**time, "integrator": "predictor_corrector"}}

    @model_validator(mode="after")
    def _cross_checks(self) -> "Case":
        for problem in cross_checks.problems(self):
            raise ValueError(problem)
        return self

    def expected_max_speed(self) -> float:
        """Largest speed the flow is expected to reach: the case's value, or the larger of the
        collapse speed sqrt(2 g H) of the tallest water block and the bodies' start speeds."""
        if self.fluid.expected_max_speed_m_per_s is not None:
            return self.fluid.expected_max_speed_m_per_s
        height = max(b.y_max_m - b.y_min_m for b in self.fluid.blocks)
        speed = math.sqrt(2.0 * max(self.fluid.gravity_m_per_s2, 1e-12) * height)
        for body in self.bodies:
            m = body.motion
            if m.kind == "free_fall":
                speed = max(speed, abs(m.initial_velocity_y_m_per_s))
            elif m.kind == "free":
                speed = max(speed, math.hypot(*m.initial_velocity_m_per_s))
            elif m.velocity_m_per_s is not None:
                speed = max(speed, math.hypot(*m.velocity_m_per_s))
        return speed

    @property
    def still_water_level_m(self) -> float:
        """The water's surface as the lattice fills the blocks (whole cells: `filled_block`), the
        free surface bodies and solids are placed against."""
        return max(checks.filled_block(b, self.discretisation.dx_m)[3] for b in self.fluid.blocks)


def case_warnings(case: Case) -> list[str]:
    """Checks that do not stop a run but that its user must see."""
    out: list[str] = []
    if case.fluid is None:
        return out
    c0 = case.fluid.sound_speed_m_per_s
    vmax = case.expected_max_speed()
    if c0 < 10.0 * vmax:
        out.append(f"fluid.sound_speed_m_per_s = {c0:g} m/s is below 10 x the expected largest speed "
                   f"{vmax:.3g} m/s: density may vary by more than 1 % (weak compressibility)")
    if case.time.fixed_dt_s is not None:
        stable = case.discretisation.h_m / (c0 + vmax)
        if case.time.fixed_dt_s > stable:
            out.append(f"time.fixed_dt_s = {case.time.fixed_dt_s:g} s exceeds the acoustic limit "
                       f"h/(c0 + v) = {stable:.3g} s (CFL 1)")
    out += checks.lattice_fit_warnings(case)
    dx = case.discretisation.dx_m
    for i, solid in enumerate(case.solids):
        s = solid.mesh.node_spacing_m
        if s is not None and s > dx * (1 + 1e-9):
            out.append(f"solids.{i}.mesh.node_spacing_m = {s:g} m is coarser than discretisation.dx_m = {dx:g} m: "
                       "the nodes are the fluid's wall there, and a wall coarser than the water can leak")
    return out
