r"""Small, fast, seeded environments for the deep-RL validation runs (thesis chapters 3 and 5).

Every environment here is a ``gymnasium.Env`` with the standard API (``reset(seed=...,
options=None) -> (obs, info)``, ``step(a) -> (obs, reward, terminated, truncated, info)``) and
float32 numpy observations. Numpy only: nothing here imports torch.

* :class:`VisualGridworld`: the image gridworld of thesis Fig. 3.2 / appendix A.3, made small;
* :class:`PointMaze`: a 2-D point in a U-shaped maze, the setting of Figs. 5.2-5.4 made small;
* :class:`OneHot`: the exact tabular environments of :mod:`tabular.envs` with one-hot
  observations and their exact model kept;
* :data:`ENVIRONMENTS` and :func:`make_env`: the name -> constructor table (also gymnasium's
  ``MountainCar-v0``).

Conventions shared by all of them:

* **Seeding.** Randomness comes only from gymnasium's ``self.np_random``, (re)seeded by
  ``reset(seed=...)``; a fixed seed and action sequence give the same trajectory.
* **Episode ends.** Reaching a goal is ``terminated=True`` (the agent must not bootstrap
  through it); the time limit is ``truncated=True`` only, never ``terminated``. A goal reached
  on the last allowed step is reported as ``terminated=True, truncated=False``. ``step`` after
  the end of an episode raises ``RuntimeError`` (call ``reset()``).
* **Bounds.** ``r_max`` is the largest reward and ``v_max(gamma)`` a bound on every value. For
  the goal tasks the only reward is the terminal goal reward 1, so ``V_MAX = R_MAX = 1`` for
  every ``gamma`` (thesis Sec. 4.2's remark); for the continuing tabular tasks it is the
  usual ``r_max / (1 - gamma)``.
* **Errors.** A bad argument raises ``ValueError`` (``TypeError`` for a wrong kind, such as a
  string size) naming the argument and the value.
"""

from __future__ import annotations

import contextlib
import functools
import math
import threading
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from typing import Any

import gymnasium
import numpy as np
from gymnasium import spaces

from tabular._validation import check_range, check_scalar_gamma, check_scalar_int
from tabular.envs import ENVIRONMENTS as TABULAR_ENVIRONMENTS
from tabular.envs import TabularEnv

__all__ = [
    "VisualGridworld",
    "PointMaze",
    "MazeLayout",
    "MAZES",
    "COVERAGE_BINS",
    "coverage_cells",
    "OneHot",
    "ENVIRONMENTS",
    "make_env",
    "registered",
    "is_temporary",
]


def _check_index(x: object, name: str, n: int) -> int:
    """An index in ``[0, n)``: a Python or numpy integer, or a 0-d integer array."""
    if isinstance(x, np.ndarray) and x.ndim == 0:
        x = x[()]
    if isinstance(x, (bool, np.bool_)) or not isinstance(x, (int, np.integer)):
        raise ValueError(f"{name} must be an integer in [0, {n - 1}], got {x!r}")
    if not 0 <= int(x) < n:
        raise ValueError(f"{name} = {int(x)} is outside [0, {n - 1}]")
    return int(x)


def _check_scalar(x: object, name: str, lo: float, hi: float, **open_ends: bool) -> float:
    """A finite scalar in the interval ``lo .. hi`` (ends closed unless ``lo_open``/``hi_open``)."""
    arr = check_range(x, name, lo, hi, **open_ends)
    if arr.ndim != 0:
        raise ValueError(f"{name} must be a scalar, got an array of shape {arr.shape}")
    return float(arr)


def _episodic_v_max(gamma: float) -> float:
    """``V_MAX`` of a task whose only reward is a terminal reward of 1: 1 for every ``gamma``."""
    _check_scalar(gamma, "gamma", 0.0, 1.0)
    return 1.0


class _Episode:
    """Mixin: the episode bookkeeping shared by the goal tasks."""

    _done: bool = True

    def _require_running(self) -> None:
        if self._done:
            raise RuntimeError("the episode has ended (or never started): call reset() first")


