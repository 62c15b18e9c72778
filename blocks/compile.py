"""Compiled mode: one fused step function generated from the blocks' kernels.

Lanes are unrolled into scalars, parameters become literals, states and delay lines are
indexed in one float64 array, and nothing in the loop is a dict or a Python object. The source
is written to a cache file so numba (when importable) can cache its machine code between runs;
without numba the same source runs as plain Python.
"""

from __future__ import annotations

import hashlib
import importlib.util
import math
import os
import re
import sys
from pathlib import Path

from .kernel import inline
from .plan import Plan, Ref, Term

try:  # numba is optional: the generated source is plain Python either way
    import numba
except ImportError:  # pragma: no cover - exercised only without numba
    numba = None


def _safe(text: str) -> str:
    return re.sub(r"\W", "_", text)


def _literal(value) -> str:
    if isinstance(value, tuple | list):  # a table parameter: a tuple literal
        return "(" + ", ".join(_literal(v) for v in value) + ",)"
    value = float(value)
    if math.isinf(value):
        return "math.inf" if value > 0 else "(-math.inf)"
    if math.isnan(value):
        return "math.nan"
    return repr(value)


class _Names:
    def __init__(self, plan: Plan):
        self.plan = plan
        self.index = {nid: i for i, nid in enumerate(plan.graph.nodes)}

    def signal(self, ref: Ref) -> str:
        nid, port, lane = ref
        return f"y{self.index[nid]}_{_safe(nid)}_{_safe(port)}_{lane}"

    def ring(self, base: int) -> str:
        return f"r{base}"


def generate_source(plan: Plan) -> str:
    names = _Names(plan)
    dt = plan.graph.dt
    buf_args = "".join(f", B{b}o, B{b}i" for b in range(len(plan.boundary)))
    lines = [f"def step(n, t, S, W, wrow, REC, rrow{buf_args}):"]
    body: list[str] = []

    def term_expr(term: Term) -> str:
        v = names.ring(term.ring) if term.ring is not None else names.signal(term.src)
        return v if term.weight == 1.0 else f"{v} * {_literal(term.weight)}"

    def input_expr(nid: str, port: str, lane: int) -> str:
        terms = plan.inputs_of(nid, port, lane)
        if not terms:
            default = plan.node(nid).cls.inputs[port].default
            return _literal(0.0 if default is None else default)
        return " + ".join(term_expr(t) for t in terms)

    def kernel_args(nid: str, which: str, lane: int) -> dict[str, str]:
        node = plan.node(nid)
        cls = node.cls
        args = {}
        for name in cls.kernel_args(which):
            if name in cls.inputs:
                var = f"i{names.index[nid]}_{_safe(name)}_{lane}"
                if var not in emitted_inputs:
                    body.append(f"{var} = {input_expr(nid, name, lane)}")
                    emitted_inputs.add(var)
                args[name] = var
            elif name in cls.state:
                args[name] = f"S[{plan.state_index[(nid, name, lane)]}]"
            elif name == "dt":
                args[name] = _literal(dt)
            elif name == "t":
                args[name] = "t"
            elif name == "randn":
                args[name] = f"W[wrow, {plan.noise_col[(nid, lane)]}]"
            else:
                args[name] = _literal(getattr(node.params[lane], name))
        return args

    emitted_inputs: set[str] = set()
    for b, nid in enumerate(plan.boundary):
        for ref, idx in plan.out_index.items():
            if ref[0] == nid:
                body.append(f"{names.signal(ref)} = B{b}o[{idx}]")
    for e, _lane, base in plan.rings:
        body.append(f"{names.ring(base)} = S[{base} + n % {e.delay_steps}]")
    for nid in plan.fused:
        cls = plan.node(nid).cls
        body.append(f"# {nid}: {cls.type_name}")
        for lane in range(plan.node(nid).lanes):
            targets = [names.signal((nid, p, lane)) for p in cls.outputs]
            prefix = f"k{names.index[nid]}_{lane}_"
            body += inline(cls.output, kernel_args(nid, "output", lane), targets, prefix)
    writes = []
    for nid in plan.fused:
        cls = plan.node(nid).cls
        if cls.update is None:
            continue
        body.append(f"# {nid}: update")
        for lane in range(plan.node(nid).lanes):
            targets = [f"x{names.index[nid]}_{_safe(s)}_{lane}" for s in cls.state]
            prefix = f"u{names.index[nid]}_{lane}_"
            body += inline(cls.update, kernel_args(nid, "update", lane), targets, prefix)
            writes += [f"S[{plan.state_index[(nid, s, lane)]}] = {tgt}"
                       for s, tgt in zip(cls.state, targets, strict=True)]
    body += writes
    for b, nid in enumerate(plan.boundary):
        for (bid, port, lane), idx in plan.in_index.items():
            if bid == nid:
                body.append(f"B{b}i[{idx}] = {input_expr(nid, port, lane)}")
    for e, lane, base in plan.rings:
        src = names.signal((e.src, e.src_port, e.lane_src[lane]))
        body.append(f"S[{base} + n % {e.delay_steps}] = {src}")
    for ref, col in plan.record_col.items():
        body.append(f"REC[rrow, {col}] = {names.signal(ref)}")
    body.append("return 0")
    lines += ["    " + line for line in body]
    return "import math\n\n\n" + "\n".join(lines) + "\n"


def cache_dir() -> Path:
    root = os.environ.get("BLOCKS_CACHE") or Path.home() / ".cache" / "oncilla-blocks"
    path = Path(root)
    path.mkdir(parents=True, exist_ok=True)
    return path


def compile_step(plan: Plan, use_numba: bool = True):
    """Return (step function, source, backend name)."""
    source = generate_source(plan)
    digest = hashlib.sha256(source.encode()).hexdigest()[:16]
    path = cache_dir() / f"step_{digest}.py"
    if not path.exists():
        tmp = path.with_suffix(f".{os.getpid()}.tmp")
        tmp.write_text(source)
        os.replace(tmp, path)
    name = f"blocks_step_{digest}"
    module = sys.modules.get(name)
    if module is None:
        spec = importlib.util.spec_from_file_location(name, path)
        module = importlib.util.module_from_spec(spec)
        sys.modules[name] = module  # numba's cache re-imports the module by name
        spec.loader.exec_module(module)
    if use_numba and numba is not None:
        return numba.njit(cache=True, error_model="numpy")(module.step), source, "numba"
    return module.step, source, "python"
