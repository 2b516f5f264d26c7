"""The DQN loop's call sites (``deep.dqn._train``): which arguments go where.

A run of :func:`deep.dqn.train` on a small one-hot chain, with spies on everything the
loop hands its inputs to (the environment, the replay buffer, the novelty module, the target
function, the loss, the optimizer, gradient clipping, the networks). At every training step the
target the loop computed must equal the rule's formula from :mod:`tabular.rules` evaluated on
the *right* inputs: the target network's values of the **next** observations, the online
network's values of the next observations for double DQN's action, DOIE's knownness of the
**next** observations (thesis Eq. 5.2), the bonus of the sampled pair ``(s, a)`` (Eq. 2.7,
6.4), the scalar discount ``gamma`` in VMI's ``lambda = kappa / (gamma V_MAX)`` (Eq. 6.5) and
``gamma (1 - terminated)`` in the bootstrap. Each test also checks that the wrong inputs (current
observations, the other network, ``gamma`` and ``kappa`` exchanged, ...) would have given a
different target on this run, so that it fails when an argument is swapped
(``benchmarks/mutation.py`` mutates these call sites).
"""

from __future__ import annotations

import types

import numpy as np
import pytest

torch = pytest.importorskip("torch")

from deep import dqn, envs, novelty, targets  # noqa: E402
from deep.dqn import DQNConfig  # noqa: E402
from tabular import rules  # noqa: E402

torch.set_num_threads(1)

V_MAX = 7.0
TARGET_EVERY = 40


class _Chain:
    """A one-hot chain of 5 states and 3 actions (``s' = s + a`` capped at 4): rewards that
    differ by pair, termination at the last state, truncation after 8 steps; so that rewards,
    terminal flags, observations and next observations all differ within a batch."""

    S, A = 5, 3

    def __init__(self):
        import gymnasium

        self.action_space = gymnasium.spaces.Discrete(self.A)
        self.observation_space = gymnasium.spaces.Box(0.0, 1.0, (self.S,), np.float32)
        self.s = self.t = 0

    def _obs(self):
        return np.eye(self.S, dtype=np.float32)[self.s]

    def reset(self, seed=None, options=None):
        self.s = self.t = 0
        return self._obs(), {}

    def step(self, action):
        reward = 0.1 * (self.s + 1) * (int(action) + 1)
        self.s, self.t = min(self.s + int(action), self.S - 1), self.t + 1
        return self._obs(), reward, self.s == self.S - 1, self.t >= 8, {}


def _config(rule: str, **kw) -> DQNConfig:
    nov = None if rule == "plain" else "exact-counts"
    base = dict(env="spy-chain", env_kwargs={}, rule=rule, novelty=nov,
                kappa=0.8, gamma=0.9, v_max=V_MAX, steps=70, learning_starts=12,
                batch_size=16, hidden=(16,), train_every=1, novelty_every=1,
                target_every=TARGET_EVERY, eps_start=0.0, eps_end=0.0, eps_decay=1,
                lr=3e-2, adam_eps=1e-6, grad_clip=0.5, seed=3)  # fmt: skip
    # Seed 3: a run (deterministic) in which every wrong input tried by _Spies.check_target
    # changes some target; each test's power assertions name the one that would not.
    base.update(kw)
    return DQNConfig(**base)


def _differs(a: torch.Tensor, b: torch.Tensor) -> bool:
    return not torch.allclose(a.float(), b.float(), rtol=1e-5, atol=1e-6)


