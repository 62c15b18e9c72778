"""Terrains composed onto the one scene file with MjSpec: flat, the ramp of Fig. 7.11, the
obstacle of section 7.1.1. Sizes are parameters, so other values need no new file."""

from __future__ import annotations

import math
from pathlib import Path

import mujoco
from pydantic import BaseModel, ConfigDict, Field, field_validator

MODEL_DIR = Path(__file__).parent / "models" / "oncilla"
SCENE = MODEL_DIR / "scene.xml"
TERRAINS = ("flat", "ramp", "obstacle")


class TerrainParams(BaseModel):
    model_config = ConfigDict(extra="forbid")

    terrain: str = Field("flat", description="flat, ramp or obstacle")
    friction: float = Field(0.9, gt=0.0, le=3.0, description="sliding friction of the ground")
    ramp_slope: float = Field(0.10, ge=0.0, le=0.5, description="rise over run of both slopes")
    ramp_start: float = Field(0.45, description="x where the climb starts [m]")
    ramp_length: float = Field(1.2, gt=0.0, description="horizontal length of each slope [m]")
    ramp_top: float = Field(0.5, ge=0.0, description="length of the flat top [m]")
    obstacle_height: float = Field(0.035, gt=0.0, le=0.2, description="obstacle height [m]")
    obstacle_x: float = Field(0.45, description="x of the obstacle's near face [m]")
    obstacle_depth: float = Field(0.04, gt=0.0, description="obstacle length along x [m]")

    @field_validator("terrain")
    @classmethod
    def _known_terrain(cls, value: str) -> str:
        if value not in TERRAINS:
            raise ValueError(f"unknown terrain; choose one of {', '.join(TERRAINS)}")
        return value


def _box(spec: mujoco.MjSpec, name: str, center, half, pitch_rad: float = 0.0,
         friction: float = 0.9) -> None:
    # rotation about +y by -pitch lifts the +x end (a climb for positive pitch_rad)
    half_angle = -pitch_rad / 2.0
    spec.worldbody.add_geom(name=name, type=mujoco.mjtGeom.mjGEOM_BOX, size=list(half),
                            pos=list(center),
                            quat=[math.cos(half_angle), 0.0, math.sin(half_angle), 0.0],
                            friction=[friction, 0.01, 0.001], rgba=[0.55, 0.5, 0.45, 1.0])


def build_spec(p: TerrainParams) -> mujoco.MjSpec:
    """The scene with the robot and the chosen terrain."""
    if p.terrain not in TERRAINS:
        raise ValueError(f"unknown terrain '{p.terrain}'; choose one of {', '.join(TERRAINS)}")
    spec = mujoco.MjSpec.from_file(str(SCENE))
    for geom in spec.geoms:
        if geom.name == "floor":
            geom.friction = [p.friction, 0.01, 0.001]
    thick = 0.02
    if p.terrain == "ramp":
        angle = math.atan(p.ramp_slope)
        rise = p.ramp_slope * p.ramp_length
        slab = p.ramp_length / math.cos(angle) / 2.0
        for name, x0, sign in (("ramp_up", p.ramp_start, 1.0),
                               ("ramp_down", p.ramp_start + p.ramp_length + p.ramp_top, -1.0)):
            # centre the slab so its top face runs from height 0 to `rise` over the slope
            cx = x0 + p.ramp_length / 2.0 + thick * math.sin(angle) * sign
            cz = rise / 2.0 - thick * math.cos(angle)
            _box(spec, name, (cx, 0.0, cz), (slab, 1.0, thick), sign * angle, p.friction)
        top_x = p.ramp_start + p.ramp_length + p.ramp_top / 2.0
        _box(spec, "ramp_top", (top_x, 0.0, rise / 2.0), (p.ramp_top / 2.0 + 0.002, 1.0,
                                                          rise / 2.0), 0.0, p.friction)
    elif p.terrain == "obstacle":
        h = p.obstacle_height
        # across the path of the left legs only (y > 0): the right legs walk past it
        _box(spec, "obstacle", (p.obstacle_x + p.obstacle_depth / 2.0, 0.13, h / 2.0),
             (p.obstacle_depth / 2.0, 0.1, h / 2.0), 0.0, p.friction)
    return spec

