"""The AST mutator of ``benchmarks/mutation.py``: one-node mutants of a Python source file.

A mutant changes exactly one node of the module's syntax tree; its text is the original file
with that node's source span replaced by the mutated node (``ast.unparse``, in parentheses),
so every other line, comment and line number stays as it was.

Operators (:data:`FORMULA` is all of them, :data:`CALL_SITE` the last three):

=========  ======================================================================================
binop      ``+`` <-> ``-``, ``*`` <-> ``/``, ``**`` -> ``*``; ``+=`` <-> ``-=``, ``*=`` <-> ``/=``
drop       drop a term or a factor: ``a + b`` -> ``a`` and ``b``, ``a - b`` -> ``a``, ``a * b``
           -> ``a`` and ``b``, ``a / b`` -> ``a``; ``-x`` -> ``x``, ``not x`` -> ``x``
compare    ``<`` <-> ``<=``, ``>`` <-> ``>=`` (boundary) and the negation (``<`` -> ``>=``, ...);
           ``==`` <-> ``!=``, ``is`` <-> ``is not``, ``in`` <-> ``not in``; ``and`` <-> ``or``
minmax     ``min`` <-> ``max`` in any spelling (``minimum``, ``argmin``, ``amin``, methods)
const      a number ``c`` -> ``c + 1`` and ``c - 1`` (``0`` -> ``1``; ``1`` -> ``0`` and ``2``)
args       swap two adjacent positional arguments of a call (neither a literal)
kwargs     swap the values of two adjacent keyword arguments of a call (neither a literal)
names      a name (or attribute, or string subscript key) -> another of its role group that is
           bound in the same scope: ``obs`` <-> ``next_obs``, ``q`` <-> ``q_target``, ``gamma``
           <-> ``kappa`` ... (:data:`ROLE_GROUPS`)
=========  ======================================================================================

What is never mutated, and why (the harness's report repeats this):

* docstrings and every other string (messages, names, keys outside :data:`ROLE_GROUPS`),
  f-strings, type annotations and decorators: they are not formulas;
* ``raise`` and ``assert`` statements, and an ``if`` whose body only raises (a guard: its
  test is the argument check): they refuse bad input, the thesis's formulas are elsewhere;
* the bodies of validation helpers (functions named ``check*``, ``_check*``, ``_fail``, and
  the site's own ``skip`` list), and the numeric constants in the arguments of a call to one
  (the domain of an argument check); the *data* passed to a validation call is mutated, since
  its return value is the validated array the formula then uses;
* logging and progress reporting (calls to ``print``, ``progress``, ``warnings.warn``,
  ``log*``), and wall-clock timing.
"""

from __future__ import annotations

import ast
import copy
from collections.abc import Iterator
from dataclasses import dataclass

__all__ = ["FORMULA", "CALL_SITE", "ROLE_GROUPS", "Mutant", "mutants", "apply"]

FORMULA = ("binop", "drop", "compare", "minmax", "const", "args", "kwargs", "names")
CALL_SITE = ("args", "kwargs", "names")

#: Names that play the same role and that a slip of the pen confuses.
ROLE_GROUPS: tuple[tuple[str, ...], ...] = (
    ("obs", "next_obs"),  # current against next observations
    ("s", "s_next"),  # the same, as tabular states
    ("q", "q_target"),  # online against target network
    ("q_next_t", "q_next_o"),  # their values at the next observations
    ("q_next_target", "q_next_online"),
    ("gamma", "gamma_t", "kappa", "scale"),  # scalar discount, per-sample discount, bonus scale
    ("knownness", "knownness_next"),
    ("eps_t", "eps_r"),
    ("et", "er"),
    ("r_max", "v_max"),
    ("v_next", "v_max"),
    ("p", "p_hat"),
)

_VALIDATOR_PREFIXES = ("check", "_check", "as_float_array", "_finite_float_args", "_fail")
_LOGGING = {"print", "progress", "warn", "warning", "debug", "info", "exception"}
_SWAP = {ast.Add: ast.Sub, ast.Sub: ast.Add, ast.Mult: ast.Div, ast.Div: ast.Mult,
         ast.Pow: ast.Mult}  # fmt: skip
_BOUNDARY = {ast.Lt: ast.LtE, ast.LtE: ast.Lt, ast.Gt: ast.GtE, ast.GtE: ast.Gt}
_NEGATE = {ast.Lt: ast.GtE, ast.LtE: ast.Gt, ast.Gt: ast.LtE, ast.GtE: ast.Lt,
           ast.Eq: ast.NotEq, ast.NotEq: ast.Eq, ast.Is: ast.IsNot, ast.IsNot: ast.Is,
           ast.In: ast.NotIn, ast.NotIn: ast.In}  # fmt: skip