class _Spies:
    """Installs the spies (``monkeypatch``) and checks every call against the formula."""

    def __init__(self, monkeypatch: pytest.MonkeyPatch, c: DQNConfig) -> None:
        self.c = c
        self.nets: list[torch.nn.Module] = []  # [online, target]
        self.initial_target: list[torch.Tensor] | None = None
        self.module = None
        self.steps = 0  # environment steps taken
        self.obs = None  # the environment's current observation
        self.last: tuple | None = None  # the last transition (obs, a, r, next_obs, term, trunc)
        self.batch = None
        self.calls = {"target": 0, "loss": 0, "act": 0, "add": 0, "observe": 0, "clip": 0}
        self.power: dict[str, bool] = {}
        self.episodes: list[tuple[float, int, int]] = []  # (return, length, end step)
        self._episode = (0.0, 0)
        self.bonuses: list[torch.Tensor] = []
        self.losses: list[float] = []
        spies = self

        real_q_network = dqn.q_network

        def q_network(*args, **kwargs):
            net = real_q_network(*args, **kwargs)
            spies.nets.append(net)
            return net

        def deepcopy(x):
            import copy

            y = copy.deepcopy(x)
            if x is spies.nets[0]:
                spies.nets.append(y)
                spies.initial_target = [p.detach().clone() for p in y.parameters()]
            return y

        monkeypatch.setattr(dqn, "q_network", q_network)
        monkeypatch.setattr(dqn, "copy", types.SimpleNamespace(deepcopy=deepcopy))

        real_make_env = envs.make_env

        def make_env(name, **kwargs):
            return _Env(real_make_env(name, **kwargs), spies)

        monkeypatch.setattr(envs, "make_env", make_env)

        real_make_novelty = novelty.make_novelty

        def make_novelty(*args, **kwargs):
            spies.module = real_make_novelty(*args, **kwargs)
            real_observe = spies.module.observe_trusted

            def observe_trusted(obs, actions):
                o, a = spies.last[0], spies.last[1]  # the pair just acted in
                np.testing.assert_array_equal(obs.numpy(), np.asarray(o, np.float32)[None])
                np.testing.assert_array_equal(actions.numpy(), [a])
                spies.calls["observe"] += 1
                return real_observe(obs, actions)

            spies.module.observe_trusted = observe_trusted
            return spies.module

        monkeypatch.setattr(novelty, "make_novelty", make_novelty)

        class Replay(dqn.Replay):
            def __init__(self, capacity, obs_shape, *, seed, prioritized):
                assert (capacity, prioritized) == (c.buffer_size, c.prioritized)
                assert isinstance(seed, np.random.SeedSequence)  # the replay's own stream
                super().__init__(capacity, obs_shape, seed=seed, prioritized=prioritized)

            def add(self, obs, action, reward, next_obs, terminated, truncated):
                o, a, r, o2, term, trunc = spies.last
                np.testing.assert_array_equal(obs, o)
                np.testing.assert_array_equal(next_obs, o2)
                assert (action, reward, terminated, truncated) == (a, r, term, trunc)
                spies.calls["add"] += 1
                return super().add(obs, action, reward, next_obs, terminated, truncated)

            def sample(self, batch_size):
                spies.batch = super().sample(batch_size)
                return spies.batch

        monkeypatch.setattr(dqn, "Replay", Replay)

        real_target = targets.target

        def target(*args, **kwargs):
            y = real_target(*args, **kwargs)
            spies.check_target(y)
            return y

        monkeypatch.setattr(targets, "target", target)

        class Loss(torch.nn.SmoothL1Loss):
            def forward(self, a, b):
                spies.check_loss(a, b)
                return super().forward(a, b)

        monkeypatch.setattr(torch.nn, "SmoothL1Loss", Loss)

        real_clip = torch.nn.utils.clip_grad_norm_

        def clip_grad_norm_(parameters, max_norm, *args, **kwargs):
            parameters = list(parameters)
            assert [id(p) for p in parameters] == [id(p) for p in spies.nets[0].parameters()]
            assert max_norm == c.grad_clip
            spies.calls["clip"] += 1
            return real_clip(parameters, max_norm, *args, **kwargs)

        monkeypatch.setattr(torch.nn.utils, "clip_grad_norm_", clip_grad_norm_)

        real_adam = torch.optim.Adam

        def adam(params, **kwargs):
            params = list(params)
            assert [id(p) for p in params] == [id(p) for p in spies.nets[0].parameters()]
            assert kwargs["lr"] == c.lr and kwargs["eps"] == c.adam_eps
            return real_adam(params, **kwargs)

        monkeypatch.setattr(torch.optim, "Adam", adam)

    # ---------------------------------------------------------------- the expected values

    def _power(self, name: str, differs: bool) -> None:
        self.power[name] = self.power.get(name, False) or differs

    def expected_action(self, obs: np.ndarray) -> int:
        x = torch.as_tensor(np.asarray(obs, np.float32))[None]
        with torch.no_grad():
            q = self.nets[0](x)
            if self.c.rule != "doie":
                return int(q.argmax(dim=1)[0])
            k = self.module.knownness_all_trusted(x)
            return int(rules.doie_action(q, k, V_MAX)[0])  # Eq. 5.3, current pairs

    def formula(self, qt, qo, knownness, bonus, gamma, kappa, batch,
                vmi_terminal=None) -> torch.Tensor:  # fmt: skip
        """The rule's target from tabular.rules on explicit inputs (deep.targets' table)."""
        c = self.c
        vmi_terminal = c.vmi_terminal if vmi_terminal is None else vmi_terminal
        gamma_t = gamma * (1.0 - batch.terminated)
        r = batch.rewards
        if c.rule == "doie":
            if c.double:
                a = rules.doie_action(qo, knownness, V_MAX)  # Eq. 5.3 in the online net
                q_plus = rules.q_plus(qt, knownness, V_MAX)  # Eq. 5.1
                y = rules.td_target(r, q_plus.gather(1, a[:, None])[:, 0], gamma_t)
            else:
                y = rules.doie_target(r, qt, knownness, V_MAX, gamma_t)  # Eq. 5.2
        else:
            v = qt.gather(1, qo.argmax(1, keepdim=True))[:, 0] if c.double else qt.max(1).values
            if c.rule == "plain":
                y = rules.td_target(r, v, gamma_t)  # Eq. 2.5
            elif c.rule == "bbe":
                y = rules.bbe_target(r, v, kappa * bonus, gamma_t)  # Eq. 2.7
            else:
                w = rules.vmi_weight(kappa, bonus, gamma, V_MAX)  # Eq. 6.5
                if vmi_terminal == "eq-6.3":  # a terminal s' worth 0, s_max still V_MAX
                    y = rules.vmi_target(r, v * (1.0 - batch.terminated), w, V_MAX, gamma)
                else:
                    y = rules.vmi_target(r, v, w, V_MAX, gamma_t)  # Eq. 6.4
        return rules.clip_target(y, V_MAX) if c.clip else y

    def check_target(self, y: torch.Tensor) -> None:
        c, b, (online, target_net) = self.c, self.batch, self.nets
        with torch.no_grad():
            qt, qo = target_net(b.next_obs), online(b.next_obs)
            qt_s, qo_s = target_net(b.obs), online(b.obs)
        mod = self.module
        kn = kn_s = bonus = bonus_n = None
        if c.rule == "doie":
            kn, kn_s = mod.knownness_all_trusted(b.next_obs), mod.knownness_all_trusted(b.obs)
        if c.rule in ("bbe", "vmi"):
            bonus = mod.bonus_trusted(b.obs, b.actions)
            bonus_n = mod.bonus_trusted(b.next_obs, b.actions)
        want = self.formula(qt, qo, kn, bonus, c.gamma, c.kappa, b)
        np.testing.assert_allclose(y.numpy(), want.numpy(), rtol=1e-6, atol=1e-6)
        swapped = types.SimpleNamespace(rewards=b.terminated, terminated=b.rewards)
        self._power("rewards and terminated exchanged", _differs(
            self.formula(qt, qo, kn, bonus, c.gamma, c.kappa, swapped), want))  # fmt: skip
        self._power("terminal transitions", bool(b.terminated.any()))
        # the same formula on the wrong inputs would have been caught
        self._power("target net at obs", _differs(self.formula(qt_s, qo, kn, bonus, c.gamma,
                                                                c.kappa, b), want))  # fmt: skip
        self._power("online net for the bootstrap", _differs(
            self.formula(qo, qo, kn, bonus, c.gamma, c.kappa, b), want))  # fmt: skip
        if c.double:
            self._power("online net at obs", _differs(
                self.formula(qt, qo_s, kn, bonus, c.gamma, c.kappa, b), want))  # fmt: skip
            self._power("target net for the action", _differs(
                self.formula(qt, qt, kn, bonus, c.gamma, c.kappa, b), want))  # fmt: skip
        if kn is not None:
            self._power("knownness at obs", _differs(
                self.formula(qt, qo, kn_s, bonus, c.gamma, c.kappa, b), want))  # fmt: skip
        if bonus is not None:
            self.bonuses.append(bonus)
            self._power("bonus at next_obs", _differs(
                self.formula(qt, qo, kn, bonus_n, c.gamma, c.kappa, b), want))  # fmt: skip
            self._power("gamma and kappa exchanged", _differs(
                self.formula(qt, qo, kn, bonus, c.kappa, c.gamma, b), want))  # fmt: skip
        if c.rule == "vmi":
            other = "no-optimism" if c.vmi_terminal == "eq-6.3" else "eq-6.3"
            self._power("the other vmi_terminal variant", _differs(
                self.formula(qt, qo, kn, bonus, c.gamma, c.kappa, b, other), want))  # fmt: skip
        # the target network is the online one as of the last copy (every TARGET_EVERY steps)
        params = [p.detach() for p in target_net.parameters()]
        if self.steps <= TARGET_EVERY:
            for p, p0 in zip(params, self.initial_target, strict=True):
                torch.testing.assert_close(p, p0, rtol=0, atol=0)
        elif self.steps == TARGET_EVERY + 1:
            for p, q in zip(params, online.parameters(), strict=True):
                torch.testing.assert_close(p, q.detach(), rtol=0, atol=0)
        self.calls["target"] += 1
        self._y = want

    def check_loss(self, a: torch.Tensor, b: torch.Tensor) -> None:
        batch, online = self.batch, self.nets[0]
        with torch.no_grad():
            q_sa = online(batch.obs).gather(1, batch.actions[:, None])[:, 0]
        # Huber is symmetric in (input, target): either order is the same loss
        pairs = ((a, b), (b, a))
        assert any(not _differs(x, q_sa) and not _differs(z, self._y) for x, z in pairs)
        per = torch.nn.functional.smooth_l1_loss(q_sa, self._y, reduction="none")
        self.losses.append(float((per * batch.weights).mean()))
        self.calls["loss"] += 1


