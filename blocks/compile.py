"""Compiled mode: the plan rendered as one fused step function.

Lanes are unrolled into scalars, states and delay lines are slots of ``S``, parameters and
weights slots of ``P`` (runtime values: one compilation serves every parameter value), and
nothing in the loop is a dict or a Python object. Generated names come from indices only, so
no text of a graph file ever reaches the source. The source is written to a cache file so numba
(when importable) can cache its machine code between runs; without numba the same source runs
as plain Python.
"""

from __future__ import annotations

import hashlib
import importlib.util
import math
import os
import sys
import textwrap
import time
from dataclasses import dataclass
from pathlib import Path

from .errors import GraphError, Problem
from .kernel import inline_located, kernel_file
from .plan import Arg, Plan, Ref, structure_key

try:  # numba is optional: the generated source is plain Python either way
    import numba
except ImportError:  # pragma: no cover - exercised only without numba
    numba = None

CACHE_ENV = "BLOCKS_CACHE"
CACHE_NAME = "blocks"


def _literal(value: float) -> str:
    """A float literal (block-class constants such as an input's default, never user text)."""
    value = float(value)
    if math.isinf(value):
        return "math.inf" if value > 0 else "(-math.inf)"
    if math.isnan(value):
        return "math.nan"
    return repr(value)


class _Names:
    """Every generated name, built from indices: the one place names are made."""

    def __init__(self, plan: Plan):
        self.node = {nid: i for i, nid in enumerate(plan.graph.nodes)}
        self.port = {nid: {p: j for j, p in enumerate(n.cls.outputs)}
                     for nid, n in plan.graph.nodes.items()}
        self.inport = {nid: {p: j for j, p in enumerate(n.cls.inputs)}
                       for nid, n in plan.graph.nodes.items()}

    def signal(self, ref: Ref) -> str:
        nid, port, lane = ref
        return f"y{self.node[nid]}_{self.port[nid][port]}_{lane}"

    def input(self, nid: str, port: str, lane: int) -> str:
        return f"i{self.node[nid]}_{self.inport[nid][port]}_{lane}"

    def state(self, nid: str, k: int, lane: int) -> str:
        return f"x{self.node[nid]}_{k}_{lane}"

    def prefix(self, which: str, nid: str, lane: int) -> str:
        return f"{which[0]}{self.node[nid]}_{lane}_"

    @staticmethod
    def ring(base: int) -> str:
        return f"r{base}"


@dataclass(frozen=True)
class KernelSite:
    """Where a line of the generated step came from: a node's kernel, at its source line."""

    node: str
    type_name: str
    kernel: str      # qualified name, e.g. 'Lowpass.update'
    file: str
    line: int | None


def generate_source(plan: Plan) -> str:
    return _generate(plan)[0]


def _generate(plan: Plan) -> tuple[str, dict[int, KernelSite]]:
    """The step's source and, for each line a kernel produced, its KernelSite."""
    names = _Names(plan)
    dt = plan.graph.dt
    buf_args = "".join(f", B{b}o, B{b}i" for b in range(len(plan.boundary)))
    lines = [f"def step(n, t, S, P, W, wrow, REC, rrow{buf_args}):"]
    body: list[str] = []
    sites: dict[int, KernelSite] = {}     # index in body -> the kernel it came from
    emitted_inputs: set[str] = set()

    def input_expr(arg: Arg) -> str:
        if not arg.terms:
            return _literal(arg.default)
        parts = []
        for term in arg.terms:
            v = names.ring(term.ring) if term.ring is not None else names.signal(term.src)
            parts.append(f"{v} * P[{term.weight_slot}]")
        return " + ".join(parts)

    def render(name: str, arg: Arg, nid: str, lane: int) -> str:
        if arg.kind == "input":
            var = names.input(nid, name, lane)
            if var not in emitted_inputs:
                body.append(f"{var} = {input_expr(arg)}")
                emitted_inputs.add(var)
            return var
        return {"state": f"S[{arg.index}]", "param": f"P[{arg.index}]", "dt": _literal(dt),
                "t": "t", "randn": f"W[wrow, {arg.index}]"}[arg.kind]

    def call_lines(call, targets: list[str]) -> None:
        args = {k: render(k, a, call.node, call.lane) for k, a in call.args.items()
                if a.kind not in ("table", "state_table")}
        tables = {k: a.index for k, a in call.args.items() if a.kind == "table"}
        state_tables = {k: a.index for k, a in call.args.items() if a.kind == "state_table"}
        fn = plan.kernel(call)
        prefix = names.prefix(call.which, call.node, call.lane)
        # an update with table states only still returns a value: it is discarded
        located = inline_located(fn, args, targets or [f"{prefix}ret"], prefix, tables,
                                 state_tables, writable=call.which == "update")
        type_name = plan.graph.nodes[call.node].cls.type_name
        for text, line in located:
            sites[len(body)] = KernelSite(call.node, type_name, fn.__qualname__,
                                          kernel_file(fn), line)
            body.append(text)

    for b, idx, ref in plan.boundary_reads:
        body.append(f"{names.signal(ref)} = B{b}o[{idx}]")
    for base, steps, _lane, _src in plan.rings:
        body.append(f"{names.ring(base)} = S[{base} + n % {steps}]")
    for call in plan.outputs:
        call_lines(call, [names.signal(ref) for ref in call.targets])
    writes = []
    for call in plan.updates:
        targets = [names.state(call.node, k, call.lane) for k in range(len(call.targets))]
        call_lines(call, targets)
        writes += [f"S[{slot}] = {tgt}" for slot, tgt in zip(call.targets, targets, strict=True)]
    body += writes
    for b, idx, arg in plan.boundary_writes:
        body.append(f"B{b}i[{idx}] = {input_expr(arg)}")
    for base, steps, _lane, src in plan.rings:
        body.append(f"S[{base} + n % {steps}] = {names.signal(src)}")
    for ref, col in plan.record_col.items():
        body.append(f"REC[rrow, {col}] = {names.signal(ref)}")
    body.append("return 0")
    head = "import math\n\n\n" + "\n".join(lines) + "\n"
    where: dict[int, KernelSite] = {}
    number = head.count("\n") + 1            # the file's line of the next statement
    for i, text in enumerate(body):
        # every line of a statement is indented: an inlined 'if' block spans several
        lines.append(textwrap.indent(text, "    "))
        height = text.count("\n") + 1
        if i in sites:
            where.update(dict.fromkeys(range(number, number + height), sites[i]))
        number += height
    return "import math\n\n\n" + "\n".join(lines) + "\n", where


