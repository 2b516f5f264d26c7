"""``simlemma worst-case``: exact worst-case values of a policy next to the closed-form bounds.

Loads ``M.npz`` (arrays ``P (S, A, S)``, ``R (S, A)``, ``gamma``), evaluates a policy (default:
an optimal policy of ``M``) over every model within the L1 radii ``--eps-t`` and reward radii
``--eps-r`` of ``M`` (:func:`tabular.robust.worst_case_evaluate`), and prints per state
``v_lower``, ``v``, ``v_upper`` and the widths, with the simulation-lemma bounds
(:func:`simlemma.bounds.tight`, Theorem 1, and :func:`simlemma.bounds.classic`, Eq. 4.4) at
``max eps_t`` and ``max eps_r`` and the ratio worst-case width / bound.

Reward range of the bounds. With ``--r-max R`` the rewards of ``M`` must lie in ``[0, R]``,
the reward intervals are clipped to it, and the bounds use ``r_max = R``. Without it the
intervals are not clipped, so the models of the set have rewards in
``[min R - eps_r, max R + eps_r]``; every value gap is unchanged by a common shift of all
rewards, so the bounds use the width of that range, ``r_max = max R - min R + 2 max eps_r``.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from simlemma_app._format import fixed, sig, sig_column, table

_DESCRIPTION = (
    "Exact largest and smallest value of a policy over all models within per-(s, a) L1 "
    "transition radii --eps-t and reward radii --eps-r of M (robust evaluation over "
    "rectangular sets), printed per state next to the simulation-lemma bounds (Theorem 1 "
    "'tight' and Eq. 4.4 'classic') with the ratio worst-case width / bound. Each radius is a "
    "number or a path to an .npy (S, A) array."
)


def _radius(text: str, flag: str) -> float | np.ndarray:
    from simlemma_app.cli import UsageError, load_npy

    try:
        return float(text)
    except ValueError:
        pass
    path = Path(text)
    if not path.exists() and not path.is_symlink():
        raise UsageError(f"{flag}: {text!r} is neither a number nor an existing .npy file")
    return load_npy(path, flag)


def cmd_worst_case(args: argparse.Namespace) -> int:
    import tabular
    from simlemma import bounds
    from simlemma_app.cli import UsageError, _load_mdp, load_npy
    from tabular.robust import worst_case_evaluate

    mdp = _load_mdp(args.model, "M")
    if not isinstance(mdp, tabular.MDP):
        raise UsageError("M: worst-case needs a discounted MDP (P, R, gamma)")
    eps_t = _radius(args.eps_t, "--eps-t")
    eps_r = _radius(args.eps_r, "--eps-r")
    if args.policy is None:
        policy = tabular.policy_iteration(mdp).policy
        policy_note = "optimal policy of M (policy iteration)"
    else:
        policy = load_npy(args.policy, "--policy")
        policy_note = args.policy
    res = worst_case_evaluate(mdp, policy, eps_t, eps_r, r_max=args.r_max)
    et_max = float(res.eps_t.max())
    er_max = float(res.eps_r.max())
    if res.r_max is not None:
        r_top = res.r_max
        r_note = "given --r-max (reward intervals clipped to [0, r_max])"
    else:
        r_top = float(mdp.R.max() - mdp.R.min()) + 2.0 * er_max
        r_note = "reward range of the set: max R - min R + 2 max eps_r"
    bound_rows = []
    width = float(res.width.max())
    if r_top > 0:
        for name in ("tight", "classic"):
            value = getattr(bounds, name)(mdp.gamma, et_max, er_max, r_top)
            ratio = width / value if value > 0 else None
            bound_rows.append({"bound": name, "value": value, "ratio": ratio})
    out = {
        "gamma": mdp.gamma,
        "n_states": mdp.n_states,
        "n_actions": mdp.n_actions,
        "policy": res.policy.tolist(),
        "policy_source": policy_note,
        "eps_t_max": et_max,
        "eps_r_max": er_max,
        "bound_r_max": r_top,
        "bound_r_max_source": r_note,
        "max_width": width,
        "bounds": bound_rows,
        **res.to_dict(),
    }
    if args.json:
        print(json.dumps(out, indent=2))
        return 0
    given = f"eps_t={args.eps_t}  eps_r={args.eps_r}" + (
        "" if args.r_max is None else f"  r_max={args.r_max}"
    )
    print(f"model      {args.model}: S={mdp.n_states}  A={mdp.n_actions}  "
          f"gamma={sig(mdp.gamma, 6)}")  # fmt: skip
    print(f"policy     {policy_note}")
    print(f"requested  {given}   (as given)")
    print(f"radii      max eps_t={sig(et_max)} (L1)  max eps_r={sig(er_max)}   (of the set used)")
    tight = bound_rows[0]["value"] if bound_rows else 0.0
    head = ("state", "v_lower", "v", "v_upper", "v - v_lower", "v_upper - v", "width / tight")
    values = [*res.v_lower, *res.v, *res.v_upper]
    scale = max((abs(float(x)) for x in values), default=0.0)
    cols = [sig_column(c, scale=scale) for c in (res.v_lower, res.v, res.v_upper)]
    cols += [sig_column(c, scale=scale) for c in (res.v - res.v_lower, res.v_upper - res.v)]
    ratios = [
        fixed(max(v - lo, up - v) / tight) if tight > 0 else "n/a"
        for lo, v, up in zip(res.v_lower, res.v, res.v_upper, strict=True)
    ]
    rows = [[str(s), *(c[s] for c in cols), ratios[s]] for s in range(mdp.n_states)]
    print(table(head, rows, align="lrrrrrr"))
    print(f"max worst-case width |V - V'| = {sig_column([width], scale=scale)[0]}")
    print(f"bounds at max eps_t, max eps_r, r_max={sig(r_top)} ({r_note}):")
    if bound_rows:
        brows = [[b["bound"], sig(b["value"]), "n/a" if b["ratio"] is None else fixed(b["ratio"])]
                 for b in bound_rows]  # fmt: skip
        print(table(("bound", "value", "width / bound"), brows, align="lrr", indent="  "))
    else:
        print("  n/a (the reward range is 0, so every gap is 0)")
    return 0


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``worst-case`` parser to the ``simlemma`` sub-parsers."""
    p = sub.add_parser(
        "worst-case",
        help="exact worst-case values of a policy over an L1/reward-interval model set",
        description=_DESCRIPTION,
    )
    p.add_argument("model", metavar="M.npz", help="model with arrays P (S, A, S), R (S, A), gamma")
    p.add_argument(
        "--eps-t", required=True, metavar="E", help="L1 radius in [0, 2], or an .npy (S, A) file"
    )
    p.add_argument(
        "--eps-r", required=True, metavar="E", help="reward radius >= 0, or an .npy (S, A) file"
    )
    p.add_argument("--policy", metavar="PI.npy", help="(S,) int or (S, A) float policy")
    p.add_argument("--r-max", type=float, help="clip reward intervals to [0, R_MAX]")
    p.add_argument("--json", action="store_true", help="emit the result as JSON")
    p.set_defaults(func=cmd_worst_case)