class _Env:
    """The real environment, recording its transitions and checking each action is greedy."""

    def __init__(self, env, spies: _Spies) -> None:
        self.env, self.spies = env, spies
        self.action_space, self.observation_space = env.action_space, env.observation_space

    def __getattr__(self, name):
        return getattr(self.env, name)

    def reset(self, **kwargs):
        obs, info = self.env.reset(**kwargs)
        self.spies.obs = obs
        return obs, info

    def step(self, action):
        s = self.spies
        if s.nets:  # eps = 0: every action is greedy in the current observation's values
            assert action == s.expected_action(s.obs)
            s.calls["act"] += 1
        obs, reward, terminated, truncated, info = self.env.step(action)
        s.last = (s.obs, action, float(reward), obs, bool(terminated), bool(truncated))
        s.obs = obs
        s.steps += 1
        ret, length = s._episode
        s._episode = (ret + float(reward), length + 1)
        if terminated or truncated:
            s.episodes.append((*s._episode, s.steps))
            s._episode = (0.0, 0)
        return obs, reward, terminated, truncated, info


def _run(monkeypatch, rule, **kw):
    monkeypatch.setitem(envs.ENVIRONMENTS, "spy-chain", _Chain)
    c = _config(rule, **kw)
    spies = _Spies(monkeypatch, c)
    rec = dqn.train(c)
    n_train = c.steps - c.learning_starts
    assert spies.calls["target"] == spies.calls["loss"] == spies.calls["clip"] == n_train
    assert spies.calls["act"] == spies.calls["add"] == c.steps
    if c.novelty is not None:
        assert spies.calls["observe"] == c.steps
    # the record holds what was measured, each in its field
    assert spies.episodes and rec.episode_returns == [e[0] for e in spies.episodes]
    assert rec.episode_lengths == [e[1] for e in spies.episodes]
    assert rec.episode_end_steps == [e[2] for e in spies.episodes]
    blocks = [spies.losses[i:i + 25] for i in range(0, len(spies.losses), 25)]
    np.testing.assert_allclose(rec.losses, [np.mean(b) for b in blocks], rtol=1e-5)
    assert rec.v_max == V_MAX and rec.config == c.to_dict()
    if spies.bonuses:
        allb = torch.cat(spies.bonuses)
        assert rec.bonus_mean == pytest.approx(float(allb.mean()), rel=1e-5)
        assert rec.bonus_max == pytest.approx(float(allb.max()), rel=1e-6)
        assert rec.bonus_mean != rec.bonus_max
    else:
        assert rec.bonus_mean == rec.bonus_max == 0.0
    # training moved the online network away from the target's initial copy
    online = [p.detach() for p in spies.nets[0].parameters()]
    assert any(_differs(p, p0) for p, p0 in zip(online, spies.initial_target, strict=True))
    return spies, rec