def cache_dir() -> Path:
    root = os.environ.get(CACHE_ENV) or Path.home() / ".cache" / CACHE_NAME
    path = Path(root)
    path.mkdir(parents=True, exist_ok=True)
    return path


def _cached_module(stem: str, source: str, names: dict | None = None):
    """Generated source as a module file of the cache folder (numba caches machine code per
    file), imported under its own name with ``names`` as globals."""
    path = cache_dir() / f"{stem}.py"
    if not path.exists():
        tmp = path.with_suffix(f".{os.getpid()}.tmp")
        tmp.write_text(source)
        os.replace(tmp, path)
    name = f"blocks_{stem}"
    module = sys.modules.get(name)
    if module is None:
        spec = importlib.util.spec_from_file_location(name, path)
        module = importlib.util.module_from_spec(spec)
        module.__dict__.update(names or {})
        sys.modules[name] = module  # numba's cache re-imports the module by name
        spec.loader.exec_module(module)
    return module


@dataclass
class Compiled:
    step: object            # the step function (a numba dispatcher, or plain Python)
    source: str
    backend: str            # 'numba' or 'python'
    digest: str             # the structure key (plan.structure_key): one compilation each
    sites: dict[int, KernelSite]   # line of the generated file -> the kernel it inlines
    path: str = ""          # the generated file


_LOADED: dict[tuple[str, bool], Compiled] = {}
_BY_DISPATCHER: dict[int, Compiled] = {}   # id(step) -> its Compiled, for warm()'s errors


def compile_step(plan: Plan, use_numba: bool = True) -> Compiled:
    """The fused step for the plan's structure (machine code cached on disk and in memory)."""
    use_numba = use_numba and numba is not None
    structure = structure_key(plan)
    if (structure, use_numba) in _LOADED:
        return _LOADED[(structure, use_numba)]
    source, sites = _generate(plan)
    digest = hashlib.sha256(source.encode()).hexdigest()[:16]
    module = _cached_module(f"step_{digest}", source)
    if use_numba:
        compiled = Compiled(numba.njit(cache=True, error_model="numpy")(module.step), source,
                            "numba", structure, sites, module.__file__)
    else:
        compiled = Compiled(module.step, source, "python", structure, sites, module.__file__)
    _LOADED[(structure, use_numba)] = compiled
    _BY_DISPATCHER[id(compiled.step)] = compiled
    return compiled


def kernel_compile_error(compiled: Compiled, exc: Exception) -> GraphError | None:
    """numba's refusal of the fused step as one located line at the kernel it inlined
    (block type, kernel, its file and line, numba's reason); None if no kernel is to blame."""
    loc = getattr(exc, "loc", None)
    if loc is None or os.path.abspath(str(loc.filename)) != os.path.abspath(compiled.path):
        return None
    site = compiled.sites.get(loc.line)
    if site is None:
        return None
    text = [ln.strip() for ln in str(exc).splitlines() if ln.strip()]
    # numba's first line names its pipeline stage; the next says what failed, and a
    # '>>> f(types)' line the signature it could not match
    reason = " ".join(ln for ln in text[1:3] if not ln.startswith("-")) or text[0]
    reason = reason.replace(">>> ", "")
    return GraphError([Problem(site.file, site.line,
                               f"block type '{site.type_name}': kernel {site.kernel} (node "
                               f"'{site.node}') passed the kernel checks but numba cannot "
                               f"compile it: {reason}")])


