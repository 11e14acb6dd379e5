"""SAC math against hand-computed values, and the replay buffer's termination handling."""

import math

import numpy as np
import pytest
import torch

from sacnav.agents.networks import EnsembleCritic, SquashedGaussianActor, squashed_log_prob
from sacnav.agents.replay import Batch, ReplayBuffer
from sacnav.agents.sac import SAC, SACConfig
from sacnav.config import ConfigError


def small_agent(**kwargs):
    torch.manual_seed(0)
    cfg = SACConfig(hidden=[16, 16], batch_size=4, buffer_size=100, **kwargs)
    return SAC(3, 2, np.array([-5.0, -5.0]), np.array([5.0, 5.0]), cfg)


def test_squashed_log_prob_matches_change_of_variables():
    u = torch.tensor([[0.3, -1.2], [2.0, 0.0]])
    mean = torch.tensor([[0.1, -1.0], [1.5, 0.2]])
    log_std = torch.tensor([[-0.5, 0.2], [0.0, -1.0]])
    expected = []
    for i in range(2):
        total = 0.0
        for j in range(2):
            s = math.exp(log_std[i, j])
            gauss = -0.5 * ((u[i, j] - mean[i, j]) / s) ** 2 - math.log(s) - 0.5 * math.log(2 * math.pi)
            total += gauss - math.log(1 - math.tanh(u[i, j]) ** 2)
        expected.append(total)
    np.testing.assert_allclose(squashed_log_prob(u, mean, log_std).numpy(), expected, rtol=1e-5)


def test_squashed_log_prob_is_finite_where_tanh_saturates():
    u = torch.tensor([[30.0, -30.0]])
    lp = squashed_log_prob(u, torch.zeros(1, 2), torch.zeros(1, 2))
    assert torch.isfinite(lp).all()
    # log(1 - tanh(u)^2) ~ log 4 - 2|u| for large |u|.
    expected = 2 * (-0.5 * 30.0**2 - 0.5 * math.log(2 * math.pi)) - 2 * (math.log(4) - 60.0)
    assert lp.item() == pytest.approx(expected, rel=1e-6)


def test_actor_samples_in_bounds_with_bounded_log_std():
    actor = SquashedGaussianActor(3, 2, [16])
    obs = torch.randn(256, 3) * 100
    a, lp = actor(obs)
    assert a.shape == (256, 2) and lp.shape == (256,)
    assert (a.abs() <= 1).all() and torch.isfinite(lp).all()
    _, log_std = actor.distribution(obs)
    assert (log_std >= -5).all() and (log_std <= 2).all()
    assert torch.equal(actor.deterministic(obs), torch.tanh(actor.distribution(obs)[0]))


def test_ensemble_critic_equals_two_separate_mlps():
    critic = EnsembleCritic(3, 2, [8, 4], ensemble=2)
    obs, act = torch.randn(5, 3), torch.randn(5, 2)
    out = critic(obs, act)
    assert out.shape == (2, 5)
    for e in range(2):
        x = torch.cat([obs, act], -1)
        for i, layer in enumerate(critic.layers):
            x = x @ layer.weight[e] + layer.bias[e]
            if i < len(critic.layers) - 1:
                x = torch.relu(x)
        torch.testing.assert_close(out[e], x.squeeze(-1))
    # detach: same values, no gradient into the weights
    out = critic(obs, act.requires_grad_(), detach=True).sum()
    out.backward()
    assert all(p.grad is None for p in critic.parameters()) and act.grad is not None


def _batch(terminated, truncated):
    return Batch(torch.zeros(2, 3), torch.zeros(2, 2), torch.tensor([1.0, 1.0]), torch.ones(2, 3),
                 torch.tensor(terminated), torch.tensor(truncated))


def test_target_bootstraps_on_truncation_but_not_on_termination():
    agent = small_agent(gamma=0.9)
    torch.manual_seed(1)
    truncated = agent.critic_target_values(_batch([0.0, 0.0], [1.0, 1.0]))
    torch.manual_seed(1)
    # Recompute the soft value by hand with the same noise.
    next_obs = torch.ones(2, 3)
    a, lp = agent.actor(next_obs)
    q = agent.critic_target(next_obs, a).min(0).values
    expected = 1.0 + 0.9 * (q - agent.alpha * lp)
    torch.testing.assert_close(truncated, expected.detach())
    terminated = agent.critic_target_values(_batch([1.0, 0.0], [0.0, 0.0]))
    assert terminated[0].item() == pytest.approx(1.0)  # reward only
    assert terminated[1].item() != pytest.approx(1.0)


def test_reward_scale_multiplies_the_reward_in_the_target():
    agent = small_agent(gamma=0.9, reward_scale=0.01)
    torch.manual_seed(2)
    y = agent.critic_target_values(_batch([1.0, 1.0], [0.0, 0.0]))
    torch.testing.assert_close(y, torch.tensor([0.01, 0.01]))


def test_polyak_update():
    agent = small_agent(tau=0.25)
    before = [p.clone() for p in agent.critic_target.parameters()]
    with torch.no_grad():
        for p in agent.critic.parameters():
            p.add_(1.0)
    agent.polyak_update()
    for t, b, o in zip(agent.critic_target.parameters(), before, agent.critic.parameters(), strict=True):
        torch.testing.assert_close(t, 0.75 * b + 0.25 * o)


def _filled_buffer(n=50):
    buf = ReplayBuffer(n, 3, 2, seed=0)
    for _ in range(n):
        buf.add(np.random.randn(3), np.random.uniform(-1, 1, 2), 1.0, np.random.randn(3), False, False)
    return buf


