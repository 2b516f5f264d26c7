"""Example model files, shipped with the package in ``simlemma_app/data/models/``.

Each example is a tightness witness saved by the command line, ``simlemma witness KIND ...
--save NAME.npz NAME_hat.npz``: the true model and its estimate, in the one model file format
that ``simlemma compare`` and ``simlemma worst-case`` read (:func:`simlemma_app.cli.save_model`).
:data:`EXAMPLES` holds those commands; the files are nothing but their output.

``python -m simlemma_app.examples`` lists the shipped files and the command that wrote each;
``python -m simlemma_app.examples --write DIR`` runs the commands again into ``DIR``, so

    python -m simlemma_app.examples --write simlemma_app/data/models

regenerates the shipped files (byte for byte: the writer stamps no time;
``tests/test_model_files.py`` regenerates them and compares). Then, for example::

    simlemma compare tight.npz tight_hat.npz
    simlemma worst-case tight.npz --eps-t 0.2 --eps-r 0.1
"""

from __future__ import annotations

import argparse
import contextlib
import io
import os
import shlex
import sys
from collections.abc import Sequence
from importlib import resources
from pathlib import Path

__all__ = ["EXAMPLES", "example_dir", "example_files", "witness_argv", "write_examples", "main"]

#: Example name -> the ``simlemma witness`` arguments that build it (before ``--save``).
#: ``worst-case`` takes the discounted ones (tight, sharp-3-states, policy-loss).
EXAMPLES: dict[str, tuple[str, ...]] = {
    # Theorem 1 attained: two states, one action.
    "tight": ("tight", "--gamma", "0.9", "--eps-t", "0.2", "--eps-r", "0.1"),
    # The sharp discounted bound (Eq. 4.11) with three states.
    "sharp-3-states": ("sharp", "--gamma", "0.9", "--eps-t", "0.5", "--eps-r", "0.1",
                       "--n-states", "3"),
    # Sec. 4.1.5's optimal-policy loss: two actions, so the policies differ.
    "policy-loss": ("optimal-policy-loss-sharp", "--gamma", "0.9", "--eps-t", "0.2",
                    "--eps-r", "0.1"),
    # Appendix B.2: a finite-horizon pair (arrays P, R and horizon).
    "tight-finite": ("tight-finite", "--horizon", "10", "--eps-t", "0.2", "--eps-r", "0.1"),
    # Appendix B.3.1: multi-time option models (kind = 'options').
    "options-tight": ("options-tight", "--gamma", "0.8", "--eps-t", "0.1", "--eps-r", "0.1",
                      "--n-states", "3"),
}  # fmt: skip


def example_dir() -> Path:
    """The directory of the shipped example files (inside the installed package)."""
    return Path(str(resources.files("simlemma_app") / "data" / "models"))


def _pair(directory: str | os.PathLike[str], name: str) -> tuple[Path, Path]:
    if name not in EXAMPLES:
        raise KeyError(f"name = {name!r} is not an example; examples: {', '.join(EXAMPLES)}")
    d = Path(directory)
    return d / f"{name}.npz", d / f"{name}_hat.npz"


def example_files(name: str) -> tuple[Path, Path]:
    """``(M.npz, M_HAT.npz)`` of the shipped example ``name`` (a key of :data:`EXAMPLES`)."""
    return _pair(example_dir(), name)


def witness_argv(name: str, directory: str | os.PathLike[str]) -> list[str]:
    """The ``simlemma`` arguments that write example ``name`` into ``directory``."""
    m, m_hat = _pair(directory, name)
    return ["witness", *EXAMPLES[name], "--save", str(m), str(m_hat)]


def write_examples(directory: str | os.PathLike[str]) -> list[Path]:
    """Run the command of every example of :data:`EXAMPLES`, writing its two files into
    ``directory`` (created if missing); returns the files, in the order of the examples.

    Raises
    ------
    RuntimeError
        When a command fails (its one-line error is in the message).
    """
    from .cli import main as simlemma

    written: list[Path] = []
    for name in EXAMPLES:
        out, err = io.StringIO(), io.StringIO()
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            status = simlemma(witness_argv(name, directory))
        if status != 0:
            raise RuntimeError(f"example {name!r}: simlemma {shlex.join(EXAMPLES[name])} exited "
                               f"with status {status}: {err.getvalue().strip()}")  # fmt: skip
        written += _pair(directory, name)
    return written


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m simlemma_app.examples [--write DIR]``; returns the exit status."""
    parser = argparse.ArgumentParser(
        prog="python -m simlemma_app.examples",
        description="List the example model files shipped with simlemma and the command that "
        "wrote each; with --write DIR, run those commands again into DIR.",
    )
    parser.add_argument("--write", metavar="DIR", help="write every example into DIR")
    args = parser.parse_args(argv)
    if args.write is None:
        for name in EXAMPLES:
            m, m_hat = example_files(name)
            command = shlex.join(witness_argv(name, "."))
            print(f"{name}:\n  {m}\n  {m_hat}\n  written by: simlemma {command}")
        return 0
    target = Path(args.write)
    if target.exists() and not target.is_dir():
        print(f"{parser.prog}: error: --write {args.write!r} is a file, expected a directory",
              file=sys.stderr)  # fmt: skip
        return 2
    try:
        for path in write_examples(target):
            print(path)
    except RuntimeError as exc:
        print(f"{parser.prog}: failed: {exc}", file=sys.stderr)
        return 1
    return 0


def _entry() -> int:
    """:func:`main` as a command: a closed pipe (``| head``) or Ctrl-C ends it with one line
    at most, never a traceback."""
    try:
        return main()
    except BrokenPipeError:  # the reader went away: not an error
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())  # so the final flush at exit cannot fail again
        return 0
    except KeyboardInterrupt:
        print("python -m simlemma_app.examples: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(_entry())
