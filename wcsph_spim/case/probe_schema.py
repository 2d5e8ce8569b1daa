"""Probe sections of a case file: what a run measures, each with its CSV columns (units in the names)."""

from __future__ import annotations

import math
from typing import Annotated, Literal, Optional, Union

from pydantic import Field, model_validator

from .schema_base import Strict


class ProbeBase(Strict):
    name: str = Field(description="probe name, first part of its CSV columns", pattern=r"^[A-Za-z][A-Za-z0-9_]*$")

    @property
    def columns(self) -> list[str]:
        return [self.column]


class PressureProbe(ProbeBase):
    kind: Literal["pressure"]
    x_m: float = Field(description="probe x [m]", ge=-1e3, le=1e3)
    y_m: float = Field(description="probe y [m]", ge=-1e3, le=1e3)

    @property
    def column(self) -> str:
        return f"{self.name}_pressure_Pa"


class FrontProbe(ProbeBase):
    kind: Literal["front_position"]

    @property
    def column(self) -> str:
        return f"{self.name}_x_m"


class KineticEnergyProbe(ProbeBase):
    kind: Literal["kinetic_energy"]

    @property
    def column(self) -> str:
        return f"{self.name}_kinetic_energy_J_per_m"


class FluidMomentumProbe(ProbeBase):
    kind: Literal["fluid_momentum"]

    @property
    def columns(self) -> list[str]:
        return [f"{self.name}_momentum_x_kg_m_per_s_per_m", f"{self.name}_momentum_y_kg_m_per_s_per_m"]


class TankForceProbe(ProbeBase):
    """Force the fluid exerts on the tank walls [N/m]."""

    kind: Literal["tank_force"]

    @property
    def columns(self) -> list[str]:
        return [f"{self.name}_force_x_N_per_m", f"{self.name}_force_y_N_per_m"]


class ImpulseProbe(ProbeBase):
    """Time integral of the fluid force on the tank walls or a body since the start [N s/m], summed
    from the half-step forces the integrator applies, so momentum bookkeeping closes exactly."""

    kind: Literal["impulse"]
    target: str = Field(description="'tank', or the name of a body")

    @property
    def columns(self) -> list[str]:
        return [f"{self.name}_impulse_x_N_s_per_m", f"{self.name}_impulse_y_N_s_per_m"]


class DeflectionProbe(ProbeBase):
    """Displacement of a solid point relative to the carrier's rigid motion, along a direction [m]."""

    kind: Literal["deflection"]
    solid: str = Field(description="name of the solid")
    x_m: float = Field(description="point x in the undeformed solid [m]", ge=-1e3, le=1e3)
    y_m: float = Field(description="point y in the undeformed solid [m]", ge=-1e3, le=1e3)
    direction: tuple[float, float] = Field(description="direction in which deflection is positive (normalised)")

    @property
    def column(self) -> str:
        return f"{self.name}_deflection_m"


class CarrierProbe(ProbeBase):
    """A solid in water and its carrier: the fluid's force on the solid [N/m], the carrier's velocity
    [m/s] and displacement [m], the momentum of the solid plus a free carrier [kg m/s per m] and the
    impulse of the loads on them [N s/m] (their balance: momentum - initial = impulse)."""

    kind: Literal["carrier"]
    solid: str = Field(description="name of the solid")

    @property
    def columns(self) -> list[str]:
        n = self.name
        return [f"{n}_force_x_N_per_m", f"{n}_force_y_N_per_m", f"{n}_velocity_x_m_per_s", f"{n}_velocity_y_m_per_s",
                f"{n}_displacement_y_m", f"{n}_momentum_x_kg_m_per_s_per_m", f"{n}_momentum_y_kg_m_per_s_per_m",
                f"{n}_applied_impulse_x_N_s_per_m", f"{n}_applied_impulse_y_N_s_per_m"]


class SurfacePressureBase(ProbeBase):
    """What a pressure probe on a body's or a solid's surface reads: `measure: load` (the default) the
    normal fluid force the surface receives over a window along it, per unit length (the pressure the
    structure feels: probes that tile a face add up to the force on it; docs/NUMERICS-notes.md item
    22); `measure: fluid` the Shepard average of the water's pressure near the point."""

    measure: Literal["load", "fluid"] = Field(
        "load", description="load: the normal fluid load the surface receives per unit length over the window; "
        "fluid: the Shepard average of the water's pressure near the point")
    window_m: Optional[float] = Field(
        None, description="with measure: load, the window along the surface [m]; default 2 h", gt=0.0, le=10.0)

    @model_validator(mode="after")
    def _window_only_for_load(self):
        if self.window_m is not None and self.measure != "load":
            raise ValueError(f"window_m = {self.window_m} is only used with measure: load (got measure: {self.measure})")
        return self


