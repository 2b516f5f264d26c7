"""A corpus of bad command lines, one or more per option of every command (issue classes: bad
numbers, NaN and infinity, wrong kinds, empty and comma-only lists, unknown names, missing or
wrong files, a file where a directory is expected). Each must end before any work in exactly
one line on stderr, of at most 200 characters, that names the option (or the argument), with
exit status 2 and no traceback."""

from __future__ import annotations

import numpy as np
import pytest

from simlemma_app.cli import main

#: The longest message a user should read (issue: a few alternatives and a pointer).
MAX_CHARS = 200

B = ["bounds", "--gamma", "0.9", "--eps-t", "0.1", "--eps-r", "0.01"]
W = ["--gamma", "0.9", "--eps-t", "0.1", "--eps-r", "0.01"]


def _bounds(option: str, value: str) -> list[str]:
    argv = list(B)
    if option in argv:
        argv[argv.index(option) + 1] = value
    else:
        argv += [option, value]
    return argv


_NUMBERS = ["nan", "inf", "-inf", "abc", "", "1e400", "0x10"]

CASES: list[tuple[list[str], str]] = [
    # bounds: every numeric option, every non-number
    *[(_bounds(opt, bad), opt)
      for opt in ("--gamma", "--eps-t", "--eps-r", "--r-max", "--v-max", "--horizon",
                  "--n-states")
      for bad in _NUMBERS],
    *[(_bounds("--gamma", bad), "--gamma") for bad in ("1", "1.5", "-0.1", ",", "0.9,,0.5")],
    *[(_bounds("--eps-t", bad), "--eps-t") for bad in ("2.5", "-0.1", ",")],
    *[(_bounds("--eps-r", bad), "--eps-r") for bad in ("-0.01", "2")],
    *[(_bounds("--r-max", bad), "--r-max") for bad in ("0", "-1")],
    *[(_bounds("--v-max", bad), "--v-max") for bad in ("0", "-1")],
    *[(_bounds("--horizon", bad), "--horizon") for bad in ("0", "2.5", "-3")],
    *[(_bounds("--n-states", bad), "--n-states") for bad in ("1", "0", "2.5")],
    (["bounds", "--eps-t", "0.1", "--eps-r", "0.01"], "--gamma"),
    # witness: every kind, its numbers
    *[(["witness", kind, *W[:i], bad, *W[i + 1:], *extra], W[i - 1])
      for kind, extra in (("tight", []), ("sharp", []), ("tight-vmax", ["--v-max", "10"]),
                          ("sharp-vmax", ["--v-max", "10"]))
      for i in (1, 3, 5)
      for bad in ("nan", "x", "-1")],
    *[(["witness", kind, *W, "--v-max", bad], "--v-max")
      for kind in ("tight-vmax", "sharp-vmax") for bad in ("0", "-1", "nan", "x")],
    (["witness", "tight-vmax", *W], "--v-max"),
    (["witness", "tight-finite", "--horizon", "0", "--eps-t", "0.1", "--eps-r", "0"],
     "--horizon"),
    (["witness", "tight-finite", "--horizon", "2.5", "--eps-t", "0.1", "--eps-r", "0"],
     "--horizon"),
    (["witness", "options-sharp", *W, "--n-states", "1"], "--n-states"),
    (["witness", "options-sharp", *W, "--n-states", "x"], "--n-states"),
    (["witness", "l1-drift-sharp", "--eps-t", "3", "--t", "2"], "eps"),
    (["witness", "l1-drift-sharp", "--eps-t", "0.1", "--t", "-1"], "--t"),
    (["witness", "l1-drift-sharp", "--eps-t", "0.1", "--t", "1.5"], "--t"),
    (["witness", "nosuch"], "nosuch"),
    (["witness"], "KIND"),
    # compare and worst-case: files that are missing, of the wrong kind or shape
    (["compare", "missing.npz", "other.npz"], "missing.npz"),
    (["compare", "not_npz.txt", "not_npz.txt"], "not_npz.txt"),
    (["compare", "m.npz", "m.npz", "--r-max", "nan"], "--r-max"),
    (["compare", "m.npz", "m.npz", "--r-max", "-1"], "r_max"),
    (["compare", "m.npz", "m.npz", "--policy", "missing.npy"], "missing.npy"),
    (["compare", "m.npz", "m.npz", "--policy", "bad_policy.npy"], "polic"),
    (["compare", "m.npz", "small.npz"], "shape"),
    (["worst-case", "missing.npz", "--eps-t", "0.1", "--eps-r", "0"], "missing.npz"),
    (["worst-case", "m.npz", "--eps-t", "nan", "--eps-r", "0"], "eps"),
    (["worst-case", "m.npz", "--eps-t", "3", "--eps-r", "0"], "eps"),
    (["worst-case", "m.npz", "--eps-t", "0.1", "--eps-r", "-1"], "eps"),
    (["worst-case", "m.npz", "--eps-t", "missing.npy", "--eps-r", "0"], "missing.npy"),
    (["worst-case", "m.npz", "--eps-t", "0.1", "--eps-r", "0", "--policy", "bad_policy.npy"],
     "polic"),
    # figures
    (["figures", "--only", ""], "--only"),
    (["figures", "--only", ",,"], "--only"),
    (["figures", "--only", "nosuch"], "nosuch"),
    (["figures", "--out", "a_file"], "--out"),
    # explore: every option
    *[(["explore", "--steps", bad], "--steps") for bad in ("0", "-5", "2.5", "x", "inf", "")],
    *[(["explore", "--seeds", bad], "--seeds") for bad in ("0", "-1", "1.5", "x", "")],
    *[(["explore", "--jobs", bad], "--jobs") for bad in ("0", "-2", "x", "1.5")],
    *[(["explore", "--epsilon", bad], "--epsilon") for bad in ("-1", "nan", "inf", "x")],
    *[(["explore", "--replan", bad], "--replan") for bad in ("0", "-1", "x", "doubl")],
    *[(["explore", "--agents", bad], "--agents") for bad in ("", ",", "mbie,,rmax", "nosuch")],
    (["explore", "--env", "nosuch"], "nosuch"),
    (["explore", "--backend", "threads"], "--backend"),
    (["explore", "--scheduler", "tcp://localhost:1"], "--scheduler"),
    (["explore", "--out", "a_file", "--steps", "10", "--seeds", "1"], "--out"),
    (["explore", "--timings", "a_dir", "--steps", "10", "--seeds", "1"], "--timings"),
    # bench
    *[(["bench", "--only", bad], "--only") for bad in ("", ",", "nosuch", "dense,,sparse")],
    *[(["bench", "--repeat", bad], "--repeat") for bad in ("0", "-1", "x", "2.5")],
    (["bench", "--quick", "--json", "a_dir"], "--json"),
    (["bench", "--quick", "--markdown", "a_dir"], "--markdown"),
    # check
    *[(["check", "--only", bad], "--only") for bad in ("", ",", "nosuch", "thm-1,,thm-2")],
    *[(["check", "--jobs", bad], "--jobs") for bad in ("0", "-2", "x")],
    (["check", "--profile", "medium"], "--profile"),
    (["check", "--backend", "nosuch"], "--backend"),
    (["check", "--only", "thm-1", "--json", "a_dir"], "--json"),
    (["check", "--only", "thm-1", "--report", "a_dir"], "--report"),
    (["check", "--only", "thm-1", "--store", "a_file"], "--store"),
    (["check", "--only", "thm-1", "--proofs", "a_file"], "--proofs"),
    (["check", "--verify-proofs", "--proofs", "no_such_dir"], "no_such_dir"),
    (["check", "--backend", "dask", "--scheduler", "tcp://localhost:1", "--only", "thm-1"],
     "tcp://localhost:1"),
    # paper
    *[(["paper", "--only", bad], "--only") for bad in ("", ",", "nosuch")],
    *[(["paper", "--figures-only", bad], "--figures-only") for bad in ("", ",", "nosuch")],
    (["paper", "--jobs", "0"], "--jobs"),
    (["paper", "--profile", "medium"], "--profile"),
    (["paper", "--out", "a_file", "--no-figures"], "--out"),
    (["paper", "--figures", "a_file"], "--figures"),
    # validate
    (["validate"], "NAME"),
    (["validate", "nosuch"], "nosuch"),
    *[(["validate", "fitted-q", "--seeds", bad], "--seeds") for bad in ("0", "-1", "x", "1.5")],
    *[(["validate", "fitted-q", "--jobs", bad], "--jobs") for bad in ("0", "x")],
    (["validate", "fitted-q", "--profile", "medium"], "--profile"),
    (["validate", "fitted-q", "--backend", "threads"], "--backend"),
    (["validate", "fitted-q", "--out", "a_file"], "--out"),
    (["validate", "fitted-q", "--backend", "dask", "--scheduler", "tcp://localhost:1",
      "--out", "v"], "tcp://localhost:1"),
    # deep run: every option
    (["deep"], "SUBCOMMAND"),
    (["deep", "nosuch"], "nosuch"),
    *[(["deep", "run", "--steps", bad], "--steps") for bad in ("0", "-1", "x", "2.5", "")],
    *[(["deep", "run", "--seed", bad], "--seed") for bad in ("-1", "x", "1.5")],
    *[(["deep", "run", "--kappa", bad], "--kappa") for bad in ("-1", "nan", "inf", "x")],
    *[(["deep", "run", "--gamma", bad], "--gamma") for bad in ("1", "-0.5", "nan", "x")],
    *[(["deep", "run", "--batch-size", bad], "--batch-size") for bad in ("0", "x", "2.5")],
    *[(["deep", "run", "--buffer-size", bad], "--buffer-size") for bad in ("0", "x")],
    *[(["deep", "run", "--learning-starts", bad], "--learning-starts") for bad in ("-1", "x")],
    (["deep", "run", "--env", "nosuch"], "nosuch"),
    (["deep", "run", "--agent", "ppo"], "ppo"),
    (["deep", "run", "--rule", "nosuch"], "--rule"),
    (["deep", "run", "--novelty", "nosuch"], "--novelty"),
    (["deep", "run", "--rule", "bbe"], "novelty"),
    (["deep", "run", "--rule", "doie", "--novelty", "cfn"], "novelty"),
    (["deep", "run", "--env-arg", "size"], "--env-arg"),
    (["deep", "run", "--env-arg", "=6"], "--env-arg"),
    (["deep", "run", "--env-arg", "nosuch=6"], "nosuch"),
    (["deep", "run", "--env-arg", "size=x"], "size"),
    (["deep", "run", "--rule", "bbe", "--novelty", "counts", "--novelty-arg", "bins"],
     "--novelty-arg"),
    (["deep", "run", "--rule", "bbe", "--novelty", "counts", "--novelty-arg", "nosuch=1"],
     "nosuch"),
    (["deep", "run", "--rule", "bbe", "--novelty", "counts", "--novelty-arg", "bins=-1"],
     "bins"),
    (["deep", "run", "--novelty-arg", "bins=4"], "novelty"),
    (["deep", "run", "--out", "a_file", "--steps", "10"], "--out"),
    # no command, unknown command
    (["nonsense"], "nonsense"),
]  # fmt: skip


