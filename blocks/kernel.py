"""Inline a block's scalar kernel into generated source by rewriting its AST.

The kernel's arguments become the expressions given for them (signal variables or parameter
literals), its locals get a unique prefix, and its final ``return`` becomes an assignment to
the output (or next-state) variables. The rewritten code performs the same floating-point
operations in the same order as calling the function, which is why the interpreted and the
compiled modes agree bit for bit.
"""

from __future__ import annotations

import ast
import copy
import inspect
import textwrap
from functools import cache

ALLOWED_GLOBALS = {"math", "min", "max", "abs", "float", "int"}


class KernelError(TypeError):
    pass


@cache
def parse_kernel(fn) -> ast.FunctionDef:
    src = textwrap.dedent(inspect.getsource(fn))
    tree = ast.parse(src)
    func = tree.body[0]
    if not isinstance(func, ast.FunctionDef):
        raise KernelError(f"{fn.__qualname__}: not a plain function")
    body = func.body
    if body and isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant):
        body = body[1:]  # docstring
    if not body or not isinstance(body[-1], ast.Return) or body[-1].value is None:
        raise KernelError(f"{fn.__qualname__}: a kernel must end with 'return <values>'")
    for stmt in body[:-1]:
        for sub in ast.walk(stmt):
            if isinstance(sub, ast.Return | ast.Yield | ast.YieldFrom | ast.Lambda |
                          ast.FunctionDef | ast.Global | ast.Nonlocal | ast.Import):
                raise KernelError(f"{fn.__qualname__}: only one final return and plain "
                                  f"arithmetic are allowed, found {type(sub).__name__}")
    func.body = body
    return func


class _Rename(ast.NodeTransformer):
    def __init__(self, args: dict[str, ast.expr], local_names: set[str], prefix: str, where,
                 module_globals: dict):
        self.args, self.local_names, self.prefix, self.where = args, local_names, prefix, where
        self.module_globals = module_globals

    def visit_Name(self, node: ast.Name):
        if node.id in self.args:
            if isinstance(node.ctx, ast.Store):
                raise KernelError(f"{self.where}: assigns to its argument '{node.id}'")
            return copy.deepcopy(self.args[node.id])
        if node.id in self.local_names:
            return ast.copy_location(ast.Name(self.prefix + node.id, node.ctx), node)
        value = self.module_globals.get(node.id)
        if isinstance(value, int | float) and not isinstance(value, bool):
            return ast.copy_location(ast.Constant(float(value)), node)  # a module constant
        if node.id not in ALLOWED_GLOBALS:
            raise KernelError(f"{self.where}: uses '{node.id}', which kernels cannot see "
                              f"(allowed: {sorted(ALLOWED_GLOBALS)} and numeric module constants)")
        return node


def inline(fn, args: dict[str, str], targets: list[str], prefix: str) -> list[str]:
    """Source lines computing ``targets`` from ``fn`` with its arguments replaced by ``args``."""
    func = parse_kernel(fn)
    where = fn.__qualname__
    arg_exprs = {name: ast.parse(expr, mode="eval").body for name, expr in args.items()}
    local_names = {n.id for stmt in func.body for n in ast.walk(stmt)
                   if isinstance(n, ast.Name) and isinstance(n.ctx, ast.Store)}
    renamer = _Rename(arg_exprs, local_names, prefix, where, fn.__globals__)
    lines = [ast.unparse(renamer.visit(copy.deepcopy(stmt))) for stmt in func.body[:-1]]
    value = renamer.visit(copy.deepcopy(func.body[-1].value))
    if len(targets) > 1:
        if not isinstance(value, ast.Tuple) or len(value.elts) != len(targets):
            raise KernelError(f"{where}: must return {len(targets)} values as a tuple")
        lines += [f"{t} = {ast.unparse(v)}" for t, v in zip(targets, value.elts, strict=True)]
    else:
        lines.append(f"{targets[0]} = {ast.unparse(value)}")
    return lines
