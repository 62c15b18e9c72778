"""Blocks: typed ports, pydantic parameters, state, and scalar kernels the compiler can fuse.

A block is a class. Its equations are two static functions on scalars, one lane at a time:

* ``output(...)`` returns the outputs (a value, or a tuple in the order of ``outputs``);
* ``update(...)`` returns the next state (a value, or a tuple in the order of ``state``).

Their argument names say what they read: an input port, a state, a parameter, ``dt`` (the
control step), ``t`` (time) or ``randn`` (one standard normal draw for this lane and step).
Feedthrough follows from that: the outputs depend directly on exactly the inputs that
``output`` names. Kernels end in one ``return`` and use only ``math``, ``min``, ``max`` and
``abs``, so the compiler can inline them into one fused step function.

Boundary blocks (the plant) are Python objects stepped outside the fused function; they
exchange values through flat float64 buffers and have no feedthrough.
"""

from __future__ import annotations

import inspect
from dataclasses import dataclass
from importlib.metadata import entry_points
from typing import Any, ClassVar

import numpy as np
from pydantic import BaseModel, ConfigDict

KINDS = ("source", "sensor", "interneuron", "direct_action", "motoneuron", "cpg", "blend",
         "output", "math", "plant")


@dataclass(frozen=True)
class Port:
    """A typed port. ``lanes=None`` means the node's own lane count."""

    unit: str = "1"
    range: tuple[float, float] = (0.0, 1.0)
    doc: str = ""
    lanes: int | None = None
    dtype: str = "f8"
    summing: bool = False       # a synapse: any number of weighted edges, summed (0 if none)
    default: float | None = None  # value of an unconnected input; None = must be connected
    private: bool = False       # analysis-only output: recorded, never wired to a controller


class NoParams(BaseModel):
    model_config = ConfigDict(extra="forbid")


class Block:
    """Base of all fusable blocks; subclasses set the class attributes below."""

    type_name: ClassVar[str] = ""
    kind: ClassVar[str] = "math"
    Params: ClassVar[type[BaseModel]] = NoParams
    inputs: ClassVar[dict[str, Port]] = {}
    outputs: ClassVar[dict[str, Port]] = {}
    # state name -> initial value: a number, or the name of a parameter holding it
    state: ClassVar[dict[str, float | str]] = {}

    output: ClassVar[Any] = None
    update: ClassVar[Any] = None

    @classmethod
    def kernel_args(cls, which: str) -> list[str]:
        fn = getattr(cls, which)
        return [] if fn is None else list(inspect.signature(fn).parameters)

    @classmethod
    def feedthrough(cls) -> list[str]:
        """Inputs that outputs depend on within the same step."""
        return [a for a in cls.kernel_args("output") if a in cls.inputs]

    @classmethod
    def is_boundary(cls) -> bool:
        return False


class BoundaryBlock(Block):
    """A block that lives outside the fused step (e.g. a physics plant).

    Per control step the scheduler calls ``read()`` (fill ``out_buffer`` with the outputs of
    this step), runs the controller, which writes ``in_buffer``, then ``advance()``, which
    applies the inputs and returns '' to go on or a status ('fell', 'error') to stop.
    Buffers are flat: each port's lanes are contiguous, ports in declaration order.
    """

    kind: ClassVar[str] = "plant"

    def __init__(self, params: BaseModel, lanes: int, dt: float):
        self.params = params
        self.lanes = lanes
        self.dt = dt
        self.out_buffer = np.zeros(sum(self.port_lanes(p, lanes)
                                       for p in self.outputs.values()))
        self.in_buffer = np.zeros(sum(self.port_lanes(p, lanes) for p in self.inputs.values()))
        self.stop_reason = ""

    @staticmethod
    def port_lanes(port: Port, node_lanes: int) -> int:
        return port.lanes or node_lanes

    @classmethod
    def is_boundary(cls) -> bool:
        return True

    @classmethod
    def feedthrough(cls) -> list[str]:
        return []

    def reset(self, seed: int) -> None:  # pragma: no cover - interface
        raise NotImplementedError

    def read(self) -> None:  # pragma: no cover - interface
        raise NotImplementedError

    def advance(self) -> str:  # pragma: no cover - interface
        raise NotImplementedError

    def extra_traces(self) -> dict[str, np.ndarray]:
        """Arrays the block logged itself (e.g. a pose log for replays), saved with the run."""
        return {}

    def close(self) -> None:
        """Release resources; called once the run ends."""


REGISTRY: dict[str, type[Block]] = {}
_ENTRY_POINTS_LOADED = False
ENTRY_POINT_GROUP = "blocks.types"


def register(cls: type[Block]) -> type[Block]:
    """Class decorator: make a block available to graph files under ``cls.type_name``."""
    if not cls.type_name:
        raise TypeError(f"{cls.__name__} has no type_name")
    if cls.kind not in KINDS:
        raise TypeError(f"{cls.__name__}.kind '{cls.kind}' is not one of {KINDS}")
    if cls.type_name in REGISTRY and REGISTRY[cls.type_name] is not cls:
        raise TypeError(f"block type '{cls.type_name}' registered twice")
    known = set(cls.inputs) | set(cls.state) | set(cls.Params.model_fields)
    known |= {"dt", "t", "randn"}
    for which in ("output", "update"):
        for arg in cls.kernel_args(which):
            if arg not in known:
                raise TypeError(f"{cls.__name__}.{which} argument '{arg}' is not an input, "
                                "state, parameter, dt, t or randn")
    if cls.state and cls.update is None and not cls.is_boundary():
        raise TypeError(f"{cls.__name__} has state but no update()")
    REGISTRY[cls.type_name] = cls
    return cls


def registry() -> dict[str, type[Block]]:
    """All block types: the standard library plus every ``blocks.types`` entry point."""
    global _ENTRY_POINTS_LOADED
    if not _ENTRY_POINTS_LOADED:
        _ENTRY_POINTS_LOADED = True
        from . import stdlib  # noqa: F401  (registers on import)

        for ep in entry_points(group=ENTRY_POINT_GROUP):
            ep.load()
    return REGISTRY
