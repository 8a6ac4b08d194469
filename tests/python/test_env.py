"""twistbench.Env, the step API: Gymnasium's reset/step over any scenario, whose finished episode
is, byte for byte, the run that is fed the same commands (a Python law that replays them)."""
import json
import math

import pytest

import twistbench
from conftest import SCENARIOS


def pursue(obs):
    """A law of the caller's: steer the odometry pose at the reference's (v, w) and position."""
    x, y, theta = obs["odometry"]
    xr, yr, _, vr, wr = obs["reference"]
    bearing = math.atan2(yr - y, xr - x) - theta
    bearing = math.atan2(math.sin(bearing), math.cos(bearing))
    return (vr + 0.5 * math.hypot(xr - x, yr - y) * math.cos(bearing), wr + 1.5 * bearing)


def episode(env, policy, seed=None):
    """Runs one episode; the actions sent, the last step's flags, the result."""
    obs, info = env.reset(seed=seed)
    assert set(obs) >= {"t_s", "odometry", "encoder_ticks", "wheel_speeds_radps", "gyro_radps",
                        "gyro_angle_rad", "reference", "feedback"}
    assert info["status"] == "ok" and obs["t_s"] == 0.0
    actions, done = [], False
    while not done:
        action = policy(obs)
        actions.append(action)
        obs, reward, terminated, truncated, info = env.step(action)
        assert reward == 0.0
        done = terminated or truncated
    return actions, terminated, truncated, env.result()


REPLAY = '''
import json


class Replay:
    output = "command"

    def __init__(self, commands):
        with open(commands) as f:
            self.commands = json.load(f)

    def update(self, x):
        return self.commands[round(x.t / x.period)]
'''


def replayed(tmp_path, scenario, overrides, commands):
    """`scenario` run with a Python law that sends `commands`, one a period."""
    (tmp_path / "replay.py").write_text(REPLAY)
    (tmp_path / "commands.json").write_text(json.dumps(commands))  # repr: every bit kept
    law = {"controller.type": "python", "controller.python.module": str(tmp_path / "replay.py"),
           "controller.python.class": "Replay",
           "controller.python.params.commands": str(tmp_path / "commands.json")}
    return twistbench.run(scenario, {**overrides, **law})


@pytest.mark.parametrize("scenario,overrides", [
    ("paper_path.yaml", {"duration_s": 20}),
    # Bullet behind the firmware, pushed: the disturbances act in an episode as in a run
    ("disturbances/push.yaml", {"duration_s": 32}),
])
def test_an_episode_is_the_run_fed_the_same_commands(tmp_path, scenario, overrides):
    env = twistbench.Env(SCENARIOS / scenario, overrides)
    actions, terminated, truncated, result = episode(env, pursue)
    assert truncated and not terminated and result.status == "ok"
    assert len(actions) == len(result.log["t_s"])
    run = replayed(tmp_path, SCENARIOS / scenario, overrides, actions)
    assert run.status == "ok", run.reason
    assert run.log_csv == result.log_csv
    same = lambda m: {k: None if math.isnan(v) else v for k, v in m.items()}  # noqa: E731
    assert same(run.metrics) == same(result.metrics)
    # the commands were the actions, before the limits
    assert list(result.log["v_raw_mps"]) == [v for v, _ in actions]


def test_wheel_speeds_as_actions_and_the_seed(tmp_path):
    env = twistbench.Env(SCENARIOS / "paper_path_bullet.yaml", {"duration_s": 5, "metrics.transient_s": 0},
                         action="wheels")
    assert env.action == "wheels" and env.period_s == 0.1
    spin = lambda obs: (3.0, 2.0)  # noqa: E731
    _, _, truncated, a = episode(env, spin, seed=11)
    _, _, _, b = episode(env, spin, seed=11)
    assert truncated and a.log_csv == b.log_csv  # the same seed, the same episode
    assert a.scenario.seed == 11
    w = a.log["w_cmd_radps"]
    assert all(abs(x - w[-1]) < 1e-12 for x in w[-10:]) and w[-1] > 0  # turning left


def test_an_episode_ends_as_the_run_does():
    # lost: the formation left behind for limits.lost_after_s
    env = twistbench.Env(SCENARIOS / "paper_path.yaml",
                         {"duration_s": 30, "limits.lost_after_s": 2})
    _, terminated, truncated, result = episode(env, lambda obs: (0.0, 0.0))
    assert terminated and not truncated
    assert result.status == "lost" and "stayed above" in result.reason
    with pytest.raises(RuntimeError, match="episode is over"):
        env.step((0.0, 0.0))
    with pytest.raises(ValueError, match="two numbers"):
        env.reset()
        env.step((1.0, 2.0, 3.0))
    with pytest.raises(ValueError, match="action must be"):
        twistbench.Env(SCENARIOS / "paper_path.yaml", action="torque")
