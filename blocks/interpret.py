"""Interpreted mode: the readable reference. Calls each block's kernels lane by lane.

Slow on purpose (dicts and calls every step) but traceable: after a step, ``last`` holds every
signal of the graph by (node, port, lane).
"""

from __future__ import annotations

from .plan import Plan, Ref, Term


def _term_value(term: Term, sig: dict[Ref, float], rings: dict[int, float]) -> float:
    v = rings[term.ring] if term.ring is not None else sig[term.src]
    return v if term.weight == 1.0 else v * term.weight


class InterpretedStep:
    def __init__(self, plan: Plan):
        self.plan = plan
        self.dt = plan.graph.dt
        self.last: dict[Ref, float] = {}
        self._terms: dict[Ref, list[Term]] = {}
        self._params = {nid: [{k: _num(v) for k, v in p.model_dump().items()}
                              for p in plan.node(nid).params] for nid in plan.fused}

    def _input(self, nid: str, port: str, lane: int, sig, rings) -> float:
        key = (nid, port, lane)
        if key not in self._terms:
            self._terms[key] = self.plan.inputs_of(nid, port, lane)
        terms = self._terms[key]
        if not terms:
            default = self.plan.node(nid).cls.inputs[port].default
            return 0.0 if default is None else float(default)
        acc = _term_value(terms[0], sig, rings)
        for term in terms[1:]:
            acc = acc + _term_value(term, sig, rings)
        return acc

    def _args(self, nid: str, which: str, lane: int, n: int, t: float, S, W, wrow, sig, rings):
        plan = self.plan
        cls = plan.node(nid).cls
        args = {}
        for name in cls.kernel_args(which):
            if name in cls.inputs:
                args[name] = self._input(nid, name, lane, sig, rings)
            elif name in cls.state:
                args[name] = S[plan.state_index[(nid, name, lane)]]
            elif name == "dt":
                args[name] = self.dt
            elif name == "t":
                args[name] = t
            elif name == "randn":
                args[name] = W[wrow, plan.noise_col[(nid, lane)]]
            else:
                args[name] = self._params[nid][lane][name]
        return args

    def __call__(self, n, t, S, W, wrow, REC, rrow, *buffers):
        plan = self.plan
        sig: dict[Ref, float] = {}
        for b, nid in enumerate(plan.boundary):
            out = buffers[2 * b]
            for ref, idx in plan.out_index.items():
                if ref[0] == nid:
                    sig[ref] = out[idx]
        rings = {base: S[base + n % e.delay_steps] for e, _, base in plan.rings}
        for nid in plan.fused:
            cls = plan.node(nid).cls
            names = list(cls.outputs)
            for lane in range(plan.node(nid).lanes):
                res = cls.output(**self._args(nid, "output", lane, n, t, S, W, wrow, sig, rings))
                res = res if len(names) > 1 else (res,)
                for name, value in zip(names, res, strict=True):
                    sig[(nid, name, lane)] = value
        new_state = []
        for nid in plan.fused:
            cls = plan.node(nid).cls
            if cls.update is None:
                continue
            names = list(cls.state)
            for lane in range(plan.node(nid).lanes):
                res = cls.update(**self._args(nid, "update", lane, n, t, S, W, wrow, sig, rings))
                res = res if len(names) > 1 else (res,)
                for name, value in zip(names, res, strict=True):
                    new_state.append((plan.state_index[(nid, name, lane)], value))
        for idx, value in new_state:
            S[idx] = value
        for b, nid in enumerate(plan.boundary):
            into = buffers[2 * b + 1]
            for (bid, port, lane), idx in plan.in_index.items():
                if bid == nid:
                    into[idx] = self._input(nid, port, lane, sig, rings)
        for e, lane, base in plan.rings:
            S[base + n % e.delay_steps] = sig[(e.src, e.src_port, e.lane_src[lane])]
        for ref, col in plan.record_col.items():
            REC[rrow, col] = sig[ref]
        self.last = sig


def _num(value):
    """Numeric parameters reach kernels as floats, exactly as the compiled mode inlines them."""
    return float(value) if isinstance(value, int | float) else value
