"""The DQN of the deep layer: its targets are tabular.rules, and on a one-hot tabular problem its
loss is minimised at the tabular backups' values; replay keeps truncation apart from
termination; runs are deterministic; bad input is refused by name."""

from __future__ import annotations

import json

import numpy as np
import pytest

torch = pytest.importorskip("torch")

from deep import targets  # noqa: E402
from deep.dqn import DQNConfig, check_config, train  # noqa: E402
from deep.replay import Replay  # noqa: E402
from deep.run import record_json, run  # noqa: E402
from tabular import backups  # noqa: E402

torch.set_num_threads(1)


def _batch(seed, B=32, A=3):
    g = np.random.default_rng(seed)
    return (
        torch.tensor(g.random(B), dtype=torch.float64),
        torch.tensor((g.random(B) < 0.3).astype(float)),
        torch.tensor(g.uniform(0, 10, (B, A))),
        torch.tensor(g.uniform(0, 10, (B, A))),
        torch.tensor(g.random(B)),
        torch.tensor(g.random((B, A))),
    )


# ---------------------------------------------------------------- each target is its rule


@pytest.mark.parametrize("seed", range(3))
def test_plain_target_is_the_td_target(seed):
    r, term, qt, qo, _, _ = _batch(seed)
    y = targets.target("plain", r, term, qt, 0.9)
    np.testing.assert_allclose(y, r + 0.9 * (1 - term) * qt.max(1).values)
    y = targets.target("plain", r, term, qt, 0.9, q_next_online=qo)
    np.testing.assert_allclose(y, r + 0.9 * (1 - term) * qt.gather(1, qo.argmax(1, True))[:, 0])


@pytest.mark.parametrize("seed", range(3))
def test_bbe_target_adds_the_scaled_bonus_even_at_terminals(seed):
    r, term, qt, _, b, _ = _batch(seed)
    y = targets.target("bbe", r, term, qt, 0.9, bonus=b, scale=0.3)
    np.testing.assert_allclose(y, r + 0.3 * b + 0.9 * (1 - term) * qt.max(1).values)
    dead = term == 1
    np.testing.assert_allclose(y[dead], (r + 0.3 * b)[dead])


@pytest.mark.parametrize("seed", range(3))
def test_vmi_target_interpolates_and_keeps_eq_6_3s_optimism_at_terminals(seed):
    r, term, qt, _, b, _ = _batch(seed)
    y = targets.target("vmi", r, term, qt, 0.9, bonus=b, scale=2.0, v_max=12.0)
    w = np.clip(2.0 / (0.9 * 12.0) * b.numpy(), 0, 1)  # gamma in lambda is the scalar discount
    v = qt.max(1).values.numpy()
    # Eq. 6.3 with a terminal next state worth 0: the mass w still enters s_max (V_MAX)
    expected = r.numpy() + 0.9 * (w * 12.0 + (1 - w) * (1 - term.numpy()) * v)
    np.testing.assert_allclose(y, expected)
    dead = (term == 1).numpy()
    assert dead.any() and (w[dead] > 0).all()
    np.testing.assert_allclose(y[dead], r.numpy()[dead] + 0.9 * w[dead] * 12.0)


@pytest.mark.parametrize("seed", range(3))
def test_vmi_target_without_terminal_optimism_is_r_at_terminals(seed):
    r, term, qt, _, b, _ = _batch(seed)
    y = targets.target("vmi", r, term, qt, 0.9, bonus=b, scale=2.0, v_max=12.0,
                       vmi_terminal="no-optimism")  # fmt: skip
    w = np.clip(2.0 / (0.9 * 12.0) * b.numpy(), 0, 1)
    v = qt.max(1).values.numpy()
    expected = r.numpy() + 0.9 * (1 - term.numpy()) * (w * 12.0 + (1 - w) * v)
    np.testing.assert_allclose(y, expected)
    dead = (term == 1).numpy()
    np.testing.assert_allclose(y[dead], r[dead])


@pytest.mark.parametrize("dtype", [torch.float32, torch.float64])
def test_the_two_vmi_terminal_variants_agree_bit_for_bit_off_terminals(dtype):
    r, _, qt, _, b, _ = _batch(3)
    term = torch.zeros_like(r)
    r, term, qt, b = (x.to(dtype) for x in (r, term, qt, b))
    kw = dict(bonus=b, scale=2.0, v_max=12.0)
    a = targets.target("vmi", r, term, qt, 0.99, **kw)
    c = targets.target("vmi", r, term, qt, 0.99, vmi_terminal="no-optimism", **kw)
    assert torch.equal(a, c)