class SolidPressureProbe(SurfacePressureBase):
    """Pressure at a point of an elastic solid's surface [Pa]. `measure: load`: the normal fluid load
    the solid's nodes receive over a window along the deformed surface, per unit length.
    `measure: fluid`: the Shepard average of the water within reach of the fluid's wall, half a node
    spacing outside the nearest boundary segment of the deformed mesh (item 30)."""

    kind: Literal["solid_pressure"]
    solid: str = Field(description="name of the solid")
    x_m: float = Field(description="point x on the undeformed surface [m]", ge=-1e3, le=1e3)
    y_m: float = Field(description="point y on the undeformed surface [m]", ge=-1e3, le=1e3)
    face: Optional[str] = Field(
        None, description="look for the nearest boundary segment on this face only (e.g. outer_face: where two "
        "faces meet at the point, as at a keel); default: the whole boundary")

    @property
    def column(self) -> str:
        return f"{self.name}_pressure_Pa"


class SolidEnergyProbe(ProbeBase):
    """Kinetic and strain energy of a solid, the work of the applied loads and of the support
    reactions [J/m]: kinetic + strain = initial kinetic + external work + support work."""

    kind: Literal["solid_energy"]
    solid: str = Field(description="name of the solid")

    @property
    def columns(self) -> list[str]:
        return [f"{self.name}_kinetic_J_per_m", f"{self.name}_strain_J_per_m", f"{self.name}_external_work_J_per_m",
                f"{self.name}_support_work_J_per_m"]


class BodyMotionProbe(ProbeBase):
    """Fluid force on a body [N/m] (y positive up), its origin's vertical velocity and its keel depth;
    the fluid's moment about the centre of mass (counter-clockwise), the centre of mass's position
    and velocity, the body's angle and angular velocity."""

    kind: Literal["body_motion"]
    body: str = Field(description="name of the body observed")

    @property
    def columns(self) -> list[str]:
        n = self.name
        return [f"{n}_force_x_N_per_m", f"{n}_force_y_N_per_m", f"{n}_velocity_y_m_per_s", f"{n}_penetration_m",
                f"{n}_moment_N_m_per_m", f"{n}_com_x_m", f"{n}_com_y_m", f"{n}_com_velocity_x_m_per_s",
                f"{n}_com_velocity_y_m_per_s", f"{n}_angle_deg", f"{n}_angular_velocity_rad_per_s"]


class BodyPressureProbe(SurfacePressureBase):
    """Pressure at a point fixed on a rigid body, moving with it [Pa]. `measure: load`: the normal
    force the body's dummy particles receive from the water over a window along the outline edge
    nearest the point, per unit length. `measure: fluid`: the Shepard average of the water's pressure
    at the point itself (place it off the surface, in the water)."""

    kind: Literal["body_pressure"]
    body: str = Field(description="name of the body the point is fixed on")
    x_m: float = Field(description="point x in body coordinates [m]", ge=-1e3, le=1e3)
    y_m: float = Field(description="point y in body coordinates [m]", ge=-1e3, le=1e3)

    @property
    def column(self) -> str:
        return f"{self.name}_pressure_Pa"


class SelfSimilarProfile(Strict):
    """The mean self-similar pressure profile of a body entering at constant speed: Cp = 2 p / (rho V^2)
    against z / (V t), z above the still water level and V t the keel's depth (docs/NUMERICS-notes.md,
    'Surface profiles'). Averaged over every sample in the window, in bins of z / (V t)."""

    window_s: tuple[float, float] = Field(description="[start, end] of the averaged time, from first contact [s]")
    bin_width: float = Field(0.01, description="bin width in z / (V t) [-]", gt=0.0, le=0.5)
    smoothing_bins: int = Field(
        7, description="bins of the local quadratic least-squares fit (Savitzky-Golay) the peak is read from "
        "[-]; odd; 1: the bins as they are", ge=1, le=51)
    reference_file: Optional[str] = Field(
        None, description="CSV of deadrise_deg, Cp_max, z_max / (V t) (e.g. ../reference/"
        "wedge_similarity_zhao_faltinsen_1993.csv), relative to the case file; the row of the wedge's deadrise is used")
    reference_label: str = Field("similarity solution", description="what the reference is, for plots and summary")

    @model_validator(mode="after")
    def _ordered(self):
        if not 0.0 <= self.window_s[0] < self.window_s[1]:
            raise ValueError(f"window_s = {list(self.window_s)}: need 0 <= start < end [s, from first contact]")
        if self.smoothing_bins % 2 == 0:
            raise ValueError(f"smoothing_bins = {self.smoothing_bins}: must be odd (a fit centred on each bin)")
        return self