# --------------------------------------------------------------------------------------------
# Visual gridworld (thesis Fig. 3.2, appendix A.3)
# --------------------------------------------------------------------------------------------


class VisualGridworld(_Episode, gymnasium.Env):
    r"""An agent on a ``size x size`` grid seen as an image (thesis Fig. 3.2, appendix A.3).

    The agent starts in the bottom-left cell and must reach the top-right cell. Cells are
    ``(row, col)`` with row 0 at the **top** (image convention); the tabular state is
    ``s = row * size + col`` (row-major), so the start is ``(size - 1) * size`` and the goal
    ``size - 1``. Actions ``0..3`` = up, right, down, left (the order of
    :class:`tabular.envs.GridWorld`); a move off the grid or into a wall cell leaves the agent in
    place.

    * **Reward and termination.** Entering the goal pays 1 and terminates; every other step
      pays 0.
    * **Slip** (A.3). With probability ``slip = eta`` the action is replaced by one drawn
      uniformly from all four (possibly the intended one).
    * **Time limit.** ``max_steps`` defaults to ``max(ceil(150 size / 42), 4 size)`` (the
      thesis's 150 steps on its 42 x 42 grid, scaled; note that the floor ``4 size`` is the one
      that binds for every size, since 150 / 42 < 4). With ``slip > 0`` the limit actually used
      is ``ceil(max_steps / (1 - slip))`` (A.3: the same budget of *intended* moves), for a
      given ``max_steps`` as for the default; :attr:`max_steps` holds that limit. Reaching it is
      ``truncated=True`` only.
    * **Observation.** A float32 image ``(1, size * cell, size * cell)``: 1.0 on the ``cell x
      cell`` pixels of the agent's cell, ``goal_marker`` (default 0: no marker) on the goal's
      pixels, 0 elsewhere. Wall cells are not drawn (the thesis's grid has none; they are an
      extension).
    * **Info.** ``info["state"]``: the tabular state index after the step (or reset), for exact
      visit counts.

    Parameters
    ----------
    size : int, optional
        Grid side, ``>= 2`` (default 8).
    cell : int, optional
        Pixels per cell side, ``>= 1`` (default 2).
    max_steps : int, optional
        Time limit in intended moves, ``>= 1`` (default above).
    slip : float, optional
        ``eta`` in ``[0, 1)`` (default 0).
    goal_marker : float, optional
        Pixel value of the goal cell in ``[0, 1)`` (default 0).
    walls : sequence of (row, col), optional
        Blocked cells (default none); neither the start nor the goal, and the goal must stay
        reachable.

    Attributes
    ----------
    n_states, n_actions : int
        ``size ** 2`` (wall cells included, never visited) and 4.
    start_state, goal_state : int
    next_state : (S, 4) ndarray of int
        The deterministic move table (before slip), read-only.
    r_max : float
        1.
    """

    metadata = {"render_modes": []}
    UP, RIGHT, DOWN, LEFT = 0, 1, 2, 3
    MOVES = ((-1, 0), (0, 1), (1, 0), (0, -1))

    def __init__(
        self,
        size: int = 8,
        cell: int = 2,
        max_steps: int | None = None,
        slip: float = 0.0,
        *,
        goal_marker: float = 0.0,
        walls: Sequence[tuple[int, int]] = (),
    ) -> None:
        size = check_scalar_int(size, "size", 2)
        cell = check_scalar_int(cell, "cell", 1)
        slip = _check_scalar(slip, "slip", 0.0, 1.0, hi_open=True)
        goal_marker = _check_scalar(goal_marker, "goal_marker", 0.0, 1.0, hi_open=True)
        if max_steps is None:
            base = max(-(-150 * size // 42), 4 * size)
        else:
            base = check_scalar_int(max_steps, "max_steps", 1)
        # A.3: max_steps / (1 - eta); the 1e-9 keeps 32 / 0.8 = 40, not 41.
        limit = math.ceil(base / (1.0 - slip) - 1e-9) if slip > 0 else base

        S = size * size
        start, goal = (size - 1) * size, size - 1
        blocked = self._check_walls(walls, size, start, goal)
        nxt = np.empty((S, 4), dtype=np.int64)
        for s in range(S):
            r, c = divmod(s, size)
            for a, (dr, dc) in enumerate(self.MOVES):
                r2, c2 = r + dr, c + dc
                inside = 0 <= r2 < size and 0 <= c2 < size
                nxt[s, a] = r2 * size + c2 if inside and (r2 * size + c2) not in blocked else s
        if not self._reachable(nxt, start, goal):
            raise ValueError(f"walls = {sorted(walls)!r} cut the goal off from the start")
        nxt.flags.writeable = False

        self.size, self.cell, self.slip, self.goal_marker = size, cell, slip, goal_marker
        self.walls = tuple(sorted((s // size, s % size) for s in blocked))
        self._blocked = frozenset(blocked)
        self.max_steps = limit
        self.start_state, self.goal_state = start, goal
        self.next_state = nxt
        self.r_max = 1.0
        side = size * cell
        self.observation_space = spaces.Box(0.0, 1.0, (1, side, side), np.float32)
        self.action_space = spaces.Discrete(4)

        # Precomputed for step: the move table as lists, each state's pixel block, the
        # background image (goal marker only), and 4 / slip (see step).
        self._next = nxt.tolist()
        self._pixels = [
            (slice(r * cell, (r + 1) * cell), slice(c * cell, (c + 1) * cell))
            for r, c in (divmod(s, size) for s in range(S))
        ]
        self._background = np.zeros((1, side, side), dtype=np.float32)
        self._background[(0, *self._pixels[goal])] = goal_marker
        self._slip_scale = 4.0 / slip if slip > 0 else 0.0
        self._state = start
        self._t = 0

    @staticmethod
    def _check_walls(walls: Any, size: int, start: int, goal: int) -> set[int]:
        blocked = set()
        for w in walls:
            try:
                r, c = (int(v) for v in w)
            except (TypeError, ValueError) as exc:
                raise ValueError(f"walls must be (row, col) pairs, got {w!r}") from exc
            if not (0 <= r < size and 0 <= c < size):
                raise ValueError(f"walls entry {w!r} is outside the {size} x {size} grid")
            if r * size + c in (start, goal):
                raise ValueError(f"walls entry {w!r} is the start or the goal cell")
            blocked.add(r * size + c)
        return blocked

    @staticmethod
    def _reachable(nxt: np.ndarray, start: int, goal: int) -> bool:
        seen, frontier = {start}, {start}
        while frontier:
            frontier = {t for s in frontier for t in nxt[s].tolist()} - seen
            seen |= frontier
        return goal in seen

    @property
    def n_states(self) -> int:
        return self.size * self.size

    @property
    def n_actions(self) -> int:
        return 4

    @property
    def state(self) -> int:
        """The current tabular state index."""
        return self._state

    def v_max(self, gamma: float = 1.0) -> float:
        """``V_MAX = R_MAX = 1``: the only reward is the terminal goal reward (Sec. 4.2)."""
        return _episodic_v_max(gamma)

    def _observe(self, s: int) -> np.ndarray:
        obs = self._background.copy()
        rows, cols = self._pixels[s]
        obs[0, rows, cols] = 1.0
        return obs

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """Put the agent in the start cell, or in ``options["state"]`` (any state that is
        neither a wall nor the goal)."""
        super().reset(seed=seed)
        _ = self.np_random  # creates the generator if no seed was ever given
        s = self.start_state
        if options and "state" in options:
            s = _check_index(options["state"], "state", self.n_states)
            if s == self.goal_state or s in self._blocked:
                raise ValueError(f"state = {s} is the goal or a wall cell")
        self._state, self._t, self._done = s, 0, False
        return self._observe(s), {"state": s}

    def step(self, action: int) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        a = action if type(action) is int and 0 <= action < 4 else _check_index(action, "action", 4)
        self._require_running()
        if self._slip_scale:
            u = self._np_random.random()
            if u < self.slip:
                # Given u < eta, u / eta is uniform on [0, 1): one draw decides both.
                a = min(int(u * self._slip_scale), 3)
        s = self._next[self._state][a]
        self._state = s
        self._t += 1
        terminated = s == self.goal_state
        truncated = not terminated and self._t >= self.max_steps
        self._done = terminated or truncated
        return self._observe(s), 1.0 if terminated else 0.0, terminated, truncated, {"state": s}

    def __repr__(self) -> str:
        return (
            f"VisualGridworld(size={self.size}, cell={self.cell}, max_steps={self.max_steps}, "
            f"slip={self.slip})"
        )


# --------------------------------------------------------------------------------------------
# Point maze (thesis Figs. 5.2-5.4)
# --------------------------------------------------------------------------------------------

#: Side of the partition of the unit square that measures coverage (thesis Fig. 5.3: 40 x 40).
COVERAGE_BINS = 40


def coverage_cells(positions: Any, bins: int = COVERAGE_BINS) -> np.ndarray:
    """Cell indices of positions in the ``bins x bins`` partition of the unit square.

    ``cell = bins * iy + ix`` with ``ix = min(floor(bins x), bins - 1)`` (likewise ``iy``), so
    row ``iy = 0`` is the bottom strip. This is what :class:`PointMaze` reports as
    ``info["cell"]``; it lets coverage be recomputed from stored positions.

    Parameters
    ----------
    positions : (..., 2) array_like
        Points ``(x, y)`` in ``[0, 1]^2``.
    """
    p = check_range(positions, "positions", 0.0, 1.0)
    bins = check_scalar_int(bins, "bins", 1)
    if p.ndim == 0 or p.shape[-1] != 2:
        raise ValueError(f"positions must have shape (..., 2), got {p.shape}")
    idx = np.minimum((p * bins).astype(np.int64), bins - 1)
    return idx[..., 1] * bins + idx[..., 0]


@dataclass(frozen=True)
class MazeLayout:
    """A point maze in the unit square: walls, start box and goal centre.

    ``walls`` are axis-aligned rectangles ``(x0, y0, x1, y1)``; the start is drawn uniformly
    from the box ``start_low .. start_high``; the goal region is the disc around ``goal``.
    """

    walls: tuple[tuple[float, float, float, float], ...]
    start_low: tuple[float, float]
    start_high: tuple[float, float]
    goal: tuple[float, float]


#: The mazes :class:`PointMaze` knows by name.
#:
#: ``"u"``: a U-shaped cup around the goal, open at the top: its left arm
#: ``[0.5, 0.55] x [0.3, 0.9]`` and its base ``[0.5, 1] x [0.3, 0.35]``, the right edge of the
#: square closing it. The straight route from the start (bottom-left) to the goal (top-right
#: quadrant, ``(0.8, 0.6)``) is blocked: the point must climb the left half, pass the 0.1-wide
#: gap between the arm and the top edge, and come down into the cup (an inverted U)::
#:
#:     1 +----------------------+
#:       |           |          |
#:       |           |     G    |
#:       |           |          |
#:       |           +----------+ 0.3
#:       |  S                   |
#:     0 +----------------------+
#:       0          0.5         1
#:
#: ``"open"``: the same start and goal, no walls.
MAZES: dict[str, MazeLayout] = {
    "u": MazeLayout(
        walls=((0.5, 0.3, 0.55, 0.9), (0.5, 0.3, 1.0, 0.35)),
        start_low=(0.05, 0.05),
        start_high=(0.15, 0.15),
        goal=(0.8, 0.6),
    ),
    "open": MazeLayout(walls=(), start_low=(0.05, 0.05), start_high=(0.15, 0.15), goal=(0.8, 0.6)),
}

#: Distance at which a move that hits a wall stops short of it, so that positions are never on
#: a wall (nor in a coverage cell that a wall covers).
_WALL_GAP = 1e-9


class PointMaze(_Episode, gymnasium.Env):
    r"""A point in the unit square with walls, discrete moves and a goal (thesis Figs. 5.2-5.4).

    * **Moves.** 8 actions, ``a = 0..7`` the direction at angle ``a * 45`` degrees
      (0 east, 1 north-east, 2 north, ..., 6 south, 7 south-east); each move has length
      ``step_size`` (diagonals ``step_size / sqrt(2)`` per axis).
    * **Collisions.** A move that would enter a wall *stops at the wall*: the point advances
      along the move until it touches the first wall (stopping ``1e-9`` short of it, so it
      never lies on a wall) and stays there; there is no sliding. The square's edges stop it the
      same way (it may lie on an edge).
    * **Start and goal.** The start is uniform in the start box (bottom-left, drawn from
      ``np_random``); the goal region is the disc of radius ``goal_radius`` around the goal
      centre (top-right). Entering it pays 1 and terminates; all other rewards are 0.
    * **Time limit.** ``max_steps`` (default 50, the thesis's) steps, then ``truncated=True``.
    * **Observation.** float32 ``(2,)``: the position ``(x, y)`` in ``[0, 1]^2``.
    * **Info.** ``info["cell"]``: the index of the position in the 40 x 40 partition
      (:func:`coverage_cells`), for the coverage of Fig. 5.3.

    Parameters
    ----------
    maze : str, optional
        A name of :data:`MAZES` (default ``"u"``).
    step_size : float, optional
        Length of a move, in ``(0, 0.5]`` (default 0.05: a route through ``"u"`` takes about
        30 moves of the 50 allowed).
    max_steps : int, optional
        ``>= 1`` (default 50).
    goal_radius : float, optional
        In ``(0, 0.5]`` (default 0.1).

    Attributes
    ----------
    layout : MazeLayout
    open_cells : (1600,) ndarray of bool
        Coverage cells not entirely covered by one wall (the denominator of a coverage
        fraction), read-only.
    r_max : float
        1.
    """

    metadata = {"render_modes": []}

    def __init__(
        self,
        maze: str = "u",
        step_size: float = 0.05,
        max_steps: int = 50,
        goal_radius: float = 0.1,
    ) -> None:
        if not isinstance(maze, str) or maze not in MAZES:
            raise ValueError(f"maze = {maze!r} is not one of {sorted(MAZES)}")
        step_size = _check_scalar(step_size, "step_size", 0.0, 0.5, lo_open=True)
        goal_radius = _check_scalar(goal_radius, "goal_radius", 0.0, 0.5, lo_open=True)
        self.max_steps = check_scalar_int(max_steps, "max_steps", 1)
        self.maze, self.layout = maze, MAZES[maze]
        self.step_size, self.goal_radius = step_size, goal_radius
        self.walls = self.layout.walls
        self.r_max = 1.0
        self.observation_space = spaces.Box(0.0, 1.0, (2,), np.float32)
        self.action_space = spaces.Discrete(8)

        diag = step_size / math.sqrt(2.0)
        self._moves = (
            (step_size, 0.0), (diag, diag), (0.0, step_size), (-diag, diag),
            (-step_size, 0.0), (-diag, -diag), (0.0, -step_size), (diag, -diag),
        )  # fmt: skip
        self._goal = self.layout.goal
        self._goal_r2 = goal_radius * goal_radius
        edges = np.arange(COVERAGE_BINS + 1) / COVERAGE_BINS
        lo, hi = edges[:-1], edges[1:]
        covered = np.zeros((COVERAGE_BINS, COVERAGE_BINS), dtype=bool)  # [iy, ix]
        for x0, y0, x1, y1 in self.walls:
            in_x = (lo >= x0 - 1e-12) & (hi <= x1 + 1e-12)
            in_y = (lo >= y0 - 1e-12) & (hi <= y1 + 1e-12)
            covered |= in_y[:, None] & in_x[None, :]
        self.open_cells = ~covered.ravel()
        self.open_cells.flags.writeable = False
        self._x = self._y = 0.0
        self._t = 0

    @property
    def n_actions(self) -> int:
        return 8

    @property
    def n_cells(self) -> int:
        return COVERAGE_BINS * COVERAGE_BINS

    @property
    def position(self) -> tuple[float, float]:
        """The current position (float64; the observation is its float32 rounding)."""
        return self._x, self._y

    def v_max(self, gamma: float = 1.0) -> float:
        """``V_MAX = R_MAX = 1``: the only reward is the terminal goal reward (Sec. 4.2)."""
        return _episodic_v_max(gamma)

    def _cell(self, x: float, y: float) -> int:
        ix, iy = int(x * COVERAGE_BINS), int(y * COVERAGE_BINS)
        return min(iy, COVERAGE_BINS - 1) * COVERAGE_BINS + min(ix, COVERAGE_BINS - 1)

    def _blocked(self, x: float, y: float) -> bool:
        return any(x0 <= x <= x1 and y0 <= y <= y1 for x0, y0, x1, y1 in self.walls)

    def _advance(self, x: float, y: float, dx: float, dy: float) -> tuple[float, float]:
        """The end of the move ``(dx, dy)`` from ``(x, y)``: the first contact with an edge or
        a (closed) wall rectangle along the segment, by the slab method."""
        t, axis, face = 1.0, -1, 0.0
        if dx > 0.0 and (1.0 - x) < dx * t:
            t, axis, face = (1.0 - x) / dx, 0, 1.0
        elif dx < 0.0 and x < -dx * t:
            t, axis, face = x / -dx, 0, 0.0
        if dy > 0.0 and (1.0 - y) < dy * t:
            t, axis, face = (1.0 - y) / dy, 1, 1.0
        elif dy < 0.0 and y < -dy * t:
            t, axis, face = y / -dy, 1, 0.0
        for x0, y0, x1, y1 in self.walls:
            if dx > 0.0:
                tx0, tx1 = (x0 - x) / dx, (x1 - x) / dx
            elif dx < 0.0:
                tx0, tx1 = (x1 - x) / dx, (x0 - x) / dx
            elif x0 <= x <= x1:
                tx0, tx1 = -math.inf, math.inf
            else:
                continue
            if dy > 0.0:
                ty0, ty1 = (y0 - y) / dy, (y1 - y) / dy
            elif dy < 0.0:
                ty0, ty1 = (y1 - y) / dy, (y0 - y) / dy
            elif y0 <= y <= y1:
                ty0, ty1 = -math.inf, math.inf
            else:
                continue
            enter = tx0 if tx0 >= ty0 else ty0
            leave = tx1 if tx1 <= ty1 else ty1
            if enter > leave or enter < 0.0 or enter > t:  # touching at the end is a hit
                continue
            t = enter
            if tx0 >= ty0:
                axis, face = 0, (x0 - _WALL_GAP if dx > 0.0 else x1 + _WALL_GAP)
            else:
                axis, face = 1, (y0 - _WALL_GAP if dy > 0.0 else y1 + _WALL_GAP)
        nx, ny = x + t * dx, y + t * dy
        if axis == 0:
            nx = face
        elif axis == 1:
            ny = face
        return min(max(nx, 0.0), 1.0), min(max(ny, 0.0), 1.0)

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """Draw the start uniformly from the start box, or put the point at
        ``options["position"]`` (a point of the square on no wall)."""
        super().reset(seed=seed)
        if options and "position" in options:
            p = check_range(options["position"], "position", 0.0, 1.0)
            if p.shape != (2,):
                raise ValueError(f"position must have shape (2,), got {p.shape}")
            x, y = float(p[0]), float(p[1])
            if self._blocked(x, y):
                raise ValueError(f"position = {(x, y)!r} is on a wall")
        else:
            (lx, ly), (hx, hy) = self.layout.start_low, self.layout.start_high
            u, v = self.np_random.random(2).tolist()
            x, y = lx + (hx - lx) * u, ly + (hy - ly) * v
        self._x, self._y, self._t, self._done = x, y, 0, False
        return np.array((x, y), dtype=np.float32), {"cell": self._cell(x, y)}

    def step(self, action: int) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        a = action if type(action) is int and 0 <= action < 8 else _check_index(action, "action", 8)
        self._require_running()
        dx, dy = self._moves[a]
        x, y = self._advance(self._x, self._y, dx, dy)
        self._x, self._y = x, y
        self._t += 1
        gx, gy = self._goal
        terminated = (x - gx) * (x - gx) + (y - gy) * (y - gy) <= self._goal_r2
        truncated = not terminated and self._t >= self.max_steps
        self._done = terminated or truncated
        obs = np.array((x, y), dtype=np.float32)
        return obs, 1.0 if terminated else 0.0, terminated, truncated, {"cell": self._cell(x, y)}

    def __repr__(self) -> str:
        return (
            f"PointMaze(maze={self.maze!r}, step_size={self.step_size}, "
            f"max_steps={self.max_steps}, goal_radius={self.goal_radius})"
        )


# --------------------------------------------------------------------------------------------
# One-hot tabular environments
# --------------------------------------------------------------------------------------------


class OneHot(gymnasium.Env):
    r"""A :class:`tabular.envs.TabularEnv` with float32 one-hot observations ``(S,)``.

    The wrapped environment does the sampling, with this environment's ``np_random`` (one
    generator, seeded by ``reset(seed=...)``), so a trajectory is the tabular one: the
    observation is ``eye(S)[s]``, the reward ``reward_table[s, a, s']``, and
    ``info["state"] = s`` (after the step, or at reset). The tasks are continuing: ``terminated``
    is always ``False``; with ``max_steps`` the episode is ``truncated`` after that many steps.

    This is an ``Env`` holding the tabular one (``.env``), not a ``gymnasium.Wrapper``, so
    that ``check_env`` applies to it directly and the exact model stays one attribute away.

    Parameters
    ----------
    env : TabularEnv
        A tabular environment (:mod:`tabular.envs`).
    max_steps : int, optional
        Truncate after this many steps (``>= 1``; default never).

    Attributes
    ----------
    env : TabularEnv
    model : tabular.MDP
        The exact model ``(P, R, gamma)`` of ``env``.
    n_states, n_actions : int
    r_max : float
        ``env.r_max``, the largest reward a transition emits.
    """

    metadata = {"render_modes": []}

    def __init__(self, env: TabularEnv, max_steps: int | None = None) -> None:
        if not isinstance(env, TabularEnv):
            raise TypeError(
                f"env must be a tabular.envs.TabularEnv, got {type(env).__name__} {env!r}"
            )
        self.env = env
        self.max_steps = None if max_steps is None else check_scalar_int(max_steps, "max_steps", 1)
        self.observation_space = spaces.Box(0.0, 1.0, (env.n_states,), np.float32)
        self.action_space = spaces.Discrete(env.n_actions)
        self._eye = np.eye(env.n_states, dtype=np.float32)
        self._t = 0
        self._ended = True

    @property
    def model(self) -> Any:
        return self.env.model

    @property
    def n_states(self) -> int:
        return self.env.n_states

    @property
    def n_actions(self) -> int:
        return self.env.n_actions

    @property
    def r_max(self) -> float:
        return self.env.r_max

    @property
    def state(self) -> int | None:
        return self.env.state

    def v_max(self, gamma: float | None = None) -> float:
        """``r_max / (1 - gamma)`` (default ``gamma``: the model's): no value exceeds it."""
        gamma = self.model.gamma if gamma is None else check_scalar_gamma(gamma)
        return self.r_max / (1.0 - gamma)

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """Reset the tabular environment (``options["state"]`` picks the first state)."""
        super().reset(seed=seed)
        self.env.np_random = self.np_random
        s, _ = self.env.reset(options=options)
        self._t, self._ended = 0, False
        return self._eye[s].copy(), {"state": s}

    def step(self, action: int) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        if self._ended:
            raise RuntimeError("the episode has ended (or never started): call reset() first")
        if type(action) is not int:  # numpy scalars and 0-d arrays, as the other envs take
            action = _check_index(action, "action", self.n_actions)
        s, reward, _, _, _ = self.env.step(action)
        self._t += 1
        truncated = self.max_steps is not None and self._t >= self.max_steps
        self._ended = truncated
        return self._eye[s].copy(), reward, False, truncated, {"state": s}

    def __repr__(self) -> str:
        return f"OneHot({self.env!r}, max_steps={self.max_steps})"


# --------------------------------------------------------------------------------------------
# Registry
# --------------------------------------------------------------------------------------------


def _one_hot(name: str, *, max_steps: int | None = None, **params: Any) -> OneHot:
    """``OneHot(tabular.envs.make_env(name, **params), max_steps)``."""
    return OneHot(TABULAR_ENVIRONMENTS[name](**params), max_steps=max_steps)


def _mountain_car(**kwargs: Any) -> gymnasium.Env:
    """gymnasium's ``MountainCar-v0``, made with ``gymnasium.make`` and returned as is."""
    return gymnasium.make("MountainCar-v0", **kwargs)


#: Environment constructors by name (``deep.dqn`` and the validation runs use these names).
ENVIRONMENTS: dict[str, Callable[..., gymnasium.Env]] = {
    "visual-gridworld": VisualGridworld,
    "point-maze": PointMaze,
    **{name: functools.partial(_one_hot, name) for name in TABULAR_ENVIRONMENTS},
    "mountaincar": _mountain_car,
}


_REGISTRY_LOCK = threading.Lock()
#: Open :func:`registered` blocks per name.
_REGISTRY_USERS: dict[str, int] = {}


@contextlib.contextmanager
def registered(
    name: str, constructor: Callable[..., gymnasium.Env], *, argument: str = "name"
) -> Iterator[str]:
    """Make ``name`` a key of :data:`ENVIRONMENTS` (built by ``constructor``) for the ``with``
    block; yields ``name``. Reference-counted and thread-safe: nested and concurrent blocks
    share one entry (the first block's constructor), removed when the last one leaves, so the
    table is as before afterwards. A name the package already has outside any block is
    refused: ``ValueError`` naming ``argument`` and the value."""
    with _REGISTRY_LOCK:
        if _REGISTRY_USERS.get(name, 0) == 0:
            if name in ENVIRONMENTS:
                raise ValueError(f"{argument} = {name!r} is already a name of deep.envs")
            ENVIRONMENTS[name] = constructor
        _REGISTRY_USERS[name] = _REGISTRY_USERS.get(name, 0) + 1
    try:
        yield name
    finally:
        with _REGISTRY_LOCK:
            _REGISTRY_USERS[name] -= 1
            if _REGISTRY_USERS[name] == 0:
                del _REGISTRY_USERS[name]
                ENVIRONMENTS.pop(name, None)


def is_temporary(name: object) -> bool:
    """Whether ``name`` is in :data:`ENVIRONMENTS` only for an open :func:`registered`
    block."""
    with _REGISTRY_LOCK:
        return isinstance(name, str) and _REGISTRY_USERS.get(name, 0) > 0


def make_env(name: str, **kwargs: Any) -> gymnasium.Env:
    """Build the environment registered under ``name`` (see :data:`ENVIRONMENTS`)."""
    if not isinstance(name, str) or name not in ENVIRONMENTS:
        raise ValueError(f"name = {name!r} is not one of {sorted(ENVIRONMENTS)}")
    return ENVIRONMENTS[name](**kwargs)