def test_actor_average_follows_the_actor_at_its_rate_and_is_what_deterministic_acting_uses():
    agent = small_agent(actor_average=0.25)
    average_before = [p.clone() for p in agent.actor_average.parameters()]
    torch.testing.assert_close(average_before, [p.detach() for p in agent.actor.parameters()])
    agent.update(_filled_buffer().sample(4))
    online = [p.detach() for p in agent.actor.parameters()]
    assert any(not torch.equal(a, o) for a, o in zip(average_before, online, strict=True))
    for avg, before, o in zip(agent.actor_average.parameters(), average_before, online, strict=True):
        torch.testing.assert_close(avg, 0.75 * before + 0.25 * o)
    assert not any(p.requires_grad for p in agent.actor_average.parameters())
    obs = np.array([0.3, -0.2, 1.0], np.float32)
    o = torch.as_tensor(obs).unsqueeze(0)
    a, env_a = agent.act(obs, deterministic=True)
    np.testing.assert_allclose(a, agent.actor_average.deterministic(o).squeeze(0).numpy(), rtol=1e-6)
    assert not np.array_equal(a, agent.actor.deterministic(o).detach().squeeze(0).numpy())
    np.testing.assert_allclose(env_a, 5.0 * a)


def test_actor_average_changes_no_learning_step():
    """The online networks of an agent with the average are the same, bit for bit, as without."""
    plain, averaged = small_agent(), small_agent(actor_average=0.01)
    buf = _filled_buffer()
    for _ in range(5):
        torch.manual_seed(7)
        batch = buf.sample(4)
        torch.manual_seed(8)
        plain.update(batch)
        torch.manual_seed(8)
        averaged.update(batch)
    for key, value in plain.state_dict().items():
        assert torch.equal(value, averaged.state_dict()[key]), key
    assert set(averaged.state_dict()) - set(plain.state_dict()) == {
        "actor_average." + k for k in plain.actor.state_dict()}


def test_temperature_loss_and_gradient():
    agent = small_agent(init_alpha=0.5)
    assert agent.target_entropy == -2.0
    buf = ReplayBuffer(10, 3, 2)
    for _ in range(10):
        buf.add(np.random.randn(3), np.random.uniform(-1, 1, 2), 0.0, np.random.randn(3), False, False)
    log_alpha = agent.log_alpha.item()
    torch.manual_seed(3)
    batch = buf.sample(4)
    torch.manual_seed(3)
    metrics = agent.update(batch)
    # alpha loss = -log_alpha * (log pi + H_target): entropy above target pushes alpha down.
    entropy = metrics["entropy"].item()
    assert metrics["alpha_loss"].item() == pytest.approx(-log_alpha * (-entropy - 2.0), rel=1e-5)
    moved_down = agent.log_alpha.item() < log_alpha
    assert moved_down == (entropy > agent.target_entropy)


def test_update_changes_networks_and_returns_tensors():
    agent = small_agent()
    buf = ReplayBuffer(50, 3, 2, seed=0)
    for _ in range(50):
        buf.add(np.random.randn(3), np.random.uniform(-1, 1, 2), 1.0, np.random.randn(3), False, False)
    actor_before = [p.clone() for p in agent.actor.parameters()]
    metrics = agent.update(buf.sample(4))
    assert all(isinstance(v, torch.Tensor) for v in metrics.values())
    assert any(not torch.equal(a, b) for a, b in zip(actor_before, agent.actor.parameters(), strict=True))


def test_replay_buffer_ring_and_flags():
    buf = ReplayBuffer(3, 2, 1, seed=0)
    for i in range(5):
        buf.add([i, i], [i / 10], float(i), [i + 1, i + 1], terminated=(i == 3), truncated=(i == 4))
    assert len(buf) == 3 and buf.position == 2
    rows = {float(r): (t, u) for r, t, u in zip(buf.data[:, 5], buf.data[:, 6], buf.data[:, 7], strict=True)}
    assert set(rows) == {2.0, 3.0, 4.0}
    assert rows[3.0] == (1.0, 0.0) and rows[4.0] == (0.0, 1.0)
    batch = buf.sample(64)
    assert batch.obs.shape == (64, 2) and batch.action.shape == (64, 1)
    torch.testing.assert_close(batch.next_obs, batch.obs + 1)
    torch.testing.assert_close(batch.terminated, (batch.reward == 3.0).float())
    torch.testing.assert_close(batch.truncated, (batch.reward == 4.0).float())
    other = ReplayBuffer(3, 2, 1)
    other.load_state_dict(buf.state_dict())
    torch.testing.assert_close(other.sample(8).obs, buf.sample(8).obs)
    with pytest.raises(ValueError, match="does not match"):
        ReplayBuffer(4, 2, 1).load_state_dict(buf.state_dict())


@pytest.mark.parametrize("bad, match", [
    ({"batch_size": 200, "buffer_size": 100}, "larger than agent.buffer_size"),
    ({"gamma": 1.5}, "agent.gamma"),
    ({"actor_lr": 0.0}, "agent.actor_lr"),
    ({"buffer_size": -1}, "agent.buffer_size"),
    ({"actor_average": -0.1}, r"agent.actor_average must be in \[0, 1\]"),
    ({"actor_average": 1.5}, "agent.actor_average"),
])
def test_bad_agent_config(bad, match):
    with pytest.raises(ConfigError, match=match):
        SACConfig(**bad).validate()
