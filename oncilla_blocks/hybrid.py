"""The hybrid controller of thesis section 5.2 as blocks: load-entrained phase oscillators, the
phase-to-motoneuron predictor, and the blend of reflex and predicted motoneurons."""

from __future__ import annotations

import json
import math
from pathlib import Path

from pydantic import BaseModel, ConfigDict, Field, model_validator

from blocks import Block, Port, register

TWO_PI = 2.0 * math.pi
MOTONEURONS = ("stance", "swing", "touchdown", "liftoff")
ACTIVITY = Port(unit="1", range=(0.0, 1.0))


class _P(BaseModel):
    model_config = ConfigDict(extra="forbid")


def load_map(path: str | Path) -> dict:
    """A predictor file written by `blocks learn-predictor` (JSON)."""
    data = json.loads(Path(path).read_text())
    if data.get("format") != "blocks.predictor/1":
        raise ValueError(f"{path}: not a predictor file (format blocks.predictor/1)")
    return data


@register
class PhaseOscillator(Block):
    """Load-entrained phase oscillator, eqs 5.15-5.16: phi' = omega - sigma GRF cos(phi).

    With a constant load N and sigma N < omega it cycles with period
    2 pi / sqrt(omega^2 - (sigma N)^2); with sigma N > omega it settles at the stable fixed
    point phi = 2 pi - arccos(omega / (sigma N)). It starts integrating at ``start``; the
    phase is kept in [0, 2 pi).
    """

    type_name = "cpg.phase"
    kind = "cpg"

    class Params(_P):
        omega: float = Field(2.0 * math.pi, gt=0.0, description="intrinsic rate [rad/s]")
        sigma: float = Field(0.35, ge=0.0, description="feedback gain [rad/(s N)]")
        start: float = Field(0.0, ge=0.0, description="time the oscillator starts [s]")
        phi0: float = Field(0.0, description="initial phase [rad]")
        omega_file: str = Field("", description="take omega for `leg` (and sigma) from a "
                                                "predictor file, unless they are given")
        leg: str = Field("", description="the leg whose omega to read from omega_file")

        @model_validator(mode="after")
        def _omega_from_file(self):
            if not self.omega_file:
                return self
            data = load_map(self.omega_file)
            if "omega" not in self.model_fields_set:
                omegas = data.get("omega_rad_s", {})
                if self.leg not in omegas:
                    raise ValueError(f"{self.omega_file} has no omega for leg '{self.leg}'")
                self.omega = float(omegas[self.leg])
            if "sigma" not in self.model_fields_set and "sigma" in data:
                self.sigma = float(data["sigma"])
            return self

    inputs = {"grf": Port(unit="N", range=(0.0, 30.0), doc="foot-pad force of the leg")}
    outputs = {"phase": Port(unit="rad", range=(0.0, TWO_PI))}
    state = {"phi": "phi0"}

    @staticmethod
    def output(phi):
        return phi

    @staticmethod
    def update(phi, grf, omega, sigma, start, t, dt):
        rate = (omega - sigma * grf * math.cos(phi)) * (t >= start)
        nxt = phi + dt * rate
        return nxt - TWO_PI * math.floor(nxt / TWO_PI)


class _PredictorParams(_P):
    file: str = Field(description="predictor file from `blocks learn-predictor`; './x' is "
                                  "relative to the graph file")
    leg: str = Field(description="which leg's map this lane uses (FL, FR, HL, HR)")
    stance: tuple[float, ...] = ()
    swing: tuple[float, ...] = ()
    touchdown: tuple[float, ...] = ()
    liftoff: tuple[float, ...] = ()
    bins: float = 0.0

    @model_validator(mode="after")
    def _load(self):
        data = load_map(self.file)
        legs = data["legs"]
        if self.leg not in legs:
            raise ValueError(f"{self.file} has no map for leg '{self.leg}' "
                             f"(it has {', '.join(legs)})")
        tables = legs[self.leg]
        for name in MOTONEURONS:
            setattr(self, name, tuple(float(v) for v in tables[name]))
        self.bins = float(len(tables["stance"]))
        return self


@register
class Predictor(Block):
    """Motoneuron predictor, eq. 5.17: Psi_j,CPG = map_j(phi), a table over phase bins.

    The tables are learned from a passive run (`blocks learn-predictor`), one per leg and
    motoneuron; the thesis drew them by hand (Fig. 7.15).
    """

    type_name = "cpg.predictor"
    kind = "cpg"
    Params = _PredictorParams
    inputs = {"phase": Port(unit="rad", range=(0.0, TWO_PI))}
    outputs = {name: ACTIVITY for name in MOTONEURONS}

    @staticmethod
    def output(phase, stance, swing, touchdown, liftoff, bins):
        i = int(phase / TWO_PI * bins) % int(bins)
        return stance[i], swing[i], touchdown[i], liftoff[i]


@register
class Blend(Block):
    """Blend of eq. 5.14: Psi = (1 - v) Psi_RC + v Psi_CPG, with CPG share v = 1 - phi_j;
    pure reflex before ``start``."""

    type_name = "cpg.blend"
    kind = "blend"

    class Params(_P):
        share: float = Field(0.0, ge=0.0, le=1.0, description="CPG share v of this motoneuron")
        start: float = Field(6.0, ge=0.0, description="time the CPG starts to drive [s]")

    inputs = {"reflex": ACTIVITY, "cpg": ACTIVITY}
    outputs = {"psi": ACTIVITY}

    @staticmethod
    def output(reflex, cpg, share, start, t):
        v = share * (t >= start)
        return (1.0 - v) * reflex + v * cpg
