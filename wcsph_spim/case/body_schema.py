"""Case schema for bodies: shape, placement and motion.

Shapes are given in body coordinates; the body's origin is its keel for a wedge and the polygon's
own origin otherwise. Unless `position_m` is given, a body is centred at x = 0 with its lowest point
`start_gap_m` above the still water surface (negative: immersed that deep at the start).
"""

from __future__ import annotations

import math
from typing import Annotated, Literal, Optional, Union

from pydantic import Field, model_validator

from .schema_base import Strict


class WedgeShape(Strict):
    kind: Literal["wedge"]
    deadrise_deg: float = Field(description="deadrise angle beta [deg]", gt=0.0, lt=80.0)
    breadth_m: float = Field(description="breadth chine to chine [m]", gt=0.0, le=100.0)
    side_height_m: float = Field(0.0, description="height of the vertical sides above the chines [m]",
                                 ge=0.0, le=100.0)

    def vertices(self) -> list[tuple[float, float]]:
        """Counter-clockwise, keel at the origin."""
        b = 0.5 * self.breadth_m
        rise = b * math.tan(math.radians(self.deadrise_deg))
        top = rise + self.side_height_m
        verts = [(0.0, 0.0), (b, rise)]
        if self.side_height_m > 0.0:
            verts.append((b, top))
            verts.append((-b, top))
        verts.append((-b, rise))
        return verts


class PolygonShape(Strict):
    kind: Literal["polygon"]
    vertices_m: list[tuple[float, float]] = Field(
        description="vertices [m] in body coordinates, in order (either orientation)", min_length=3)

    @model_validator(mode="after")
    def _simple(self) -> "PolygonShape":
        v = self.vertices_m
        area = 0.5 * sum(v[i][0] * v[(i + 1) % len(v)][1] - v[(i + 1) % len(v)][0] * v[i][1] for i in range(len(v)))
        if abs(area) < 1e-12:
            raise ValueError("vertices_m enclose no area")
        return self

    def vertices(self) -> list[tuple[float, float]]:
        v = list(self.vertices_m)
        area = 0.5 * sum(v[i][0] * v[(i + 1) % len(v)][1] - v[(i + 1) % len(v)][0] * v[i][1] for i in range(len(v)))
        return v if area > 0 else v[::-1]


Shape = Annotated[Union[WedgeShape, PolygonShape], Field(discriminator="kind")]


class PrescribedMotion(Strict):
    """Motion imposed on the body: a constant velocity, or a velocity history from a CSV file."""

    kind: Literal["prescribed"]
    velocity_m_per_s: Optional[tuple[float, float]] = Field(
        None, description="constant velocity (vx, vy) [m/s]; vy < 0 is downward")
    velocity_file: Optional[str] = Field(
        None, description="CSV of t [s], vx [m/s], vy [m/s] ('#' comments), relative to the case file; "
        "t = 0 is the start of the run")

    @model_validator(mode="after")
    def _one_source(self) -> "PrescribedMotion":
        if (self.velocity_m_per_s is None) == (self.velocity_file is None):
            raise ValueError("give exactly one of velocity_m_per_s and velocity_file")
        return self


class FreeFallMotion(Strict):
    """Heave only: M dV/dt = F_y - M g per metre of depth."""

    kind: Literal["free_fall"]
    mass_kg_per_m: float = Field(description="body mass per metre of depth [kg/m]", gt=0.0, le=1e7)
    initial_velocity_y_m_per_s: float = Field(
        0.0, description="vertical velocity at the start [m/s]; negative is downward", ge=-1000.0, le=1000.0)


Motion = Annotated[Union[PrescribedMotion, FreeFallMotion], Field(discriminator="kind")]


class Body(Strict):
    name: str = Field(description="body name", pattern=r"^[A-Za-z][A-Za-z0-9_]*$")
    shape: Shape
    motion: Motion
    start_gap_m: float = Field(0.0, description="height of the lowest point above the still surface (that "
                               "of the whole cells the water fills) at the start [m]; negative: immersed that deep",
                               ge=-100.0, le=100.0)
    x_m: float = Field(0.0, description="x of the body origin at the start [m]", ge=-1e3, le=1e3)

    def body_vertices(self) -> list[tuple[float, float]]:
        return self.shape.vertices()

    def lowest_y(self) -> float:
        return min(v[1] for v in self.body_vertices())