def test_vmi_at_a_terminal_transition_is_the_tabular_backup_into_a_zero_absorbing_state():
    # A one-state task whose only action ends the episode with reward r: as a tabular model,
    # it moves to an absorbing state worth 0. Eq. 6.3's backup there, by the tabular rule
    # (VMI with s_max appended), is what the deep target gives at a terminal transition.
    from tabular import rules

    r, w, v_max, gamma = 0.25, 0.4, 10.0, 0.9
    p_next = np.array([1.0])  # all mass on the absorbing state, worth 0
    tabular_value = rules.vmi_expectation(r, p_next, np.array([0.0]), gamma, w, v_max)
    bonus = torch.tensor([w * gamma * v_max])  # kappa = 1: w = bonus / (gamma V_MAX)
    y = targets.target("vmi", torch.tensor([r], dtype=torch.float64), torch.tensor([1.0]),
                       torch.tensor([[123.0]], dtype=torch.float64), gamma, bonus=bonus,
                       scale=1.0, v_max=v_max)  # fmt: skip
    np.testing.assert_allclose(float(y[0]), float(tabular_value), rtol=1e-12)
    np.testing.assert_allclose(float(y[0]), r + gamma * w * v_max, rtol=1e-12)


def test_clipping_makes_the_two_vmi_terminal_variants_one_on_a_goal_task():
    """On a goal task whose only reward is the terminal one, V_MAX = R_MAX = r at the goal:
    Eq. 6.3's terminal target r + gamma w V_MAX exceeds V_MAX for every w > 0, so clipping at
    V_MAX (footnote 3) cuts it back to r, the no-optimism target. Measuring the variants
    apart therefore needs clipping off, or a task whose terminal reward is below V_MAX (a
    pilot on the visual gridworld with clipping on gave the same runs for both)."""
    r = torch.tensor([1.0, 1.0], dtype=torch.float64)
    term = torch.ones(2, dtype=torch.float64)
    qt = torch.zeros(2, 2, dtype=torch.float64)
    kw = dict(bonus=torch.tensor([0.1, 1.0], dtype=torch.float64), scale=0.5, v_max=1.0)
    eq63 = targets.target("vmi", r, term, qt, 0.9, clip=True, **kw)
    none = targets.target("vmi", r, term, qt, 0.9, clip=True, vmi_terminal="no-optimism", **kw)
    assert torch.equal(eq63, none) and torch.equal(eq63, r)
    assert torch.all(targets.target("vmi", r, term, qt, 0.9, **kw) > r)  # unclipped: apart


def test_an_unknown_vmi_terminal_variant_is_refused_by_name():
    r, term, qt, _, b, _ = _batch(0)
    with pytest.raises(ValueError, match=r"^vmi_terminal must be one of .*got 'zero'"):
        targets.target("vmi", r, term, qt, 0.9, bonus=b, scale=1.0, v_max=12.0,
                       vmi_terminal="zero")  # fmt: skip


@pytest.mark.parametrize("seed", range(3))
def test_doie_target_bootstraps_from_the_next_states_optimistic_values(seed):
    r, term, qt, qo, _, k = _batch(seed)
    q_plus_t = k * qt + (1 - k) * 12.0
    y = targets.target("doie", r, term, qt, 0.9, knownness_next=k, v_max=12.0)
    np.testing.assert_allclose(y, r + 0.9 * (1 - term) * q_plus_t.max(1).values)
    # Double DQN: the action is greedy in the online network's Q+ (Eq. 5.3).
    a = (k * qo + (1 - k) * 12.0).argmax(1, keepdim=True)
    y = targets.target("doie", r, term, qt, 0.9, q_next_online=qo, knownness_next=k, v_max=12.0)
    np.testing.assert_allclose(y, r + 0.9 * (1 - term) * q_plus_t.gather(1, a)[:, 0])


def test_clipping_caps_every_target_at_v_max():
    r, term, qt, _, b, _ = _batch(7)
    y = targets.target("bbe", r, term, qt, 0.99, bonus=b, scale=50.0, v_max=5.0, clip=True)
    assert float(y.max()) <= 5.0
    unclipped = targets.target("bbe", r, term, qt, 0.99, bonus=b, scale=50.0, v_max=5.0)
    np.testing.assert_allclose(y, torch.minimum(unclipped, torch.tensor(5.0)))


# ---------------------------------------------------------------- the bridge to tabular


