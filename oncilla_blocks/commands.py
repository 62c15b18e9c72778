"""Descending commands (the thesis's future work, section 8): walking speed and gait chosen
from above and changed while walking.

The commands themselves are ``schedule`` signals (blocks/stdlib.py): a speed in m/s and a
gait code (0 trot, 1 lateral-sequence walk, 2 pace). The blocks here map them onto signals
the reflex network already reads: gains on the hip's stance and swing rates (joint.hip
``stance_gain``, ``swing_gain``), a gain on the CPGs' intrinsic rate (cpg.phase
``omega_gain``) and the gains of the coordination pathways (the load pathway into liftoff,
diagonal and ipsilateral liftoff couplings). Edge weights stay constants; every online
change travels as a signal.
"""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict, Field

from blocks import Block, Port, register

SPEED = Port(unit="m/s", range=(0.0, 0.3), doc="commanded forward speed")
GAIN = Port(unit="1", range=(0.0, 2.0))


class _P(BaseModel):
    model_config = ConfigDict(extra="forbid")


@register
class SpeedGains(Block):
    """Speed command v -> gains on the hip's stance and swing rates, from the plant's
    measured speed map v = v0 + (v_ref - v0) g (eq. 5.12 with alpha_h g: a leg in stance
    turns at alpha_h g, so the trunk moves at about alpha_h g times the leg length):
    g = clip(s (v - v0) / (v_ref - v0), g_min, g_max), s the gait's stride factor (input
    ``scale``, default 1); the swing speeds up with the stance above v_ref and keeps its rate
    below: swing = max(1, g).
    """

    type_name = "command.speed_gains"
    kind = "math"

    class Params(_P):
        # measured on graphs/reflex.yaml, seed 0, clean, t = 10-30 s (docs/RESULTS.md,
        # "Descending commands"): alpha_h 20 -> 0.057, 45 -> 0.123, 70 -> 0.185 m/s
        v_ref: float = Field(0.1234, gt=0.0, le=1.0, description="speed at gain 1 [m/s]")
        v0: float = Field(0.0058, ge=0.0, lt=0.1,
                          description="speed the map gives at gain 0 [m/s]")
        g_min: float = Field(0.2, ge=0.0, le=1.0, description="lowest gain")
        g_max: float = Field(1.8, ge=1.0, le=2.0, description="highest gain")

    inputs = {"speed": SPEED,
              "scale": Port(unit="1", range=(0.5, 1.5), default=1.0,
                            doc="the gait's stride factor (command.gait_gains)")}
    outputs = {"stance": GAIN, "swing": GAIN}

    @staticmethod
    def output(speed, scale, v_ref, v0, g_min, g_max):
        g = min(g_max, max(g_min, scale * (speed - v0) / (v_ref - v0)))
        return g, max(1.0, g)


@register
class OmegaGain(Block):
    """Stance-rate gain g -> CPG rate gain T(1) / T(g) = (1 + r) / (1 / g + r), with the step
    period T(g) = a / g + b (the stance's hip sweep goes with 1 / g, the swing and the wait
    for the neighbours' touchdown do not) and r = b / a; omega (eq. 5.15) is scaled by it.
    """

    type_name = "command.omega_gain"
    kind = "math"

    class Params(_P):
        # graphs/commanded.yaml, seed 0, clean, t = 10-30 s: stride 1.484 s at g 0.461 and
        # 0.942 s at g 1 give a 0.463 s, b 0.478 s; g 0.80 and 1.31 are then within 5 %
        ratio: float = Field(1.03, ge=0.0, le=5.0, description="r = b / a of T(g) = a / g + b")

    inputs = {"gain": GAIN}
    outputs = {"omega_gain": GAIN}

    @staticmethod
    def output(gain, ratio):
        return (1.0 + ratio) / (1.0 / max(gain, 1e-3) + ratio)