def warm(dispatcher, *args) -> tuple[str, float]:
    """Compile or load a numba dispatcher for these argument types: (how, seconds).

    how: 'memory' (already in this process), 'hit' (loaded from the disk cache), 'miss'
    (compiled now) or 'none' (plain Python, nothing to compile).
    """
    if numba is None or not hasattr(dispatcher, "stats"):
        return "none", 0.0
    sig = tuple(numba.typeof(a) for a in args)
    if sig in dispatcher.overloads:
        return "memory", 0.0
    start = time.perf_counter()
    hits = sum(dispatcher.stats.cache_hits.values())
    try:
        dispatcher.compile(sig)
    except numba.core.errors.NumbaError as exc:
        compiled = _BY_DISPATCHER.get(id(dispatcher))
        error = kernel_compile_error(compiled, exc) if compiled is not None else None
        if error is None:
            raise
        raise error from None
    seconds = time.perf_counter() - start
    return ("hit" if sum(dispatcher.stats.cache_hits.values()) > hits else "miss"), seconds


def generate_driver(shapes: list[tuple[int, bool]], chunk: int) -> str:
    """The compiled run loop: every boundary's LoopIO and the fused step, ``count`` steps.

    Returns (steps done, index of the boundary that stopped or -1, its stop code); PROG[0]
    holds the steps finished so far, so an interrupt between chunks loses no count.
    """
    params = ["n0", "k0", "count", "dt", "S", "P", "W", "REC", "PROG"]
    calls_read, calls_write, calls_check, bufs = [], [], [], []
    for b, (n_args, external) in enumerate(shapes):
        extra = "".join(f", A{b}_{j}" for j in range(n_args))
        params += [f"B{b}o", f"B{b}i"]
        params += [f"X{b}a", f"X{b}b", f"R{b}"] if external else []
        params += [f"A{b}_{j}" for j in range(n_args)]
        bufs.append(f"B{b}o, B{b}i")
        calls_read.append(f"        read{b}(B{b}o{extra})")
        calls_write.append(f"        c = write{b}(B{b}i{extra})\n"
                           f"        if c != 0:\n            return k + 1, {b}, c")
        ext = f"        for _r in range(R{b}):\n            external{b}(X{b}a, X{b}b)\n"
        calls_check.append((ext if external else "") + f"        c = check{b}({extra[2:]})\n"
                           f"        if c != 0:\n            return k + 1, {b}, c")
    buf_args = "".join(f", {b}" for b in bufs)
    lines = [f"def drive({', '.join(params)}):",
             "    for k in range(count):",
             "        n = n0 + k",
             *calls_read,
             f"        step(n, n * dt, S, P, W, n % {chunk}, REC, k0 + k{buf_args})",
             *calls_write,
             *calls_check,
             "        PROG[0] = k0 + k + 1   # steps finished, readable after a Ctrl-C",
             "    return count, -1, 0"]
    return "\n".join(lines) + "\n"


_DRIVERS: dict[str, object] = {}


def _source_stamp(fn) -> str:
    """A hash of the file defining ``fn``: a cached loop that inlined it must follow edits."""
    import inspect

    try:
        return hashlib.sha256(Path(inspect.getsourcefile(fn)).read_bytes()).hexdigest()[:12]
    except (OSError, TypeError):
        return "nosource"


def compile_driver(step, digest: str, loops: list, chunk: int):
    """A numba run loop around the step of structure ``digest`` for these boundary LoopIOs.

    Written to the cache folder like the step, so its machine code is cached too: its name
    covers the step's structure, the loop's shape and the source of every function it calls.
    """
    shapes = [(len(lp.args), lp.external is not None) for lp in loops]
    source = generate_driver(shapes, chunk)
    stamps = [_source_stamp(f) for lp in loops for f in (lp.read, lp.write, lp.check)]
    key = hashlib.sha256("|".join([source, digest, *stamps,
                                   *(repr(lp.external) for lp in loops)]).encode()
                         ).hexdigest()[:16]
    if key in _DRIVERS:
        return _DRIVERS[key]
    names = {"step": step}
    for b, lp in enumerate(loops):
        names.update({f"read{b}": lp.read, f"write{b}": lp.write, f"check{b}": lp.check,
                      f"external{b}": lp.external})
    module = _cached_module(f"drive_{key}", source, names)
    driver = numba.njit(cache=True, error_model="numpy")(module.drive)
    _DRIVERS[key] = driver
    return driver