_MINMAX = {"min": "max", "max": "min", "minimum": "maximum", "maximum": "minimum",
           "argmin": "argmax", "argmax": "argmin", "amin": "amax", "amax": "amin",
           "nanmin": "nanmax", "nanmax": "nanmin"}  # fmt: skip


@dataclass(frozen=True)
class Mutant:
    """One one-node change of one file.

    Attributes
    ----------
    file : str
        Path relative to the tree's root (``tabular/rules.py``).
    line, col, end_line, end_col : int
        The changed node's span (1-based lines, 0-based columns, as :mod:`ast` gives them).
    operator : str
        One of :data:`FORMULA`.
    before, after : str
        The node's source (``ast.unparse``) before and after the change.
    source_line : str
        The stripped text of the node's first line in the original file.
    scope : str
        The enclosing function's qualified name, ``<module>`` at module level.
    run_lines : tuple of int
        The lines whose execution executes the node (its statement's, for a compound statement
        the header's), the key for the traced coverage; empty when the node runs at import
        time (module level, class bodies), where every test of the file's coverage counts.
    ordinal : int
        Index of this mutant among those of its line (0, 1, ...), in generation order.
    statement : bool
        The node is a statement (an augmented assignment), replaced without parentheses.
    """

    file: str
    line: int
    col: int
    end_line: int
    end_col: int
    operator: str
    before: str
    after: str
    source_line: str
    scope: str
    run_lines: tuple[int, ...]
    ordinal: int = 0
    statement: bool = False

    @property
    def id(self) -> str:
        """``file:line#ordinal``, stable while the file is unchanged."""
        return f"{self.file}:{self.line}#{self.ordinal}"

    @property
    def change(self) -> str:
        return f"{self.before}  =>  {self.after}"


def _validator(name: str | None) -> bool:
    return name is not None and name.startswith(_VALIDATOR_PREFIXES)


def _call_name(call: ast.Call) -> str | None:
    f = call.func
    if isinstance(f, ast.Name):
        return f.id
    if isinstance(f, ast.Attribute):
        return f.attr
    return None


def _only_raises(body: list[ast.stmt]) -> bool:
    return all(isinstance(s, ast.Raise) for s in body)


def _bound_names(fn: ast.AST) -> set[str]:
    """Names a function (or module) binds: parameters, assignment and loop targets, imports,
    nested definitions, ``with ... as`` and comprehension variables."""
    out: set[str] = set()
    if isinstance(fn, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda)):
        a = fn.args
        for arg in (*a.posonlyargs, *a.args, *a.kwonlyargs, a.vararg, a.kwarg):
            if arg is not None:
                out.add(arg.arg)
    for node in ast.walk(fn):
        if isinstance(node, ast.Name) and isinstance(node.ctx, ast.Store):
            out.add(node.id)
        elif isinstance(node, (ast.Import, ast.ImportFrom)):
            out.update((al.asname or al.name).split(".")[0] for al in node.names)
        elif isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            out.add(node.name)
        elif isinstance(node, ast.arg):
            out.add(node.arg)
    return out


