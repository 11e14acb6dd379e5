"""Action selection by the critics: config, loading, the choice itself, and sac_astar with it."""

import dataclasses
from pathlib import Path

import numpy as np
import pytest
import torch
from test_recovery import drive_episode as drive
from torch import nn

from sacnav.config import ConfigError
from sacnav.navigation.controllers import make_controller
from sacnav.navigation.selection import CriticSelection, SelectionConfig, load_critic
from sacnav.policy import load_policy
from sacnav.training.checkpoint import CheckpointError, save_checkpoint

ROOT = Path(__file__).resolve().parents[1]
SHIPPED = ROOT / "policies" / "thesis_5hz_two_rooms.npz"


class DistanceCritic(nn.Module):
    """Two 'critics' scoring an action by minus its squared distance to ``target`` (the second one
    unit higher, so the pessimistic minimum is the first)."""

    def __init__(self, obs_dim: int, target):
        super().__init__()
        self.in_features = obs_dim + 2
        self.target = torch.as_tensor(np.asarray(target, np.float32))

    def forward(self, obs, act):
        q = -((act - self.target) ** 2).sum(-1)
        return torch.stack([q, q + 1.0])


def random_critic_checkpoint(path: Path, obs_dim: int, act_dim: int = 2) -> Path:
    from sacnav.agents.sac import SAC, SACConfig

    torch.manual_seed(0)
    agent = SAC(obs_dim, act_dim, -np.ones(act_dim), np.ones(act_dim), SACConfig(hidden=[16, 16]))
    meta = {"obs_dim": obs_dim, "act_dim": act_dim, "hidden": [16, 16]}
    return save_checkpoint({"meta": meta, "agent": {"model": agent.state_dict()}, "config": {}}, path)


@pytest.mark.parametrize("key,value", [("candidates", -1), ("candidates", 2.5), ("candidates", True),
                                       ("seed", -3), ("critic", "actor.npz")])
def test_bad_values_name_the_key(key, value):
    with pytest.raises(ConfigError, match=rf"selection\.{key}"):
        SelectionConfig(**{key: value}).validate()


def test_off_by_default():
    assert not SelectionConfig().enabled and SelectionConfig(candidates=4).enabled


def test_the_choice_is_the_best_scored_of_the_mean_and_the_draws():
    policy = load_policy(SHIPPED)
    obs = np.random.default_rng(1).normal(size=policy.obs_dim).astype(np.float32)
    mean, std = policy.gaussian(obs)
    # The draws, as the selection makes them from a generator with the same seed.
    z = np.random.default_rng(7).standard_normal((8, 2))
    candidates = np.tanh(np.vstack([mean, mean + std * z]))
    target = candidates[5] + 0.01  # nearest to draw 4 (row 5)
    chooser = CriticSelection(SelectionConfig(candidates=8), policy, DistanceCritic(policy.obs_dim, target))
    chooser.reset(np.random.default_rng(7))
    assert np.allclose(chooser.normalised(obs), candidates[5])
    assert chooser.picks == 1
    # In the env's units: the action box's scale (rad/s).
    chooser.reset(np.random.default_rng(7))
    assert np.allclose(chooser(obs), candidates[5] * policy.action_high)
    # Where the critics rank the mean first, the command is the deterministic policy's and no pick counts.
    chooser.critic = DistanceCritic(policy.obs_dim, np.tanh(mean))
    chooser.reset(np.random.default_rng(7))
    assert np.allclose(chooser.normalised(obs), policy.normalised(obs), atol=1e-6) and chooser.picks == 0


def test_load_critic_refuses_files_without_critics(tmp_path):
    with pytest.raises(CheckpointError, match="actor only"):
        load_critic(SHIPPED)
    bare = save_checkpoint({"meta": {"obs_dim": 4, "act_dim": 2, "hidden": [8]}, "agent": {"model": {}},
                            "config": {}}, tmp_path / "bare.pt")
    with pytest.raises(CheckpointError, match="no critics"):
        load_critic(bare)


def test_load_critic_returns_the_checkpoints_twin_critics(tmp_path):
    from sacnav.agents.sac import SAC, SACConfig

    critic = load_critic(random_critic_checkpoint(tmp_path / "w.pt", obs_dim=6))
    torch.manual_seed(0)  # the same networks as the checkpoint's
    agent = SAC(6, 2, -np.ones(2), np.ones(2), SACConfig(hidden=[16, 16]))
    obs, act = torch.randn(5, 6), torch.rand(5, 2) * 2 - 1
    assert torch.allclose(critic(obs, act), agent.critic(obs, act))
    assert critic.ensemble == 2 and not any(p.requires_grad for p in critic.parameters())


def test_a_critic_of_other_sizes_is_refused(tmp_path):
    policy = load_policy(SHIPPED)
    with pytest.raises(CheckpointError, match="inputs"):
        CriticSelection(SelectionConfig(candidates=4), policy, load_critic(random_critic_checkpoint(
            tmp_path / "w.pt", obs_dim=policy.obs_dim + 1)))


def test_the_evaluation_asks_for_the_critics_of_an_actor_only_file():
    from sacnav.navigation.evaluation import EvaluateConfig

    config = EvaluateConfig(controller="sac_astar", checkpoint=str(SHIPPED), selection=SelectionConfig(candidates=4))
    with pytest.raises(ConfigError, match=r"selection\.critic"):
        config.validate()
    dataclasses.replace(config, selection=SelectionConfig(candidates=4, critic="w.pt")).validate()


def test_sac_astar_with_a_selection_sends_the_critics_choice_the_same_each_replay(tmp_path):
    """The shipped actor proposes, a (random) critic of the right sizes chooses: the commands
    differ from the plain policy's, drawn actions win and are counted, a replay of the episode
    sends the same commands, another selection.seed others; candidates 0 is the plain policy."""
    from sacnav.envs import SkidSteerNavEnv

    policy = load_policy(SHIPPED)
    cfg = policy.env_config
    env = SkidSteerNavEnv(config=dataclasses.replace(cfg, action=dataclasses.replace(cfg.action, mode="decoupled")))
    critic = str(random_critic_checkpoint(tmp_path / "w.pt", policy.obs_dim))
    select = SelectionConfig(candidates=8, critic=critic)
    controller = make_controller("sac_astar", cfg, policy, selection=select)
    sent = drive(env, controller, 10)
    assert controller.critic_picks > 0
    plain = drive(env, make_controller("sac_astar", cfg, policy), 10)
    assert not np.allclose(sent, plain)
    assert np.array_equal(drive(env, controller, 10), sent)
    other = drive(env, make_controller("sac_astar", cfg, policy, selection=dataclasses.replace(select, seed=1)), 10)
    assert not np.allclose(other, sent)
    off = make_controller("sac_astar", cfg, policy, selection=SelectionConfig(candidates=0, critic=critic))
    assert np.array_equal(drive(env, off, 10), plain) and off.critic_picks == 0
