"""The ``simlemma`` command line.

Sub-commands: ``bounds`` (every bound side by side), ``witness`` (build a tightness witness;
``--save`` writes its two models as ``.npz`` files), ``compare`` (two models from ``.npz``
files), ``figures`` (regenerate the plots). Bad input is a usage error: a message naming the
argument and value on standard error, exit status 2.
"""

from __future__ import annotations

import argparse
import difflib
import errno
import importlib
import importlib.util
import itertools
import json
import math
import os
import re
import signal
import sys
import warnings
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any, NoReturn

import numpy as np

NOTATION = """\
notation:
  gamma   discount factor in [0, 1)
  eps_t   L1 distance between next-state distributions, in [0, 2] (Eq. 4.2);
          total variation is eps_t / 2. For the options bounds eps_t is instead the
          per-entry error of the multi-time models (Eq. B.1), in [0, gamma].
  eps_r   sup-norm reward error (Eq. 4.3), in [0, r_max]
  r_max   rewards lie in [0, r_max]; V_MAX = r_max / (1 - gamma)
  v_max   a known bound on every value (Theorem 2, Sec. 4.2)
  H       horizon of the undiscounted finite-horizon setting (appendix B.2)
  n       number of (abstract) states of the options setting (Sec. 4.1.6, appendix B.3)
All bounds bound |V^pi(s) - V_hat^pi(s)| for every state and policy."""

#: What a sub-command's help says instead of repeating :data:`NOTATION`.
SEE_NOTATION = "notation (gamma, eps_t, eps_r, r_max, v_max, H, n): see simlemma --help"


#: Modules of ``simlemma_app.commands`` that add sub-commands (in this order) when present.
_COMMAND_MODULES = ("worst_case", "explore", "bench", "check", "paper", "deep", "validate")


class UsageError(Exception):
    """Bad command-line input; reported with exit status 2."""


# ---------------------------------------------------------------- paths (checked up front)
def _writable(directory: Path) -> bool:
    """Whether files can be created in ``directory`` (a hook for the tests: root passes every
    permission check, so an unwritable directory cannot be made for real there)."""
    return os.access(directory, os.W_OK | os.X_OK)


def _readable(path: Path) -> bool:
    """Whether ``path`` can be read (a hook for the tests, as :func:`_writable`)."""
    return os.access(path, os.R_OK)


def _check_creatable(path: Path, shown: str) -> None:
    """``path`` does not exist: its nearest existing ancestor must be a writable directory."""
    for ancestor in path.parents:
        if ancestor.exists():
            if not ancestor.is_dir():
                raise UsageError(f"{shown}: {str(ancestor)!r} is a file, not a directory")
            if not _writable(ancestor):
                raise UsageError(f"{shown}: directory {str(ancestor)!r} is not writable")
            return


#: The outputs this invocation chose (path -> option), registered by :func:`output_dir` and
#: :func:`output_file`, and the directories it may create for them: a write that fails is
#: reported with its option, and a failed or interrupted run removes what it created and left
#: empty (:func:`_remove_created`).
_OUTPUTS: dict[Path, str] = {}
_CREATED: list[Path] = []


def _register(p: Path, option: str, is_dir: bool) -> None:
    _OUTPUTS[p.absolute()] = option
    first = None  # the highest directory that does not exist yet
    for d in ([p] if is_dir else []) + list(p.parents):
        if d.exists():
            break
        first = d
    if first is not None and first.absolute() not in _CREATED:
        _CREATED.append(first.absolute())


def _remove_created() -> None:
    """Remove the directories this run created (under its outputs) that hold no file."""
    for top in _CREATED:
        if not top.is_dir():
            continue
        for d, _dirs, _files in sorted(os.walk(top, topdown=False), reverse=True):
            try:
                os.rmdir(d)  # only an empty directory goes
            except OSError:
                pass


def _option_of(filename: str | None) -> tuple[str, Path] | None:
    """The registered output (option, path) that ``filename`` is, or lies under."""
    if not filename:
        return None
    f = Path(filename).absolute()
    best = None
    for path, option in _OUTPUTS.items():
        if f == path or path in f.parents:
            if best is None or len(str(path)) > len(str(best[1])):
                best = (option, path)
    return best


def output_dir(path: str | os.PathLike[str], option: str) -> Path:
    """Check, before any computation, that ``path`` (the value of ``option``) is a writable
    directory or can be created as one; raises :class:`UsageError` naming both otherwise.

    ``output_dir(args.out, "--out")`` returns ``Path(args.out)``; nothing is created. The path
    is registered, so that a write under it that fails later names ``option``.
    """
    p = Path(path)
    shown = f"{option} {str(path)!r}"
    if p.exists():
        if not p.is_dir():
            raise UsageError(f"{shown} exists and is not a directory")
        if not _writable(p):
            raise UsageError(f"{shown}: directory is not writable")
    else:
        _check_creatable(p, shown)
    _register(p, option, is_dir=True)
    return p


def output_file(path: str | os.PathLike[str], option: str) -> Path:
    """Check, before any computation, that a file can be written at ``path`` (the value of
    ``option``; written atomically, so its directory must be writable; missing parent
    directories must be creatable); raises :class:`UsageError` naming both otherwise."""
    p = Path(path)
    shown = f"{option} {str(path)!r}"
    if p.is_dir():
        raise UsageError(f"{shown} is a directory, expected a file name")
    if p.exists() or p.is_symlink():
        if not _writable(p.parent):
            raise UsageError(f"{shown}: directory {str(p.parent)!r} is not writable")
    else:
        _check_creatable(p, shown)
    _register(p, option, is_dir=False)
    return p