@pytest.fixture
def workdir(tmp_path, monkeypatch):
    """A working directory with the files the corpus names: a valid model ``m.npz``, one of
    another shape ``small.npz``, a text file, a policy of the wrong shape, a file ``a_file``
    where a directory is expected and a directory ``a_dir`` where a file is expected."""
    rng = np.random.default_rng(0)
    for name, n in (("m.npz", 3), ("small.npz", 2)):
        P = rng.dirichlet(np.ones(n), size=(n, 2))
        np.savez(tmp_path / name, P=P, R=rng.uniform(0, 1, (n, 2)), gamma=0.9)
    (tmp_path / "not_npz.txt").write_text("not an npz file\n")
    np.save(tmp_path / "bad_policy.npy", np.zeros((7, 7, 7)))
    (tmp_path / "a_file").write_text("x")
    (tmp_path / "a_dir").mkdir()
    monkeypatch.chdir(tmp_path)
    try:  # an unreachable scheduler is given up after 2 s, not dask's default 30 s
        import dask
        import distributed  # noqa: F401  (its defaults join dask's config before the set below,
        # which would otherwise remove the whole "distributed" section when it exits)

        with dask.config.set({"distributed.comm.timeouts.connect": "2s"}):
            yield tmp_path
    except ImportError:  # pragma: no cover - dask is a test dependency
        yield tmp_path


