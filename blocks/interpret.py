"""Interpreted mode: the readable reference. Calls each block's kernels lane by lane.

It walks the same plan as the compiled mode (same calls, same bindings, same slots of S and
P), so the two agree bit for bit. Slow on purpose (dicts and calls every step) but traceable:
after a step, ``last`` holds every signal of the graph by (node, port, lane).
"""

from __future__ import annotations

from .plan import Arg, Call, Plan, Ref


class InterpretedStep:
    def __init__(self, plan: Plan):
        self.plan = plan
        self.dt = plan.graph.dt
        self.last: dict[Ref, float] = {}

    @staticmethod
    def _input(arg: Arg, sig, rings, P) -> float:
        if not arg.terms:
            return arg.default
        acc = None
        for term in arg.terms:
            v = rings[term.ring] if term.ring is not None else sig[term.src]
            v = v * P[term.weight_slot]
            acc = v if acc is None else acc + v
        return acc

    def _call(self, call: Call, t, S, P, W, wrow, sig, rings):
        args = {}
        for name, arg in call.args.items():
            kind = arg.kind
            if kind == "input":
                args[name] = self._input(arg, sig, rings, P)
            elif kind == "state":
                args[name] = S[arg.index]
            elif kind == "param":
                args[name] = P[arg.index]
            elif kind == "table":
                args[name] = P[arg.index:arg.index + arg.length]
            elif kind == "state_table":   # a view: the update kernel writes S in place
                args[name] = S[arg.index:arg.index + arg.length]
            elif kind == "dt":
                args[name] = self.dt
            elif kind == "t":
                args[name] = t
            else:  # randn
                args[name] = W[wrow, arg.index]
        res = self.plan.kernel(call)(**args)
        if not call.targets:        # table states only: the returned value is discarded
            return ()
        return res if len(call.targets) > 1 else (res,)

    def __call__(self, n, t, S, P, W, wrow, REC, rrow, *buffers):
        plan = self.plan
        sig: dict[Ref, float] = {}
        for b, idx, ref in plan.boundary_reads:
            sig[ref] = buffers[2 * b][idx]
        rings = {base: S[base + n % steps] for base, steps, _, _ in plan.rings}
        for call in plan.outputs:
            res = self._call(call, t, S, P, W, wrow, sig, rings)
            for ref, value in zip(call.targets, res, strict=True):
                sig[ref] = value
        new_state = []
        for call in plan.updates:
            res = self._call(call, t, S, P, W, wrow, sig, rings)
            new_state += zip(call.targets, res, strict=True)
        for idx, value in new_state:
            S[idx] = value
        for b, idx, arg in plan.boundary_writes:
            buffers[2 * b + 1][idx] = self._input(arg, sig, rings, P)
        for base, steps, _lane, src in plan.rings:
            S[base + n % steps] = sig[src]
        for ref, col in plan.record_col.items():
            REC[rrow, col] = sig[ref]
        self.last = sig
        return 0