class SurfaceProfileProbe(ProbeBase):
    """The load pressure along a stretch of a rigid body's outline or an elastic solid's surface [Pa]:
    `windows` load windows (as `measure: load` probes) tiling the straight stretch from `start_m` to
    `end_m`, written each sample to surface_<name>.csv (one column a window, plus a body's keel depth
    and entry speed). After the run: the envelope of each window's largest pressure and its time
    (surface_<name>_envelope.csv, summary.json `surfaces`), and with `self_similar` the mean
    self-similar profile (surface_<name>_similarity.csv) and its peak against the reference."""

    kind: Literal["surface_profile"]
    body: Optional[str] = Field(None, description="the rigid body (give body or solid)")
    solid: Optional[str] = Field(None, description="the elastic solid (give body or solid)")
    face: Optional[str] = Field(None, description="with solid: the mesh face the stretch lies on (e.g. outer_face)")
    start_m: tuple[float, float] = Field(description="stretch start (x, y) in body / undeformed solid coordinates [m]")
    end_m: tuple[float, float] = Field(description="stretch end (x, y) in body / undeformed solid coordinates [m]")
    windows: int = Field(description="load windows tiling the stretch [-]", ge=1, le=4000)
    self_similar: Optional[SelfSimilarProfile] = Field(
        None, description="with body: the mean self-similar profile Cp(z / V t) over a time window, and the same "
        "with each sample placed on its own jet root before the mean (surface_<name>_similarity_root.csv)")
    filter_time_s: Optional[float] = Field(
        None, description="the filtered envelope's running mean over each window's history [s], written beside the "
        "raw envelope; null: 4 dx / c0 with the finest dx, which removes a one-particle water-hammer spike (about "
        "dx / c0 long) and keeps a peak the jet root carries past a window (its length / the root's speed)",
        gt=0.0, le=1.0)

    @model_validator(mode="after")
    def _one_surface(self):
        if (self.body is None) == (self.solid is None):
            raise ValueError(f"probe {self.name}: give body or solid (exactly one)")
        if self.solid is None and self.face is not None:
            raise ValueError(f"probe {self.name}: face is a solid's mesh face; this probe is on body '{self.body}'")
        if self.solid is not None and self.self_similar is not None:
            raise ValueError(f"probe {self.name}: self_similar needs a rigid body's entry (body), not solid")
        if math.dist(self.start_m, self.end_m) <= 0.0:
            raise ValueError(f"probe {self.name}: start_m and end_m are the same point")
        return self

    @property
    def length_m(self) -> float:
        return math.dist(self.start_m, self.end_m)

    @property
    def columns(self) -> list[str]:
        return []                # probes.csv carries none: the profile has its own file

    @property
    def file_name(self) -> str:
        return f"surface_{self.name}.csv"

    @property
    def profile_columns(self) -> list[str]:
        loads = [f"w{j:04d}_pressure_Pa" for j in range(self.windows)]
        return loads + (["keel_depth_m", "entry_speed_m_per_s"] if self.body is not None else [])

    def window_centres_m(self):
        """(s along the stretch, x, y) of each window's centre [m], in body / solid coordinates."""
        import numpy as np

        s = (np.arange(self.windows) + 0.5) * (self.length_m / self.windows)
        a, b = np.array(self.start_m), np.array(self.end_m)
        xy = a + np.outer(s / self.length_m, b - a)
        return s, xy[:, 0], xy[:, 1]


Probe = Annotated[Union[PressureProbe, FrontProbe, KineticEnergyProbe, FluidMomentumProbe, TankForceProbe,
                        ImpulseProbe, BodyMotionProbe, BodyPressureProbe, DeflectionProbe, SolidEnergyProbe, CarrierProbe,
                        SolidPressureProbe, SurfaceProfileProbe],
                  Field(discriminator="kind")]