def load_npy(path: str | os.PathLike[str], label: str) -> np.ndarray:
    """The array in the ``.npy`` file ``path`` (the value of ``label``), never unpickled; a
    :class:`UsageError` naming both for a missing, unreadable, empty, truncated or non-``.npy``
    file (an ``.npz`` archive, text) or an object array."""
    p = input_file(path, label)
    shown = f"{label} {str(path)!r}"
    with open(p, "rb") as f:
        magic = f.read(6)
    if magic[:4] == b"PK\x03\x04":
        raise UsageError(f"{shown} is an .npz archive, expected one .npy array (numpy.save)")
    if magic != b"\x93NUMPY":
        raise UsageError(f"{shown} is not an .npy file (numpy.save's format)")
    try:
        return np.load(p, allow_pickle=False)
    except (OSError, ValueError, EOFError) as exc:
        if "allow_pickle" in str(exc):
            raise UsageError(f"{shown} holds an object (pickled) array, which is never loaded; "
                             "save a numeric array") from exc  # fmt: skip
        raise UsageError(f"{shown}: cannot read it as .npy: {exc}") from exc


def input_file(path: str | os.PathLike[str], label: str) -> Path:
    """``path`` (the value of ``label``) as an existing, readable regular file, or a
    :class:`UsageError` saying which of those it is not."""
    p = Path(path)
    shown = f"{label} {str(path)!r}"
    if p.is_dir():
        raise UsageError(f"{shown} is a directory, expected a file")
    if not p.exists():
        raise UsageError(f"{label}: no such file {str(path)!r}")
    if not _readable(p):
        raise UsageError(f"{shown} is not readable (permission denied)")
    return p


def _close(name: str, valid: Sequence[str]) -> str:
    """``"; did you mean 'a', 'b'?"`` (at most three close matches), or ``""``."""
    near = difflib.get_close_matches(name, list(valid), n=3, cutoff=0.5)
    return f"; did you mean {', '.join(map(repr, near))}?" if near else ""


def names_option(text: str | None, option: str, valid: Sequence[str], what: str,
                 listing: str) -> list[str] | None:
    """The names in the comma-separated value ``text`` of ``option`` (``None`` when it was not
    given), each one of ``valid``. An empty value, an empty item or an unknown name is a
    :class:`UsageError` of one short line: the culprit, up to three close matches and where the
    valid names are listed (``listing``), never the whole list."""
    if text is None:
        return None
    items = [t.strip() for t in text.split(",")]
    if not any(items):
        raise UsageError(f"{option} {text!r} names no {what} (see {listing})")
    if not all(items):
        raise UsageError(f"{option} {text!r} has an empty item: give {what}s separated by "
                         "commas")
    bad = [t for t in items if t not in valid]
    if bad:
        raise UsageError(f"{option}: unknown {what} {_clip(bad[0])!r}"
                         + (f" (and {len(bad) - 1} more)" if len(bad) > 1 else "")
                         + _close(bad[0], valid) + f" (see {listing})")
    return items


def _clip(text: str, limit: int = 60) -> str:
    return text if len(text) <= limit else text[: limit - 3] + "..."


def _clip_path(text: str, limit: int) -> str:
    """A path of at most ``limit`` characters: its start and its end (the file's name)."""
    if len(text) <= limit:
        return text
    head = (limit - 3) // 3
    return text[:head] + "..." + text[-(limit - 3 - head):]


#: The longest error line the command prints, its prefix (``simlemma CMD: error:`` and a
#: space) included.
MAX_LINE = 200