def _tabular_data(seed, S=5, A=2, n_per_pair=40):
    """A random MDP and, for every pair, n transitions: one-hot observations, the empirical
    model and exact counts."""
    g = np.random.default_rng(seed)
    P = g.dirichlet(np.ones(S), (S, A))
    R = g.random((S, A)) * 0.5
    eye = np.eye(S, dtype=np.float32)
    obs, act, rew, nxt = [], [], [], []
    counts = np.zeros((S, A, S))
    for s in range(S):
        for a in range(A):
            for _ in range(n_per_pair):
                s2 = int(g.choice(S, p=P[s, a]))
                obs.append(eye[s]), act.append(a), rew.append(R[s, a]), nxt.append(eye[s2])
                counts[s, a, s2] += 1
    p_hat = counts / counts.sum(-1, keepdims=True)
    return (torch.tensor(np.array(obs)), torch.tensor(act), torch.tensor(rew),
            torch.tensor(np.array(nxt)), p_hat, R)  # fmt: skip


@pytest.mark.parametrize("rule", ["plain", "bbe", "vmi", "doie"])
def test_loss_is_minimised_at_the_tabular_backup(rule):
    """With every pair in the batch, a one-hot (tabular) Q and a squared loss, the minimiser of
    the DQN loss is the per-pair mean target, which is the tabular backup of the same rule on
    the empirical model: empirical, MBIE-EB, VMI, and DOIE's Q+ bootstrap."""
    S, A, gamma, v_max = 5, 2, 0.9, 6.0
    obs, act, rew, nxt, p_hat, R = _tabular_data(0)
    g = np.random.default_rng(1)
    q_next_table = g.uniform(0, 4, (S, A))  # the target network's values, any
    n = torch.full((S, A), 40.0)
    bonus_table = 1.0 / torch.sqrt(n)  # exact counts: every pair seen 40 times
    k_table = g.random((S, A))  # knownness of every pair, any in [0, 1]
    s_idx, s2_idx = obs.argmax(1), nxt.argmax(1)
    qt = torch.tensor(q_next_table)[s2_idx]
    y = targets.target(
        rule, rew, torch.zeros(len(rew), dtype=torch.float64), qt, gamma,
        bonus=bonus_table[s_idx, act].double(), knownness_next=torch.tensor(k_table)[s2_idx],
        scale=0.5, v_max=v_max,
    )  # fmt: skip
    # Minimise sum (Q[s, a] - y)^2 over a tabular Q by gradient descent (a one-hot linear net).
    Q = torch.zeros(S, A, dtype=torch.float64, requires_grad=True)
    opt = torch.optim.SGD([Q], lr=0.5)
    for _ in range(400):
        opt.zero_grad()
        loss = ((Q[s_idx, act] - y) ** 2).sum() / (len(y) / (S * A))
        loss.backward()
        opt.step()
    v = q_next_table.max(1)
    B = bonus_table.double().numpy()
    if rule == "plain":
        expected = backups.empirical_backup(R, p_hat, v, gamma)
    elif rule == "bbe":
        expected = backups.mbie_eb_backup(R, p_hat, v, gamma, 0.5 * B)
    elif rule == "vmi":
        w = np.clip(0.5 / (gamma * v_max) * B, 0, 1)
        expected = backups.vmi_backup(R, p_hat, v, gamma, w, v_max)
    else:
        v_plus = (k_table * q_next_table + (1 - k_table) * v_max).max(1)
        expected = backups.empirical_backup(R, p_hat, v_plus, gamma)
    np.testing.assert_allclose(Q.detach().numpy(), expected, rtol=0, atol=1e-9)


# ---------------------------------------------------------------- replay


def test_truncation_is_not_termination():
    rb = Replay(8, (2,), seed=0)
    rb.add(np.zeros(2), 0, 1.0, np.ones(2), terminated=False, truncated=True)
    rb.add(np.ones(2), 1, 0.0, np.zeros(2), terminated=True, truncated=False)
    b = rb.all()
    np.testing.assert_array_equal(b.terminated, [0.0, 1.0])
    np.testing.assert_array_equal(b.truncated, [1.0, 0.0])
    y = targets.target("plain", b.rewards, b.terminated, torch.tensor([[2.0], [3.0]]), 0.5)
    np.testing.assert_allclose(y, [1.0 + 0.5 * 2.0, 0.0])  # the truncated one bootstraps


def test_replay_is_a_seeded_ring_buffer():
    a, b = Replay(5, (1,), seed=3), Replay(5, (1,), seed=3)
    for i in range(8):
        for rb in (a, b):
            rb.add(np.array([i]), i % 2, float(i), np.array([i + 1]), False, False)
    assert len(a) == 5
    np.testing.assert_array_equal(np.sort(a.all().obs[:, 0]), [3, 4, 5, 6, 7])
    np.testing.assert_array_equal(a.sample(16).indices, b.sample(16).indices)


def test_prioritized_replay_samples_by_priority():
    rb = Replay(4, (1,), seed=0, prioritized=True, alpha=1.0)
    for i in range(4):
        rb.add(np.array([i]), 0, 0.0, np.array([i]), False, False)
    rb.update_priorities(np.arange(4), np.array([1.0, 1.0, 1.0, 97.0]))
    idx = rb.sample(4000).indices
    assert 0.95 < np.mean(idx == 3) < 0.99
    w = rb.sample(64).weights
    assert float(w.max()) == 1.0 and float(w.min()) > 0