def _module_names(tree: ast.Module) -> set[str]:
    """Names bound at module level (imports, definitions, assignments)."""
    out: set[str] = set()
    for stmt in tree.body:
        if isinstance(stmt, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            out.add(stmt.name)
        elif isinstance(stmt, (ast.Import, ast.ImportFrom)):
            out.update((al.asname or al.name).split(".")[0] for al in stmt.names)
        else:
            for node in ast.walk(stmt):
                if isinstance(node, ast.Name) and isinstance(node.ctx, ast.Store):
                    out.add(node.id)
    return out


def _literal(node: ast.AST) -> bool:
    return isinstance(node, (ast.Constant, ast.JoinedStr)) or (
        isinstance(node, ast.UnaryOp) and isinstance(node.operand, ast.Constant)
    )


def _partners(name: str) -> list[str]:
    out: list[str] = []
    for group in ROLE_GROUPS:
        if name in group:
            out += [g for g in group if g != name and g not in out]
    return out


class _Sites(ast.NodeVisitor):
    """Collect ``(node, scope, run_lines, operators)`` for every node a mutant may change."""

    def __init__(self, source_lines: list[str], functions: dict[str, tuple[str, ...]] | None,
                 default_ops: tuple[str, ...], skip: tuple[str, ...],
                 module_names: set[str]) -> None:  # fmt: skip
        self.lines = source_lines
        self.functions = functions
        self.default_ops = default_ops
        self.skip = skip
        self.found: list[tuple[ast.AST, str, tuple[int, ...], tuple[str, ...], set[str], bool]] = []
        self._scope: list[str] = []
        self._depth = 0  # functions entered: their bodies run when called, the rest on import
        self._bound: list[set[str]] = [module_names]
        self._run: tuple[int, ...] = ()
        self._ops: tuple[str, ...] | None = None if functions is not None else default_ops
        self._in_validator_call = False

    # -- scopes ---------------------------------------------------------------------------

    def _function(self, node: ast.FunctionDef | ast.AsyncFunctionDef) -> None:
        qual = ".".join([*self._scope, node.name])
        if node.name.startswith(("check", "_check", "_fail")) or node.name in self.skip:
            return  # a validation helper: only refuses bad input
        ops = self._ops
        if self.functions is not None and qual in self.functions:
            ops = self.functions[qual]
        # decorators, annotations and default arguments: not mutated (import-time plumbing)
        self._scope.append(node.name)
        self._bound.append(_bound_names(node) | self._bound[-1])
        saved, self._ops = self._ops, ops
        self._depth += 1
        for stmt in node.body:
            self.visit(stmt)
        self._depth -= 1
        self._ops = saved
        self._bound.pop()
        self._scope.pop()

    visit_FunctionDef = _function
    visit_AsyncFunctionDef = _function

    def visit_ClassDef(self, node: ast.ClassDef) -> None:
        self._scope.append(node.name)
        for stmt in node.body:
            self.visit(stmt)
        self._scope.pop()

    # -- statements -----------------------------------------------------------------------

    def _header(self, stmt: ast.stmt) -> tuple[int, ...]:
        body = getattr(stmt, "body", None)
        if isinstance(body, list) and body and isinstance(body[0], ast.stmt):
            end = max(stmt.lineno, body[0].lineno - 1)
        else:
            end = stmt.end_lineno or stmt.lineno
        return tuple(range(stmt.lineno, end + 1))

    def visit_Expr(self, node: ast.Expr) -> None:
        if isinstance(node.value, ast.Constant):
            return  # a docstring or a bare string
        self._statement(node)

    def visit_Raise(self, node: ast.Raise) -> None:
        return

    def visit_Assert(self, node: ast.Assert) -> None:
        return

    def visit_If(self, node: ast.If) -> None:
        if _only_raises(node.body) and not node.orelse:
            return  # a guard clause: the argument check and its error
        self._statement(node)

    def visit_AnnAssign(self, node: ast.AnnAssign) -> None:
        if node.value is not None:
            self._run = self._header(node) if self._depth else ()
            self._expr(node.value)

    def generic_visit(self, node: ast.AST) -> None:
        if isinstance(node, ast.stmt):
            self._statement(node)
        else:
            super().generic_visit(node)

    def _statement(self, stmt: ast.stmt) -> None:
        run = self._header(stmt) if self._depth else ()
        for field, value in ast.iter_fields(stmt):
            if field in ("body", "orelse", "finalbody", "handlers", "decorator_list",
                         "returns", "annotation", "type_comment"):  # fmt: skip
                continue
            for child in value if isinstance(value, list) else [value]:
                if isinstance(child, ast.AST):
                    self._run = run
                    self._expr(child)
        for field in ("body", "orelse", "finalbody"):
            for child in getattr(stmt, field, []) or []:
                self.visit(child)
        for handler in getattr(stmt, "handlers", []) or []:
            for child in handler.body:
                self.visit(child)

    # -- expressions ----------------------------------------------------------------------

    def _expr(self, node: ast.AST) -> None:
        if self._ops is None:
            return
        if isinstance(node, ast.JoinedStr):
            return
        if isinstance(node, ast.Call):
            name = _call_name(node)
            if name in _LOGGING or name == "perf_counter":
                return
            validator = _validator(name)
            self.found.append((node, ".".join(self._scope) or "<module>", self._run, self._ops,
                               self._bound[-1], self._in_validator_call))  # fmt: skip
            saved = self._in_validator_call
            self._in_validator_call = saved or validator
            for child in ast.iter_child_nodes(node):
                self._expr(child)
            self._in_validator_call = saved
            return
        if isinstance(node, ast.AST):
            self.found.append((node, ".".join(self._scope) or "<module>", self._run, self._ops,
                               self._bound[-1], self._in_validator_call))  # fmt: skip
        if isinstance(node, ast.comprehension):
            for child in (node.iter, *node.ifs):
                self._expr(child)
            return
        for child in ast.iter_child_nodes(node):
            if isinstance(child, (ast.expr_context, ast.operator, ast.cmpop, ast.boolop,
                                  ast.unaryop, ast.keyword)):  # fmt: skip
                if isinstance(child, ast.keyword):
                    self._expr(child.value)
                continue
            self._expr(child)


def _variants(node: ast.AST, ops: tuple[str, ...], bound: set[str],
              in_validator: bool) -> Iterator[tuple[str, ast.AST]]:  # fmt: skip
    """Every ``(operator, mutated copy)`` of one node."""
    if "binop" in ops and isinstance(node, ast.BinOp) and type(node.op) in _SWAP:
        yield "binop", ast.BinOp(node.left, _SWAP[type(node.op)](), node.right)
    if "drop" in ops and isinstance(node, ast.BinOp) and type(node.op) in _SWAP:
        yield "drop", node.left
        if isinstance(node.op, (ast.Add, ast.Mult)):
            yield "drop", node.right
    if "drop" in ops and isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.Not)):
        if not (isinstance(node.op, ast.USub) and isinstance(node.operand, ast.Constant)):
            yield "drop", node.operand
    if "compare" in ops and isinstance(node, ast.Compare) and len(node.ops) == 1:
        op = type(node.ops[0])
        if op in _BOUNDARY:
            yield "compare", ast.Compare(node.left, [_BOUNDARY[op]()], node.comparators)
        if op in _NEGATE:
            yield "compare", ast.Compare(node.left, [_NEGATE[op]()], node.comparators)
    if "compare" in ops and isinstance(node, ast.BoolOp):
        other = ast.Or() if isinstance(node.op, ast.And) else ast.And()
        yield "compare", ast.BoolOp(other, node.values)
    if "minmax" in ops and isinstance(node, ast.Call):
        f = node.func
        if isinstance(f, ast.Name) and f.id in _MINMAX and _MINMAX[f.id] in bound | {"min", "max"}:
            yield "minmax", ast.Call(ast.Name(_MINMAX[f.id], ast.Load()), node.args, node.keywords)
        elif isinstance(f, ast.Attribute) and f.attr in _MINMAX:
            g = ast.Attribute(f.value, _MINMAX[f.attr], ast.Load())
            yield "minmax", ast.Call(g, node.args, node.keywords)
    number = isinstance(node, ast.Constant) and type(node.value) in (int, float)
    if "const" in ops and number and not in_validator:
        c = node.value
        news = [1] if c == 0 else [0, 2] if c == 1 else [c + 1, c - 1]
        for new in news:
            new = type(c)(new)
            if new != c:
                yield "const", ast.Constant(new)
    if "args" in ops and isinstance(node, ast.Call):
        args = node.args
        for i in range(len(args) - 1):
            a, b = args[i], args[i + 1]
            if any(isinstance(x, ast.Starred) or _literal(x) for x in (a, b)):
                continue
            if ast.dump(a) == ast.dump(b):
                continue
            new = list(args)
            new[i], new[i + 1] = b, a
            yield "args", ast.Call(node.func, new, node.keywords)
    if "kwargs" in ops and isinstance(node, ast.Call):
        kws = [k for k in node.keywords if k.arg is not None]
        for i in range(len(kws) - 1):
            a, b = kws[i], kws[i + 1]
            if ast.dump(a.value) == ast.dump(b.value) or _literal(a.value) or _literal(b.value):
                continue
            new = [copy.copy(k) for k in node.keywords]
            ia, ib = node.keywords.index(a), node.keywords.index(b)
            new[ia] = ast.keyword(a.arg, b.value)
            new[ib] = ast.keyword(b.arg, a.value)
            yield "kwargs", ast.Call(node.func, node.args, new)
    if "names" in ops:
        if isinstance(node, ast.Name) and isinstance(node.ctx, ast.Load):
            for other in _partners(node.id):
                if other in bound:
                    yield "names", ast.Name(other, ast.Load())
        elif isinstance(node, ast.Attribute) and isinstance(node.ctx, ast.Load):
            for other in _partners(node.attr):
                yield "names", ast.Attribute(node.value, other, ast.Load())
        elif (isinstance(node, ast.Subscript) and isinstance(node.ctx, ast.Load)
              and isinstance(node.slice, ast.Constant)
              and isinstance(node.slice.value, str)):  # fmt: skip
            for other in _partners(node.slice.value):
                yield "names", ast.Subscript(node.value, ast.Constant(other), ast.Load())