@pytest.mark.parametrize("double", [True, False])
def test_doie_bootstraps_from_the_knownness_of_the_next_observations(monkeypatch, double):
    """Eq. 5.2: ``y = r + gamma max_a' Q+(s', a')`` with ``kappa(s', a')``; acting uses
    ``kappa(s, a)`` of the current observation (Eq. 5.3)."""
    spies, _ = _run(monkeypatch, "doie", double=double)
    assert spies.power == {k: True for k in spies.power} and "knownness at obs" in spies.power


@pytest.mark.parametrize(("rule", "vmi_terminal"), [("bbe", "eq-6.3"), ("vmi", "eq-6.3"),
                                                   ("vmi", "no-optimism")])  # fmt: skip
def test_bonus_rules_use_the_sampled_pairs_bonus_and_the_scalar_discount(
    monkeypatch, rule, vmi_terminal
):
    """Eq. 2.7 (``kappa B(s, a)``) and Eq. 6.4-6.5 (``lambda = kappa / (gamma V_MAX)`` with the
    scalar ``gamma``; ``gamma (1 - terminated)`` in the bootstrap only; VMI at terminal
    transitions as the configuration's ``vmi_terminal`` says)."""
    spies, rec = _run(monkeypatch, rule, clip=rule == "bbe", vmi_terminal=vmi_terminal)
    for k in ("bonus at next_obs", "gamma and kappa exchanged", "target net at obs",
              "online net for the bootstrap", "rewards and terminated exchanged",
              "terminal transitions"):  # fmt: skip
        assert spies.power[k], k
    if rule == "vmi":
        assert spies.power["the other vmi_terminal variant"]
    assert rec.bonus_max > 0