def _id(case):
    return " ".join(a if a else "''" for a in case[0])[:80]


@pytest.mark.parametrize("argv, needle", CASES, ids=[_id(c) for c in CASES])
def test_a_bad_command_line_ends_in_one_short_line_naming_the_option(
    argv, needle, workdir, capsys
):
    before = sorted(p.name for p in workdir.iterdir())
    try:
        code = main(argv)
    except SystemExit as e:
        code = e.code
    out, err = capsys.readouterr()
    lines = err.strip().splitlines()
    assert code == 2, (code, err, out[-300:])
    assert len(lines) == 1, lines
    assert "Traceback" not in err
    assert len(lines[0]) <= MAX_CHARS, lines[0]
    # the option as typed, or the parameter it sets (--eps-t sets eps_t)
    bare = needle.lstrip("-")
    assert any(n in lines[0] for n in (needle, bare, bare.replace("-", "_"))), lines[0]
    # nothing was written: the command ended before any work
    assert sorted(p.name for p in workdir.iterdir()) == before


def test_the_corpus_is_large_and_covers_every_command():
    """At least the 300 new cases the issue asks for, counting the API corpora beside this
    one, and at least one here for every command of the CLI."""
    from simlemma_app.cli import build_parser

    commands = {argv[0] for argv, _ in CASES}
    sub = next(a for a in build_parser()._actions if a.dest == "command")
    assert set(sub.choices) <= commands, set(sub.choices) - commands
    assert len(CASES) >= 200