def short_message(msg: str, limit: int = 170) -> str:
    """A message for the terminal: one line of at most ``limit`` characters; a longer one keeps
    its head (what went wrong and where) and its tail (the reason), never a dump of an
    input."""
    msg = " ".join(str(msg).split())
    if len(msg) <= limit:
        return msg
    tail = max(20, limit * 2 // 5)
    return msg[: limit - tail - 5] + " ... " + msg[-tail:]


_INVALID_CHOICE = re.compile(r"(argument [^:]+): invalid choice: '([^']*)' \(choose from (.*)\)")


class _Parser(argparse.ArgumentParser):
    """argparse, reporting a usage error in one line (``simlemma CMD: error: ...``, exit 2)
    instead of the usage block; ``--help`` still shows it. Sub-parsers are of this class too.
    An invalid choice names up to three close matches, not every choice."""

    def error(self, message: str) -> NoReturn:
        m = _INVALID_CHOICE.match(message)
        if m:
            choices = [c.strip().strip("'") for c in m.group(3).split(",")]
            message = f"{m.group(1)}: invalid choice {_clip(m.group(2))!r}" + _close(
                m.group(2), choices)
        head, hint = f"{self.prog}: error: ", f" (see {self.prog} --help)"
        self.exit(2, head + short_message(message, MAX_LINE - len(head) - len(hint)) + hint + "\n")


def _list(kind: Callable[[str], Any], label: str) -> Callable[[str], list[Any]]:
    def parse(text: str) -> list[Any]:
        items = [t.strip() for t in text.split(",")]
        if not any(items):
            raise argparse.ArgumentTypeError(f"expected a comma-separated list of {label}")
        if not all(items):
            raise argparse.ArgumentTypeError(
                f"{text!r} has an empty item: expected a comma-separated list of {label}"
            )
        out = []
        for t in items:
            try:
                out.append(kind(t))
            except (ValueError, OverflowError) as exc:
                raise argparse.ArgumentTypeError(f"{t!r} is not {label}") from exc
        return out

    return parse


def _int(text: str) -> int:
    value = float(text)
    if not math.isfinite(value) or value != int(value):  # inf, 1e400, nan, 2.5
        raise ValueError(text)
    return int(value)


_floats = _list(float, "a number")
_ints = _list(_int, "an integer")


def _fmt(x: float) -> str:
    return f"{x:.6g}"


# ---------------------------------------------------------------- bounds
def _bound_rows(args: argparse.Namespace) -> list[dict[str, Any]]:
    from simlemma import bounds as b

    if args.gamma is None and args.horizon is None:
        raise UsageError(
            "give --gamma (discounted bounds) and/or --horizon (finite-horizon bounds)"
        )
    if args.n_states is not None and args.gamma is None:
        raise UsageError("--n-states (options bounds) needs --gamma")
    if args.v_max is not None and args.gamma is None:
        raise UsageError("--v-max (Theorem 2) needs --gamma")
    info = {i.name: i for i in b.BOUND_INFO}
    rows: list[dict[str, Any]] = []

    def add(
        p: dict[str, Any],
        name: str,
        ref_name: str,
        value: float | None,
        ref: float | None,
        note: str = "",
    ) -> None:
        sharp_name = info[name].sharp
        sharp = None if value is None else float(b.BOUNDS[sharp_name](**p))
        rows.append(
            {
                "params": p,
                "bound": name,
                "reference": info[name].reference,
                "value": value,
                "sharp_bound": sharp_name,
                "sharp": sharp,
                "over_sharp": None if value is None or not sharp else value / sharp,
                "compared_to": ref_name,
                "ratio": None if value is None or not ref else value / ref,
                "note": note,
            }
        )

    def grid(**axes: list[Any]) -> list[dict[str, Any]]:
        return [dict(zip(axes, c, strict=True)) for c in itertools.product(*axes.values())]

    err = {"eps_t": args.eps_t, "eps_r": args.eps_r}
    if args.gamma is not None:
        for p in grid(gamma=args.gamma, **err, r_max=args.r_max):
            c = b.classic(**p)
            add(p, "classic", "classic", c, c)
            add(p, "tight", "classic", b.tight(**p), c)
            loss = b.optimal_policy_loss(**p)
            add(p, "optimal_policy_loss", "optimal_policy_loss", loss, loss)
    if args.v_max is not None:
        for p in grid(gamma=args.gamma, **err, v_max=args.v_max):
            cv = b.classic_vmax(**p)
            add(p, "classic_vmax", "classic_vmax", cv, cv)
            add(p, "tight_vmax", "classic_vmax", b.tight_vmax(**p), cv)
    if args.horizon is not None:
        for p in grid(horizon=args.horizon, **err, r_max=args.r_max):
            cf = b.classic_finite(**p)
            add(p, "classic_finite", "classic_finite", cf, cf)
            add(p, "tight_finite", "classic_finite", b.tight_finite(**p), cf)
    if args.n_states is not None:
        for p in grid(gamma=args.gamma, **err, n_states=args.n_states, r_max=args.r_max):
            if p["eps_t"] > p["gamma"]:
                note = "n/a: per-entry eps_t of multi-time models must be <= gamma"
                add(p, "options_classic", "options_classic", None, None, note)
                add(p, "options_tight", "options_classic", None, None, note)
                continue
            oc = b.options_classic(**p)
            add(p, "options_classic", "options_classic", oc, oc)
            add(p, "options_tight", "options_classic", b.options_tight(**p), oc)
    return rows


def _print_bound_table(rows: list[dict[str, Any]]) -> None:
    keys: list[str] = []
    for r in rows:
        keys.extend(k for k in r["params"] if k not in keys)
    head = [*keys, "bound", "value", "sharp", "value/sharp", "ratio", "vs", "thesis"]
    table = []
    for r in rows:
        table.append(
            [
                *(_fmt(r["params"][k]) if k in r["params"] else "" for k in keys),
                r["bound"],
                "n/a" if r["value"] is None else _fmt(r["value"]),
                "n/a" if r["sharp"] is None else _fmt(r["sharp"]),
                "" if r["over_sharp"] is None else f"{r['over_sharp']:.4f}",
                "" if r["ratio"] is None else f"{r['ratio']:.4f}",
                r["compared_to"],
                r["reference"],
            ]
        )
    widths = [max(len(str(x)) for x in col) for col in zip(head, *table, strict=True)]
    print("  ".join(h.ljust(w) for h, w in zip(head, widths, strict=True)).rstrip())
    for line in table:
        print("  ".join(str(x).ljust(w) for x, w in zip(line, widths, strict=True)).rstrip())
    notes = sorted({r["note"] for r in rows if r["note"]})
    for n in notes:
        print(f"note: {n}")
    print(
        "sharp = the exact supremum under the same premises (simlemma.bounds.sharp*, attained "
        "by 'simlemma witness sharp*'); value/sharp = 1 where the printed bound is exact."
    )
    print("ratio = value / the value of the bound named in 'vs' (same parameters).")


def cmd_bounds(args: argparse.Namespace) -> int:
    rows = _bound_rows(args)
    if args.json:
        print(json.dumps(rows, indent=2))
    else:
        _print_bound_table(rows)
    return 0


# ---------------------------------------------------------------- witness
def cmd_witness(args: argparse.Namespace) -> int:
    from simlemma import witnesses as w

    kind = args.kind.replace("-", "_")
    _, required, optional = WITNESS_SPECS[args.kind]
    kwargs = {n: getattr(args, n) for n in (*required, *optional) if getattr(args, n) is not None}
    save = getattr(args, "save", None)
    if save is not None:
        if Path(save[0]).absolute() == Path(save[1]).absolute():
            raise UsageError(f"--save: M.npz and M_HAT.npz are the same file {save[0]!r}")
        save = [output_file(save[0], "--save"), output_file(save[1], "--save")]
    wit = w.WITNESSES[kind](**kwargs)
    d = wit.to_dict()
    if save is not None:
        for model, target in zip((wit.mdp, wit.mdp_hat), save, strict=True):
            target.parent.mkdir(parents=True, exist_ok=True)
            save_model(model, target)
    if args.json:
        print(json.dumps(d, indent=2))
        return 0
    given = {k: v for k, v in kwargs.items()}
    print(f"witness      {d['witness']}   ({d['reference']})")
    print("requested    " + ", ".join(f"{k}={v:g}" for k, v in given.items()) + "   (as given)")
    pr = d["premises"]
    if kind == "l1_drift_sharp":
        print(f"start state  {d['start']}   steps t={d['params']['t']}")
        print(f"exact L1     {d['distance']:.10g}   (from the chains' t-step distributions)")
        print(f"bound        {d['bound']:.10g}")
        print(f"rel. error   {d['relative_error']:.3g}")
        print(
            f"overlap      {d['overlap']:.10g}   Eq. 4.10's lower bound {d['overlap_bound']:.10g}"
        )
        print(f"measured     eps_t={pr['eps_t']:.6g}   (of the two chains built)")
        with np.printoptions(precision=6, suppress=True):
            print(f"chain[s, s'] =\n{wit.chain}\nchain_hat[s, s'] =\n{wit.chain_hat}")
        return 0
    policy = f"   policy {d['policy']}"
    if "policy_hat" in d:
        policy += f" (optimal in mdp), policy_hat {d['policy_hat']} (optimal in mdp_hat)"
    print(f"start state  {d['start']}{policy}")
    what = "loss V^policy - V^policy_hat in mdp" if "policy_hat" in d else "value gap"
    print(f"exact gap    {d['gap']:.10g}   ({what}, computed from the two models)")
    print(f"bound        {d['bound']:.10g}")
    print(f"rel. error   {d['relative_error']:.3g}")
    extra = ""
    if "optimality_gap" in pr:
        extra = f"  optimality gap {pr['optimality_gap']:.3g}"
    print(
        f"measured     eps_t={pr['eps_t']:.6g}  eps_r={pr['eps_r']:.6g}  rewards in "
        f"[{pr['reward_min']:.6g}, {pr['reward_max']:.6g}]  max value {pr['value_max']:.6g}"
        f"{extra}   (of the two models built)"
    )
    with np.printoptions(precision=6, suppress=True):
        for label in ("mdp", "mdp_hat"):
            m = getattr(wit, label)
            print(f"{label}.P[s, a, s'] =\n{m.P}")
            print(f"{label}.R[s, a] =\n{m.R}")
    if save is not None:
        print(f"saved        mdp to {str(save[0])!r}, mdp_hat to {str(save[1])!r}   (simlemma "
              "compare M.npz M_HAT.npz reads them)")  # fmt: skip
    return 0


#: ``simlemma witness KIND``: (what it attains, required arguments, optional arguments).
WITNESS_SPECS: dict[str, tuple[str, list[str], list[str]]] = {
    "tight": ("Theorem 1 (Sec. 4.1.4)", ["gamma", "eps_t", "eps_r", "r_max"], []),
    "tight-vmax": (
        "Theorem 2 (Sec. 4.2.1); needs eps_r <= (1-gamma) v_max",
        ["gamma", "eps_t", "eps_r", "v_max"],
        [],
    ),
    "tight-finite": ("appendix B.2", ["horizon", "eps_t", "eps_r", "r_max"], []),
    "options-tight": (
        "appendix B.3.1; needs (n-1) eps_t <= gamma",
        ["gamma", "eps_t", "eps_r", "n_states", "r_max"],
        [],
    ),
    "sharp": (
        "the sharp discounted bound (Eq. 4.11; one state: eps_r/(1-gamma))",
        ["gamma", "eps_t", "eps_r", "r_max"],
        ["n_states"],
    ),
    "sharp-vmax": (
        "the sharp Theorem 2 bound min(Eq. 4.13, v_max), every eps_r",
        ["gamma", "eps_t", "eps_r", "v_max"],
        ["n_states"],
    ),
    "sharp-finite": (
        "the sharp finite-horizon bound (appendix B.2)",
        ["horizon", "eps_t", "eps_r", "r_max"],
        ["n_states"],
    ),
    "options-sharp": (
        "the sharp options bound, every eps_t (appendix B.3)",
        ["gamma", "eps_t", "eps_r", "n_states", "r_max"],
        [],
    ),
    "optimal-policy-loss-sharp": (
        "the sharp optimal-policy loss min(2 Eq. 4.11, V_MAX) (Sec. 4.1.5)",
        ["gamma", "eps_t", "eps_r", "r_max"],
        ["v_max", "slack"],
    ),
    "l1-drift-sharp": (
        "the sharp L1 drift 2(1-(1-eps_t/2)^t) and Eq. 4.10's overlap",
        ["eps_t", "t"],
        [],
    ),
}


# ---------------------------------------------------------------- model files
# The one model file format, read by _load_mdp (compare, worst-case) and written by save_model
# (witness --save): an uncompressed .npz archive of P (S, A, S) and R (S, A) float64 arrays and
# a scalar gamma (a tabular.MDP), or horizon instead of gamma (a tabular.FiniteHorizonMDP), or
# gamma and kind = 'options' (a tabular.OptionModel).

def _model_arrays(model: Any) -> dict[str, np.ndarray]:
    """The arrays of ``model`` in the model file format, in the order they are written."""
    from tabular import MDP, FiniteHorizonMDP, OptionModel

    if not isinstance(model, (MDP, FiniteHorizonMDP, OptionModel)):
        raise TypeError(f"model must be a tabular MDP, FiniteHorizonMDP or OptionModel, got "
                        f"{type(model).__name__}")  # fmt: skip
    arrays = {"P": np.asarray(model.P, dtype=np.float64),
              "R": np.asarray(model.R, dtype=np.float64)}  # fmt: skip
    if isinstance(model, FiniteHorizonMDP):
        arrays["horizon"] = np.array(int(model.horizon), dtype=np.int64)
    else:
        arrays["gamma"] = np.array(float(model.gamma), dtype=np.float64)
        if isinstance(model, OptionModel):
            arrays["kind"] = np.array("options")
    return arrays


def save_model(model: Any, path: str | os.PathLike[str]) -> Path:
    """Write ``model`` (a :class:`tabular.MDP`, :class:`tabular.FiniteHorizonMDP` or
    :class:`tabular.OptionModel`) to ``path`` in the format :func:`_load_mdp` reads (arrays
    ``P``, ``R`` and ``gamma``, or ``horizon``; ``kind = 'options'`` for an option model),
    atomically, and return the path.

    The bytes depend only on the model: the archive members have a fixed order and a fixed
    timestamp (``numpy.savez`` stamps the time of writing), so the same model always gives the
    same file. ``numpy.load`` reads it like any ``.npz``.
    """
    import zipfile

    from tabular.sweep import atomic_target

    arrays = _model_arrays(model)
    p = Path(path)
    with atomic_target(p) as tmp, zipfile.ZipFile(tmp, "w", zipfile.ZIP_STORED) as archive:
        for key, array in arrays.items():
            info = zipfile.ZipInfo(f"{key}.npy", date_time=(1980, 1, 1, 0, 0, 0))
            info.external_attr = 0o644 << 16
            with archive.open(info, "w") as member:
                np.lib.format.write_array(member, array, allow_pickle=False)
    return p


# ---------------------------------------------------------------- compare
def _load_mdp(path: str, label: str):
    """An MDP (P, R, gamma), FiniteHorizonMDP (P, R, horizon) or OptionModel (P, R, gamma and
    kind='options') from an ``.npz`` file (the format :func:`save_model` writes)."""
    from tabular import MDP, FiniteHorizonMDP, OptionModel

    p = input_file(path, label)
    import zipfile
    import zlib

    if not zipfile.is_zipfile(p):  # np.load would talk about pickles for a text file
        raise UsageError(f"{label} {path!r} is not an .npz file (numpy.savez's zip of arrays)")

    def scalar(data: Any, key: str) -> Any:
        a = data[key]
        if a.shape != ():
            raise UsageError(f"{label} {path!r}: {key} must be a scalar, got an array of shape "
                             f"{a.shape}")  # fmt: skip
        return a.item()

    try:
        with np.load(p, allow_pickle=False) as data:
            files = data.files
            third = "horizon" if "horizon" in files else "gamma"
            missing = [k for k in ("P", "R", third) if k not in files]
            if missing:
                raise UsageError(
                    f"{label} {path!r} lacks array(s) {missing}; expected P (S, A, S), R (S, A), "
                    f"and gamma (scalar) or horizon (integer); found {files}"
                )
            if third == "horizon":
                return FiniteHorizonMDP(data["P"], data["R"], scalar(data, "horizon"))
            kind = str(data["kind"]) if "kind" in files else "mdp"
            if kind == "options":
                return OptionModel(data["P"], data["R"], scalar(data, "gamma"))
            if kind != "mdp":
                raise UsageError(f"{label} {path!r}: kind must be 'mdp' or 'options', got {kind!r}")
            return MDP(data["P"], data["R"], scalar(data, "gamma"))
    except UsageError:
        raise
    except (OSError, ValueError, TypeError, EOFError, zipfile.BadZipFile, zlib.error) as exc:
        if "allow_pickle" in str(exc):  # never loaded: unpickling runs code
            raise UsageError(f"{label} {path!r} holds an object (pickled) array, which is never "
                             "loaded; save numeric arrays") from exc  # fmt: skip
        if isinstance(exc, (ValueError, TypeError)):
            kind = TypeError if isinstance(exc, TypeError) else ValueError
            raise kind(f"{label} {path!r}: {exc}") from exc
        raise UsageError(f"{label}: cannot read {path!r} as .npz: {exc}") from exc


def cmd_compare(args: argparse.Namespace) -> int:
    from simlemma.compare import compare

    m = _load_mdp(args.model, "M")
    m_hat = _load_mdp(args.model_hat, "M_HAT")
    policy = None
    if args.policy is not None:
        policy = load_npy(args.policy, "--policy")
    res = compare(m, m_hat, policy, r_max=args.r_max)
    if args.json:
        print(json.dumps(res.to_dict(), indent=2))
        return 0
    S = m.n_states
    horizon = "" if res.horizon is None else f"  horizon={res.horizon}"
    gamma = "" if res.gamma is None else f"  gamma={res.gamma}"
    print(f"setting={res.setting}  S={S}  A={m.P.shape[1]}{gamma}{horizon}")
    kind = "per-entry, Eq. B.1" if res.setting == "options" else "L1"

    def vm(x: float | None) -> str:
        return "" if x is None else f"  v_max={_fmt(x)}"

    print(
        f"premises (every policy):  eps_t={_fmt(res.eps_t)} ({kind})  "
        f"eps_r={_fmt(res.eps_r)}{vm(res.v_max)}"
    )
    print(
        f"premises (this policy):   eps_t={_fmt(res.eps_t_policy)} ({kind})  "
        f"eps_r={_fmt(res.eps_r_policy)}{vm(res.v_max_policy)}"
    )
    shift = float(res.reward_shift)
    shifted = "rewards not shifted" if shift == 0 else f"rewards shifted by {_fmt(-shift + 0.0)}"
    print(f"{shifted}; r_max={_fmt(res.r_max)}")
    print(f"max |V - V_hat| = {_fmt(res.max_gap)} at state {res.worst_state}")
    print(f"{'state':>5}  {'V':>12}  {'V_hat':>12}  {'gap':>12}")
    for s in range(min(S, 20)):
        print(f"{s:>5}  {_fmt(res.v[s]):>12}  {_fmt(res.v_hat[s]):>12}  {_fmt(res.gap[s]):>12}")
    if S > 20:
        print(f"... ({S - 20} more states; use --json)")
    head = ["bound", "premises", "value", "sharp", "measured", "slack", "sharp slack",
            "measured/bound"]  # fmt: skip

    def slack(x: float, scale: float) -> str:  # rounding-level slack (1e-12 relative) is 0
        return _fmt(0.0 if abs(x) <= 1e-12 * scale else x)

    table = [
        [c.name, c.premises, _fmt(c.value), _fmt(c.sharp), _fmt(c.measured),
         slack(c.slack, c.value), slack(c.sharp_slack, c.sharp),
         f"{c.ratio:.4f}" + ("" if c.holds else "  VIOLATED")]  # fmt: skip
        for c in res.checks
    ]
    widths = [max(len(x) for x in col) for col in zip(head, *table, strict=True)]
    for line in (head, *table):
        print("  ".join(x.ljust(w) for x, w in zip(line, widths, strict=True)).rstrip())
    print(
        "sharp = the exact supremum of the same quantity over every pair of models of this size "
        "(for the policy loss: of any size) within the same premises; sharp slack = sharp - "
        "measured (how far this pair is from the worst one), slack - sharp slack = how loose "
        "the bound itself is; slacks below 1e-12 relative (rounding) print as 0."
    )
    return 0


# ---------------------------------------------------------------- figures
def _figure_progress(width: int) -> Callable[[str, float, list[Path]], None]:
    """One stderr line per written figure: name (padded to ``width``), wall time, its files
    (``a.png, .pdf``), in aligned columns."""

    def report(name: str, seconds: float, paths: list[Path]) -> None:
        files = ", ".join([str(paths[0]), *(p.suffix for p in paths[1:])])
        print(f"{name:<{width}}  {seconds:6.1f} s  {files}", file=sys.stderr, flush=True)

    return report


def _figures_help() -> dict[str, str]:
    """Description and epilog of ``simlemma figures --help``; the epilog lists every figure of
    :data:`simlemma_app.figures.FIGURES` with its one-line description."""
    import textwrap

    from .figures import FIGURES

    description = textwrap.fill(
        "Regenerate the figures of simlemma_app.figures with their default parameters, each as "
        "NAME.png and NAME.pdf in --out: every figure, or those named by --only. As each figure "
        "is written, a line with its name, wall time and files goes to standard error, then a "
        "total; standard output lists the written files.",
        79,
    )
    width = max(len(name) for name in FIGURES) + 2
    lines = ["figures (the names --only takes):"]
    for name, entry in FIGURES.items():
        lines += textwrap.wrap(
            entry.description, 79, initial_indent=f"  {name:<{width}}",
            subsequent_indent=" " * (width + 2),
        )
    return {"description": description, "epilog": "\n".join(lines)}


def cmd_figures(args: argparse.Namespace) -> int:
    import time

    from . import figures

    only = names_option(args.only, "--only", list(figures.FIGURES), "figure name",
                        "simlemma figures --help")
    output_dir(args.out, "--out")
    width = max(len(n) for n in (only or figures.FIGURES))
    start = time.perf_counter()
    paths = figures.write_figures(args.out, only=only, on_written=_figure_progress(width))
    n_figures = len({p.stem for p in paths})
    print(
        f"{n_figures} figure{'s' * (n_figures != 1)} ({len(paths)} files) in "
        f"{time.perf_counter() - start:.1f} s",
        file=sys.stderr,
        flush=True,
    )
    for p in paths:
        print(p)
    return 0


# ---------------------------------------------------------------- parser
def build_parser() -> argparse.ArgumentParser:
    fmt = argparse.RawDescriptionHelpFormatter
    parser = _Parser(
        prog="simlemma",
        description="Simulation-lemma bounds, tightness witnesses and model comparison "
        "(thesis chapter 4 and appendix B), the claims ledger, the exploration agents, the "
        "deep-RL layer and its validation runs.",
        epilog=NOTATION,
        formatter_class=fmt,
    )
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    pb = sub.add_parser(
        "bounds",
        help="table of every applicable bound side by side",
        description="Print every applicable bound on |V^pi - V_hat^pi| (and Sec. 4.1.5's "
        "optimal-policy loss) for the given errors, with its ratio to the classic bound of its "
        "setting (Eq. 4.4, appendix B.2's classic finite-horizon bound, or Abel et al.'s "
        "options bound) and its family's sharp bound: the exact supremum under the same "
        "premises (attained by 'simlemma witness sharp*'). Every numeric option takes a "
        "comma-separated list; the table covers every combination (a sweep).",
        epilog=SEE_NOTATION,
        formatter_class=fmt,
    )
    pb.add_argument("--gamma", type=_floats, help="discount(s) in [0, 1)")
    pb.add_argument("--eps-t", type=_floats, required=True, help="L1 transition error(s) in [0, 2]")
    pb.add_argument("--eps-r", type=_floats, required=True, help="reward error(s) in [0, r_max]")
    pb.add_argument("--r-max", type=_floats, default=[1.0], help="reward upper end(s) (default 1)")
    pb.add_argument("--v-max", type=_floats, help="known value bound(s): adds Theorem 2")
    pb.add_argument("--horizon", type=_ints, help="horizon(s) H >= 1: adds appendix B.2's bounds")
    pb.add_argument(
        "--n-states", type=_ints, help="number(s) of states n >= 2: adds the options bounds"
    )
    pb.add_argument("--json", action="store_true", help="emit the rows as JSON")
    pb.set_defaults(func=cmd_bounds)

    pw = sub.add_parser(
        "witness",
        help="build the MDP pair that attains a tight or sharp bound",
        description="Build the model pair attaining a tight bound, or the sharp bound (the "
        "exact supremum) of a family in every regime, compute its exact value gap from the "
        "models, and print it next to the bound; --json emits both models' arrays, --save "
        "writes them as model files ('simlemma compare' and 'simlemma worst-case' read them).",
        epilog=SEE_NOTATION,
        formatter_class=fmt,
    )
    wsub = pw.add_subparsers(dest="kind", required=True, metavar="KIND")
    helps = {
        "gamma": (float, "discount in [0, 1)"),
        "eps_t": (float, "transition error: L1 in [0, 2] (options: per-entry, <= gamma)"),
        "eps_r": (float, "reward error in [0, r_max] (or [0, v_max])"),
        "r_max": (float, "reward upper end (default 1)"),
        "v_max": (float, "value bound V_MAX > 0"),
        "horizon": (_int, "horizon H >= 1"),
        "n_states": (_int, "number of states (options: n >= 2)"),
        "t": (_int, "number of steps t >= 0"),
        "slack": (float, "c is raised by slack >= 0, so policy_hat is strictly optimal"),
    }
    optional_helps = {
        "n_states": "number of states >= 1 of the pair (default: 2; 1 gives the one-state "
        "supremum)",
        "v_max": "use Theorem 2's premises (values in [0, v_max]) instead of r_max",
        "slack": "raise the estimate's reward c of action b by slack >= 0 (default 0, a tie): "
        "policy_hat becomes strictly optimal and the loss falls short by slack/(1-g+g eps_t/2)",
    }
    for kind, (ref, names, optional) in WITNESS_SPECS.items():
        pk = wsub.add_parser(
            kind, help=ref, description=f"Witness for {ref}.", epilog=SEE_NOTATION,
            formatter_class=fmt,
        )
        for name in names:
            typ, text = helps[name]
            flag = "--" + name.replace("_", "-")
            if name == "r_max":
                pk.add_argument(flag, type=typ, default=1.0, help=text)
            else:
                pk.add_argument(flag, type=typ, required=True, help=text)
        for name in optional:
            pk.add_argument(
                "--" + name.replace("_", "-"), type=helps[name][0], help=optional_helps[name]
            )
        if kind != "l1-drift-sharp":  # a pair of chains, not of models
            pk.add_argument(
                "--save", nargs=2, metavar=("M.npz", "M_HAT.npz"),
                help="also write mdp and mdp_hat as model files for 'simlemma compare' and "
                "'simlemma worst-case' (arrays P, R and gamma, or horizon)",
            )
        pk.add_argument("--json", action="store_true", help="emit models, gap and bound as JSON")
        pk.set_defaults(func=cmd_witness)

    pc = sub.add_parser(
        "compare",
        help="compare a model with its estimate from .npz files",
        description="Load two models from .npz files (arrays P (S, A, S), R (S, A) and gamma; "
        "or P, R and horizon for a finite-horizon MDP; or P, R, gamma and kind='options' for "
        "multi-time option models), measure the premises eps_t (L1, Eq. 4.2; per-entry for "
        "options) and eps_r (Eq. 4.3), compute the exact value gap of a policy (default: an "
        "optimal policy of M) and every applicable bound with its slack (slack = bound - max "
        "gap; measured/bound = 1 means the bound is attained).",
        epilog=SEE_NOTATION,
        formatter_class=fmt,
    )
    pc.add_argument("model", metavar="M.npz", help="true model")
    pc.add_argument("model_hat", metavar="M_HAT.npz", help="estimated model")
    pc.add_argument("--policy", metavar="PI.npy", help="(S,) int or (S, A) float policy")
    pc.add_argument("--r-max", type=float, help="reward upper end (default: shift to the range)")
    pc.add_argument("--json", action="store_true", help="emit the full result as JSON")
    pc.set_defaults(func=cmd_compare)

    pf = sub.add_parser(
        "figures",
        help="regenerate the figures (PNG and PDF)",
        formatter_class=fmt,
        **_figures_help(),
    )
    pf.add_argument("--out", default="figures", help="output directory (default: figures)")
    pf.add_argument(
        "--only", metavar="NAMES", help="comma-separated figure names, listed below (default: all)"
    )
    pf.set_defaults(func=cmd_figures)

    # Further sub-commands live in simlemma/commands/<name>.py, each with register(subparsers).
    for name in _COMMAND_MODULES:
        if importlib.util.find_spec(f"simlemma_app.commands.{name}") is not None:
            importlib.import_module(f"simlemma_app.commands.{name}").register(sub)
    return parser


#: Exit status after an interrupt (128 + SIGINT, as a shell reports it).
INTERRUPTED = 130


def resume_note(args: argparse.Namespace, note: str) -> None:
    """Say what an interrupt of this command leaves behind (a command that resumes names the
    directory its finished work is kept in); :func:`main` prints it after ``interrupted``."""
    args.interrupt_note = note


def _interrupted(args: argparse.Namespace | None) -> int:
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # a second Ctrl-C cannot print a traceback
    _remove_created()
    name = "simlemma" if args is None else f"simlemma {args.command}"
    note = getattr(args, "interrupt_note", None) or "nothing was written"
    print(f"{name}: interrupted; {note}", file=sys.stderr)
    return INTERRUPTED


#: loky's resource tracker (a process of its own, started with this process's environment)
#: warns at its exit of the semaphores of workers that a Ctrl-C stopped, and then unlinks them:
#: cleanup it does all the same, printed after the command's one line.
_TRACKER_QUIET = "ignore::UserWarning:joblib.externals.loky.backend.resource_tracker"


def _quiet_resource_tracker() -> None:
    """Pass :data:`_TRACKER_QUIET` to the resource tracker through ``PYTHONWARNINGS``."""
    current = os.environ.get("PYTHONWARNINGS", "")
    if _TRACKER_QUIET not in current.split(","):
        os.environ["PYTHONWARNINGS"] = ",".join(x for x in (current, _TRACKER_QUIET) if x)


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``simlemma`` console script; returns the exit status."""
    try:
        parser = build_parser()
        args = parser.parse_args(argv)
    except KeyboardInterrupt:
        return _interrupted(None)
    # loky restarts a worker whose memory grew past its leak threshold (a worker that imported
    # torch for a measured claim does) after the worker finished its task, and warns; no job is
    # lost or repeated, so the warning is noise to a user of the command.
    warnings.filterwarnings(
        "ignore", message="A worker stopped while some jobs were given", category=UserWarning
    )
    _quiet_resource_tracker()
    try:
        return int(args.func(args))
    except KeyboardInterrupt:
        return _interrupted(args)
    except BrokenPipeError:  # the reader went away (`simlemma bounds ... | head`): not an error
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())  # so the final flush at exit cannot fail again
        return 0
    except (UsageError, ValueError, TypeError, KeyError) as exc:
        _remove_created()
        msg = exc.args[0] if exc.args else str(exc)
        head = f"simlemma {args.command}: error: "
        print(head + short_message(msg, MAX_LINE - len(head)), file=sys.stderr)
        return 2
    except OSError as exc:  # a path that cannot be read or written: the user's input
        _remove_created()
        head = f"simlemma {args.command}: error: "
        print(head + short_message(_os_error_text(exc), MAX_LINE - len(head)), file=sys.stderr)
        return 2
    except (RuntimeError, ArithmeticError) as exc:  # a computation that failed: one line too
        _remove_created()
        msg = exc.args[0] if exc.args else type(exc).__name__
        head = f"simlemma {args.command}: failed: "
        print(head + short_message(str(msg), MAX_LINE - len(head)), file=sys.stderr)
        return 1
    finally:
        _OUTPUTS.clear()
        _CREATED.clear()


#: errno values of a write that failed because of where it writes (full, read-only, denied)
_WRITE_ERRNOS = {errno.ENOSPC, errno.EDQUOT, errno.EROFS, errno.EACCES, errno.EPERM,
                 errno.EFBIG}


def _os_error_text(exc: OSError) -> str:
    """One line for an OSError: for a failed write under an output the user chose, the file
    and the option that chose it; otherwise the reason and the file."""
    filename = getattr(exc, "filename", None)
    reason = exc.strerror or str(exc)
    chosen = _option_of(filename)
    if chosen is not None and exc.errno in _WRITE_ERRNOS:
        option, path = chosen
        try:  # the file relative to the option's path, so that the line stays short
            inner = os.path.relpath(str(filename), str(path))
        except ValueError:  # pragma: no cover - another drive
            inner = str(filename)
        where = (f"{option} {_clip_path(str(path), 70)!r}" if inner == "." else
                 f"{_clip_path(inner, 50)!r} under {option} {_clip_path(str(path), 50)!r}")
        return f"{reason}: cannot write {where}; nothing half-written was left"
    return f"{reason}: {str(filename)!r}" if filename else reason


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