def _aug_sites(tree: ast.AST) -> list[ast.AugAssign]:
    return [n for n in ast.walk(tree) if isinstance(n, ast.AugAssign) and type(n.op) in _SWAP]


def mutants(
    path: str,
    source: str,
    *,
    ops: tuple[str, ...] = FORMULA,
    functions: dict[str, tuple[str, ...]] | None = None,
    skip: tuple[str, ...] = (),
) -> list[Mutant]:
    """Every one-node mutant of ``source`` (the text of ``path``), in source order.

    Parameters
    ----------
    path : str
        The file's path relative to the tree's root (recorded in each mutant).
    source : str
        Its text.
    ops : tuple of str
        The operators applied everywhere (with ``functions=None``).
    functions : dict, optional
        Restrict mutation to these functions (qualified names), each with its operators.
    skip : tuple of str
        Further functions (plain names) left alone: validation helpers of this file.
    """
    tree = ast.parse(source)
    lines = source.splitlines()
    visitor = _Sites(lines, functions, ops, skip, _module_names(tree))
    for stmt in tree.body:
        visitor.visit(stmt)
    raw: list[tuple[ast.AST, str, str, str, tuple[int, ...]]] = []
    for node, scope, run, node_ops, bound, in_validator in visitor.found:
        if not hasattr(node, "lineno"):
            continue
        for op, new in _variants(node, node_ops, bound, in_validator):
            before, after = ast.unparse(node), ast.unparse(new)
            if before != after:
                raw.append((node, op, before, after, run, scope))
    # augmented assignments (``acc += x``): the operator of a statement
    allowed = {id(n) for n, *_ in visitor.found}
    for aug in _aug_sites(tree):
        if id(aug.value) not in allowed:
            continue
        ops_here = next(o for n, _, _, o, _, _ in visitor.found if n is aug.value)
        if "binop" not in ops_here:
            continue
        scope = next(s for n, s, *_ in visitor.found if n is aug.value)
        run = next(r for n, _, r, *_ in visitor.found if n is aug.value)
        new = ast.AugAssign(aug.target, _SWAP[type(aug.op)](), aug.value)
        raw.append((aug, "binop", ast.unparse(aug), ast.unparse(new), run, scope))
    raw.sort(key=lambda t: (t[0].lineno, t[0].col_offset, -(t[0].end_lineno or 0),
                            -(t[0].end_col_offset or 0), FORMULA.index(t[1]), t[3]))  # fmt: skip
    out: list[Mutant] = []
    per_line: dict[int, int] = {}
    seen: set[tuple[int, int, int, int, str]] = set()
    for node, op, before, after, run, scope in raw:
        key = (node.lineno, node.col_offset, node.end_lineno, node.end_col_offset, after)
        if key in seen:
            continue
        seen.add(key)
        k = per_line.get(node.lineno, 0)
        per_line[node.lineno] = k + 1
        out.append(Mutant(path, node.lineno, node.col_offset, node.end_lineno or node.lineno,
                          node.end_col_offset or 0, op, before, after,
                          lines[node.lineno - 1].strip(), scope, run, k,
                          isinstance(node, ast.stmt)))  # fmt: skip
    return out


def apply(source: str, m: Mutant) -> str:
    """The text of ``source`` with mutant ``m``'s node replaced (parenthesised when it is an
    expression); ``ValueError`` if the result does not parse or does not change."""
    lines = source.splitlines(keepends=True)
    starts = [0]
    for ln in lines:
        starts.append(starts[-1] + len(ln))

    def offset(line: int, col: int) -> int:
        # ast columns are UTF-8 byte offsets
        text = lines[line - 1]
        return starts[line - 1] + len(text.encode()[:col].decode())

    a, b = offset(m.line, m.col), offset(m.end_line, m.end_col)
    new = m.after if m.statement else f"({m.after})"
    text = source[:a] + new + source[b:]
    if text == source:
        raise ValueError(f"mutant {m.id} does not change {m.file}")
    try:
        ast.parse(text)
    except SyntaxError as exc:
        raise ValueError(f"mutant {m.id} ({m.change}) does not parse: {exc}") from exc
    return text