# ---------------------------------------------------------------- runs


def _small(**kw):
    base = dict(env="riverswim", steps=600, learning_starts=100, batch_size=16, hidden=(16,),
                target_every=50, eps_decay=300, buffer_size=1000)  # fmt: skip
    base.update(kw)
    return DQNConfig(**base)


@pytest.mark.parametrize(
    "rule, novelty", [("plain", None), ("bbe", "exact-counts"), ("vmi", "exact-counts"),
                      ("doie", "exact-counts")],
)  # fmt: skip
def test_a_run_is_a_pure_function_of_its_configuration(rule, novelty, tmp_path):
    c = _small(rule=rule, novelty=novelty, kappa=0.5, seed=4)
    r1, _ = run(c, out=tmp_path / "a")
    r2, _ = run(c, out=tmp_path / "b")
    assert record_json(r1) == record_json(r2)
    (f1,) = [p for p in (tmp_path / "a").glob("*.json") if "timing" not in p.name]
    (f2,) = [p for p in (tmp_path / "b").glob("*.json") if "timing" not in p.name]
    assert f1.read_bytes() == f2.read_bytes()
    rec = json.loads(f1.read_text())
    assert rec["config"]["rule"] == rule and "elapsed" not in rec
    assert record_json(run(_small(rule=rule, novelty=novelty, kappa=0.5, seed=5))[0]) != (
        record_json(r1)
    )


def test_vmi_stays_bounded_where_bbe_compounds():
    """Sec. 6.2.2: with a large bonus scale, BBE's values grow past V_MAX; VMI's stay at most
    V_MAX (clipping off in both)."""
    kw = dict(env="combolock", novelty="exact-counts", kappa=50.0, steps=3000, seed=1,
              gamma=0.9, lr=1e-3, batch_size=32, hidden=(32,), buffer_size=3000)  # fmt: skip
    bbe = train(_small(rule="bbe", **kw))
    vmi = train(_small(rule="vmi", **kw))
    assert vmi.max_q_over_v_max <= 1.05
    assert bbe.max_q_over_v_max > 1.5


@pytest.mark.parametrize(
    "kw, match",
    [
        (dict(env="nope"), "env"),
        (dict(rule="greedy"), "rule"),
        (dict(rule="bbe"), "novelty"),
        (dict(rule="doie", novelty="cfn"), "novelty"),
        (dict(novelty="magic"), "novelty"),
        (dict(kappa=-1.0), "kappa"),
        (dict(kappa=float("nan")), "kappa"),
        (dict(gamma=1.0), "gamma"),
        (dict(steps=0), "steps"),
        (dict(batch_size=-3), "batch_size"),
        (dict(hidden=()), "hidden"),
        (dict(v_max=-2.0), "v_max"),
        (dict(seed=-1), "seed"),
        (dict(loss="l1"), "loss"),
    ],
)
def test_bad_configurations_are_refused_by_name(kw, match):
    with pytest.raises(ValueError, match=match):
        check_config(DQNConfig(**kw))


class _Broken:
    """A one-state environment whose reward or observation turns non-finite at step 3."""

    def __init__(self, what):
        import gymnasium

        self.what, self.t = what, 0
        self.action_space = gymnasium.spaces.Discrete(2)
        self.observation_space = gymnasium.spaces.Box(0.0, 1.0, (2,), np.float32)

    def reset(self, seed=None):
        self.t = 0
        return np.zeros(2, np.float32), {}

    def step(self, action):
        self.t += 1
        bad = self.t >= 3
        obs = np.array([np.nan if bad and self.what == "obs" else 0.0, 1.0], np.float32)
        reward = float("nan") if bad and self.what == "reward" else 0.0
        return obs, reward, False, False, {}


@pytest.mark.parametrize("what, match", [("reward", "reward"), ("obs", "observation")])
def test_non_finite_rewards_and_observations_are_refused(what, match, monkeypatch):
    from deep import envs

    monkeypatch.setitem(envs.ENVIRONMENTS, "broken", lambda: _Broken(what))
    with pytest.raises(ValueError, match=match):
        train(DQNConfig(env="broken", steps=10, learning_starts=1, batch_size=2))


def test_train_restores_the_callers_thread_count():
    before = torch.get_num_threads()
    torch.set_num_threads(2)
    try:
        train(DQNConfig(env="riverswim", steps=20, learning_starts=5, batch_size=4))
        assert torch.get_num_threads() == 2
    finally:
        torch.set_num_threads(before)
