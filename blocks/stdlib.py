"""The standard library: small domain-free blocks, each a closed-form equation."""

from __future__ import annotations

import math

from pydantic import BaseModel, ConfigDict, Field

from .block import Block, Port, register

# "*" makes the generic blocks unit-polymorphic: they take the unit of what they are wired to
ANY = Port(unit="*", range=(-1.0, 1.0))


class _P(BaseModel):
    model_config = ConfigDict(extra="forbid")


@register
class Constant(Block):
    """y = value."""

    type_name = "constant"
    kind = "source"

    class Params(_P):
        value: float = Field(0.0, description="the constant output")

    outputs = {"y": ANY}

    @staticmethod
    def output(value):
        return value


@register
class Sine(Block):
    """y = offset + amplitude * sin(2 pi f t + phase)."""

    type_name = "sine"
    kind = "source"

    class Params(_P):
        amplitude: float = Field(1.0, description="peak amplitude")
        frequency: float = Field(1.0, ge=0.0, description="frequency [Hz]")
        phase: float = Field(0.0, description="phase [rad]")
        offset: float = Field(0.0, description="added constant")

    outputs = {"y": ANY}

    @staticmethod
    def output(t, amplitude, frequency, phase, offset):
        return offset + amplitude * math.sin(2.0 * math.pi * frequency * t + phase)


@register
class Gain(Block):
    """y = k * u."""

    type_name = "gain"

    class Params(_P):
        k: float = Field(1.0, description="gain")

    inputs = {"u": ANY}
    outputs = {"y": ANY}

    @staticmethod
    def output(u, k):
        return k * u


@register
class Sum(Block):
    """y = bias + sum of the weighted edges into u (a summing port)."""

    type_name = "sum"

    class Params(_P):
        bias: float = Field(0.0, description="added constant")

    inputs = {"u": Port(unit="*", summing=True, range=(-1.0, 1.0))}
    outputs = {"y": ANY}

    @staticmethod
    def output(u, bias):
        return bias + u


@register
class Product(Block):
    """y = a * b."""

    type_name = "product"
    inputs = {"a": ANY, "b": ANY}
    outputs = {"y": ANY}

    @staticmethod
    def output(a, b):
        return a * b


@register
class Integrator(Block):
    """x' = u, y = x (forward Euler: x[n+1] = x[n] + dt u[n]), optionally clipped."""

    type_name = "integrator"

    class Params(_P):
        x0: float = Field(0.0, description="initial value")
        lo: float = Field(-1e9, description="lower clip")
        hi: float = Field(1e9, description="upper clip")

    inputs = {"u": ANY}
    outputs = {"y": ANY}
    state = {"x": "x0"}

    @staticmethod
    def output(x):
        return x

    @staticmethod
    def update(x, u, dt, lo, hi):
        return min(hi, max(lo, x + dt * u))


@register
class Logistic(Block):
    """y = 1 / (1 + exp(-slope (u - threshold))); 0.5 at the threshold."""

    type_name = "logistic"

    class Params(_P):
        threshold: float = Field(0.0, description="input at which y = 0.5")
        slope: float = Field(1.0, description="steepness; negative flips the direction")

    inputs = {"u": ANY}
    outputs = {"y": Port(range=(0.0, 1.0)), "not_y": Port(range=(0.0, 1.0))}

    @staticmethod
    def output(u, threshold, slope):
        y = 1.0 / (1.0 + math.exp(-slope * (u - threshold)))
        return y, 1.0 - y


@register
class LeakyIntegrator(Block):
    """tau x' = u - x, y = x: the step response is 1 - exp(-t / tau)."""

    type_name = "leaky_integrator"

    class Params(_P):
        tau: float = Field(0.01, gt=0.0, description="time constant [s]")
        x0: float = Field(0.0, description="initial value")

    inputs = {"u": Port(summing=True, range=(0.0, 1.0))}
    outputs = {"y": ANY}
    state = {"x": "x0"}

    @staticmethod
    def output(x):
        return x

    @staticmethod
    def update(x, u, tau, dt):
        # exact discretisation of the linear ODE: holds for any dt / tau
        a = math.exp(-dt / tau)
        return u + (x - u) * a


@register
class Noise(Block):
    """y = u + sd * N(0, 1), white and seeded by the run's seed."""

    type_name = "noise"

    class Params(_P):
        sd: float = Field(0.0, ge=0.0, description="standard deviation, in the port's unit")

    inputs = {"u": ANY}
    outputs = {"y": ANY}

    @staticmethod
    def output(u, sd, randn):
        return u + sd * randn