@pytest.mark.parametrize("double", [True, False])
def test_plain_targets_use_the_target_net_at_the_next_observations(monkeypatch, double):
    """Eq. 2.5 with ``V(s') = max_a' Q_target(s', a')`` (double DQN: ``a'`` greedy in the
    online network)."""
    spies, _ = _run(monkeypatch, "plain", double=double)
    assert spies.power == {k: True for k in spies.power}
    assert ("online net at obs" in spies.power) == double


def test_the_records_max_q_is_the_online_nets_at_the_sampled_observations(monkeypatch):
    seen: list[float] = []
    real = _Spies.check_loss

    def check_loss(self, a, b):
        with torch.no_grad():
            seen.append(float(self.nets[0](self.batch.obs).max()) / V_MAX)
        return real(self, a, b)

    monkeypatch.setattr(_Spies, "check_loss", check_loss)
    _, rec = _run(monkeypatch, "plain")
    assert rec.max_q_over_v_max == pytest.approx(max(seen), rel=1e-6)


def test_v_max_defaults_to_the_environments_then_r_max_over_one_minus_gamma():
    """``V_MAX``: the configuration's, else the environment's ``v_max(gamma)``, else
    ``r_max / (1 - gamma)`` (Sec. 4.2)."""
    env = envs.make_env("riverswim")
    assert dqn._v_max(env, 0.9, 3.5) == 3.5
    assert dqn._v_max(env, 0.9, None) == pytest.approx(env.v_max(0.9))
    bare = types.SimpleNamespace(r_max=2.0)
    assert dqn._v_max(bare, 0.75, None) == pytest.approx(2.0 / (1.0 - 0.75))
    assert dqn._v_max(types.SimpleNamespace(), 0.5, None) == pytest.approx(1.0 / 0.5)


def test_a_non_finite_observation_is_refused_at_the_step_that_returns_it(monkeypatch):
    """The check reads the new observation (``next_obs``), not the previous one: a run whose
    last step returns a non-finite observation is refused."""
    import gymnasium

    class Bad:
        action_space = gymnasium.spaces.Discrete(2)
        observation_space = gymnasium.spaces.Box(0.0, 1.0, (2,), np.float32)

        def __init__(self):
            self.t = 0

        def reset(self, seed=None):
            self.t = 0
            return np.zeros(2, np.float32), {}

        def step(self, action):
            self.t += 1
            obs = np.array([np.nan if self.t >= 3 else 0.0, 1.0], np.float32)
            return obs, 0.0, False, False, {}

    monkeypatch.setitem(envs.ENVIRONMENTS, "bad", Bad)
    with pytest.raises(ValueError, match="observation at step 3"):
        dqn.train(DQNConfig(env="bad", steps=3, learning_starts=1, batch_size=2))


