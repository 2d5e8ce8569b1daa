"""Probe sections of a case file: what a run measures, each with its CSV columns (units in the names)."""

from __future__ import annotations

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
    spacing outside the nearest boundary segment of the deformed mesh (item 18)."""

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
    """Fluid force on a body [N/m] (y positive up), its vertical velocity and its keel depth."""

    kind: Literal["body_motion"]
    body: str = Field(description="name of the body observed")

    @property
    def columns(self) -> list[str]:
        return [f"{self.name}_force_x_N_per_m", f"{self.name}_force_y_N_per_m",
                f"{self.name}_velocity_y_m_per_s", f"{self.name}_penetration_m"]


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


Probe = Annotated[Union[PressureProbe, FrontProbe, KineticEnergyProbe, FluidMomentumProbe, TankForceProbe,
                        ImpulseProbe, BodyMotionProbe, BodyPressureProbe, DeflectionProbe, SolidEnergyProbe,
                        SolidPressureProbe],
                  Field(discriminator="kind")]