@register
class GaitGains(Block):
    """Gait code c (0 trot, 1 lateral-sequence walk, 2 pace) -> coordination gains, each
    piecewise linear in c through its value per gait: with a = clip(c, 0, 1) and
    b = clip(c - 1, 0, 1), w = w_trot + a (w_walk - w_trot) + b (w_pace - w_walk).

    ``load`` gates the load pathway into liftoff (section 7.1.1: the trot of experiment A
    needs it, without it the network walks, experiment B). ``diag_exc`` and ``diag_inh`` let a
    leg in swing excite or inhibit its diagonal partner's liftoff, ``ipsi_exc`` its
    ipsilateral neighbour's, and ``ipsi_cancel`` cancels the ipsilateral inhibition of Fig. 5.4
    (1 = gone): excitation pulls a pair together, inhibition keeps it apart. The trot's
    diagonal excitation is scaled by clip((fade_to - v) / (fade_to - fade_from), 0, 1), v the
    speed command. ``scale`` is the stride factor command.speed_gains applies: the walk and
    the pace cover less ground per hip sweep than the trot.
    """

    type_name = "command.gait_gains"
    kind = "math"

    class Params(_P):
        load_trot: float = Field(1.0, ge=0.0, le=1.0, description="load pathway gain, trot")
        load_walk: float = Field(0.0, ge=0.0, le=1.0, description="load pathway gain, walk")
        load_pace: float = Field(1.0, ge=0.0, le=1.0, description="load pathway gain, pace")
        # the diagonal excitation holds the trot under noise + delay at low speed, but pulls
        # the hind legs ahead above ~0.14 m/s (docs/RESULTS.md): it fades out with speed
        exc_trot: float = Field(0.0, ge=0.0, le=2.0, description="diagonal excitation, trot")
        inh_walk: float = Field(0.0, ge=0.0, le=2.0, description="diagonal inhibition, walk")
        inh_pace: float = Field(0.0, ge=0.0, le=2.0, description="diagonal inhibition, pace")
        ipsi_pace: float = Field(0.0, ge=0.0, le=2.0, description="ipsilateral excitation, pace")
        fade_from: float = Field(0.123, ge=0.0, le=0.5,
                                 description="speed above which the excitation fades [m/s]")
        fade_to: float = Field(0.153, ge=0.0, le=0.5,
                               description="speed at which the excitation is gone [m/s]")
        # graphs/commanded.yaml at 0.10 m/s: the walk made 0.0923 m/s clean where the trot
        # made 0.1014 (docs/RESULTS.md, "Descending commands")
        scale_walk: float = Field(1.08, ge=0.5, le=1.5, description="stride factor, walk")
        # the pace made 0.085-0.087 m/s at 0.10 under noise + delay (seeds 0-1)
        scale_pace: float = Field(1.15, ge=0.5, le=1.5, description="stride factor, pace")

    inputs = {"gait": Port(unit="1", range=(0.0, 2.0),
                           doc="gait code: 0 trot, 1 lateral-sequence walk, 2 pace"),
              "speed": Port(unit="m/s", range=(0.0, 0.3), default=0.1234,
                            doc="the speed command")}
    outputs = {"load": GAIN, "diag_exc": GAIN, "diag_inh": GAIN, "ipsi_exc": GAIN,
               "ipsi_cancel": GAIN, "scale": GAIN}

    @staticmethod
    def output(gait, speed, load_trot, load_walk, load_pace, exc_trot, inh_walk, inh_pace,
               ipsi_pace, fade_from, fade_to, scale_walk, scale_pace):
        a = min(1.0, max(0.0, gait))
        b = min(1.0, max(0.0, gait - 1.0))
        fade = min(1.0, max(0.0, (fade_to - speed) / max(fade_to - fade_from, 1e-9)))
        return (load_trot + a * (load_walk - load_trot) + b * (load_pace - load_walk),
                exc_trot * (1.0 - a) * fade,
                a * inh_walk + b * (inh_pace - inh_walk),
                b * ipsi_pace,
                b,
                1.0 + a * (scale_walk - 1.0) + b * (scale_pace - scale_walk))


@register
class GatedUnloading(Block):
    """Liftoff drive with a gated load pathway: y = mu_PEP (1 - k mu_Load).

    k = 1 is the network of experiment A (mu_PEP AND NOT mu_Load, section 7.1.1; with k = 1
    the value is bit for bit the product with 1 - mu_Load), k = 0 that of experiment B.
    """

    type_name = "command.gated_unloading"
    kind = "math"

    inputs = {"pep": Port(unit="1", range=(0.0, 1.0), doc="mu_PEP"),
              "load": Port(unit="1", range=(0.0, 1.0), doc="mu_Load"),
              "gain": Port(unit="1", range=(0.0, 1.0), doc="k, the load pathway's gain")}
    outputs = {"y": Port(unit="1", range=(0.0, 1.0))}

    @staticmethod
    def output(pep, load, gain):
        return pep * (1.0 - gain * load)