# ---------------------------------------------------------------- fitted Q iteration (fitted-q)


def _fq_config(rule: str) -> dict:
    c = {"id": f"spy-{rule}", "env": "combolock", "env_kwargs": {"n": 4}, "rule": rule,
         "kappa": 0.7 if rule in ("bbe", "vmi") else 0.0, "seed": 1, "gamma": 0.9,
         "n_max": 3, "hidden": [8], "iterations": 3, "steps": 2, "lr": 1e-2}  # fmt: skip
    if rule == "doie":
        c["m"] = 1.0
    return c


@pytest.mark.parametrize("rule", ["plain", "bbe", "vmi", "doie"])
def test_fitted_q_regresses_the_online_net_at_s_on_targets_at_s_next(monkeypatch, rule):
    """``deep.validate.fitted_q``: every round the target network is the online one, the
    target is the rule's (``deep.targets.target``) on the target network's values of the
    **next** states, the frozen counts' bonus of ``(s, a)`` and knownness of ``s'`` (Eq. 5.2),
    the scalar ``gamma`` and ``kappa``, and ``V_MAX = 1 / (1 - gamma)``; the regression is of
    the online network's ``Q(s, a)``."""
    from deep.validate import fitted_q as fq

    c = _fq_config(rule)
    data = fq.collect(c)
    nov = fq._novelty(data, c.get("m", 2.0))
    eye = torch.eye(data.n_states)
    obs, nxt = eye[torch.as_tensor(data.s)], eye[torch.as_tensor(data.s_next)]
    gamma, v_max = c["gamma"], 1.0 / (1.0 - c["gamma"])
    nets: list[torch.nn.Module] = []
    calls = {"target": 0, "fit": 0}
    power: dict[str, bool] = {}

    def deepcopy(x):
        import copy

        y = copy.deepcopy(x)
        nets[:] = [x, y]
        return y

    monkeypatch.setattr(fq, "copy", types.SimpleNamespace(deepcopy=deepcopy))
    real_forward = fq.ScaledQ.forward

    def forward(self, x):
        if torch.is_grad_enabled():  # the regression: the online network at the sampled s
            assert self is nets[0]
            torch.testing.assert_close(x, obs, rtol=0, atol=0)
            calls["fit"] += 1
        return real_forward(self, x)

    monkeypatch.setattr(fq.ScaledQ, "forward", forward)
    real_target = targets.target

    def target(rule_, rewards, terminated, q_next, gamma_, **kw):
        online, target_net = nets
        for p, q in zip(target_net.parameters(), online.parameters(), strict=True):
            torch.testing.assert_close(p, q, rtol=0, atol=0)  # copied before the round
        assert rule_ == rule and gamma_ == gamma
        assert kw["scale"] == c["kappa"] and kw["v_max"] == pytest.approx(v_max)
        np.testing.assert_array_equal(rewards.numpy(), data.r.astype(np.float32))
        assert not terminated.any()
        with torch.no_grad():
            torch.testing.assert_close(q_next, target_net(nxt), rtol=0, atol=0)
            power["s"] = power.get("s", False) or _differs(target_net(obs), q_next)
        if rule == "doie":
            torch.testing.assert_close(kw["knownness_next"], nov.knownness_all(nxt))
            power["k"] = power.get("k", False) or _differs(nov.knownness_all(obs),
                                                           kw["knownness_next"])  # fmt: skip
        if rule in ("bbe", "vmi"):
            acts = torch.as_tensor(data.a)
            torch.testing.assert_close(kw["bonus"], nov.bonus(obs, acts))
            power["b"] = power.get("b", False) or _differs(nov.bonus(nxt, acts), kw["bonus"])
        calls["target"] += 1
        return real_target(rule_, rewards, terminated, q_next, gamma_, **kw)

    monkeypatch.setattr(targets, "target", target)
    rec = fq.run(c)
    assert calls == {"target": c["iterations"], "fit": c["iterations"] * c["steps"]}
    assert all(power.values()) and power
    with torch.no_grad():
        np.testing.assert_allclose(rec["q_network"], nets[0](eye).double().numpy(), rtol=1e-6)
