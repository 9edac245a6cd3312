"""The Gymnasium environments (mjlander.envs): Gymnasium's own checker, seeds, the autopilot
flown through the environment against `mjlander land`, the vector environment's rows against
single environments (also across its autoresets), the action mappings' physics, the outcomes."""

import math
import warnings

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")

import mjlander.envs  # noqa: E402,F401
from mjlander.config import load_scenario  # noqa: E402
from mjlander.envs import MjlanderEnv, MjlanderVectorEnv  # noqa: E402
from mjlander.envs.spaces import FAILURE_REWARD, HOVER_OBS, LANDING_OBS  # noqa: E402
from mjlander.tasks.landing import run_landing  # noqa: E402


@pytest.mark.parametrize("env_id", ["mjlander/ShipLanding-v0", "mjlander/Hover-v0"])
@pytest.mark.parametrize("action", ["thrust_attitude", "residual", "motors"])
def test_gymnasium_check_env_passes(env_id, action):
    from gymnasium.utils.env_checker import check_env

    env = gymnasium.make(env_id, action=action)
    with warnings.catch_warnings():
        # the only warnings: the observation Box is unbounded (positions and speeds are)
        warnings.simplefilter("error")
        warnings.filterwarnings("ignore", message=".*infinity.*")
        check_env(env.unwrapped)
    n_obs = LANDING_OBS if "Ship" in env_id else HOVER_OBS
    assert env.observation_space.shape == (n_obs,)
    assert env.action_space.shape == ((5,) if action == "motors" else (4,))
    env.close()


def _episode(env, seed, actions):
    obs, _ = env.reset(seed=seed)
    out = [obs]
    for a in actions:
        obs, r, te, tr, info = env.step(a)
        out.append(np.append(obs, r))
        if te or tr:
            break
    return out


def test_same_seed_same_episode_and_seeds_differ():
    rng = np.random.default_rng(5)
    actions = rng.uniform(-0.05, 0.05, (150, 4)) + [-0.02, 0, 0, 0]
    env = MjlanderEnv("ship_landing")
    a, b, c = _episode(env, 7, actions), _episode(env, 7, actions), _episode(env, 8, actions)
    assert len(a) == len(b) and all(np.array_equal(x, y) for x, y in zip(a, b))
    assert not np.array_equal(a[50], c[50])   # another seed: other noise, other wind
    env.close()


@pytest.mark.slow
def test_the_autopilot_through_the_environment_lands_seed_3_as_mjlander_land():
    env = gymnasium.make("mjlander/ShipLanding-v0", scenario="ship_landing")
    env.reset(seed=3)
    p0 = env.unwrapped._episodes._progress[0]   # minus the distance to the goal, m
    ret, steps = 0.0, 0
    while True:
        obs, r, te, tr, info = env.step(env.unwrapped.autopilot_action())
        ret, steps = ret + r, steps + 1
        if te or tr:
            break
    res, task = run_landing(load_scenario("ship_landing"), [3], lean=True)
    ref = task.report(0, res.status[0], res.reason[0])
    got = info["touchdown"]
    assert te and not tr and info["status"] == "landed" and got["success"]
    assert steps == res.end_step[0] + 1
    # the action's scales are powers of two: the demand converts exactly, the landing is the
    # same bit for bit
    assert got == ref
    # the return: the distance closed, less 0.1 per simulated second, plus 100 for the landing
    closed = env.unwrapped._episodes._progress[0] - p0
    assert closed > 100.0
    assert ret == pytest.approx(closed - 0.1 * steps * 0.01 + 100.0, abs=1e-6)
    env.close()


def test_a_zero_residual_held_five_periods_lands_seed_3_as_mjlander_land():
    # the residual corrects the cascade's demand of every control period: zeros fly the
    # autopilot bit for bit, also with the action held over five periods
    env = MjlanderEnv("ship_landing", action="residual", action_repeat=5)
    env.reset(seed=3)
    steps = 0
    while True:
        obs, r, te, tr, info = env.step(np.zeros(4))
        steps += 1
        if te or tr:
            break
    res, task = run_landing(load_scenario("ship_landing"), [3], lean=True)
    assert info["touchdown"] == task.report(0, res.status[0], res.reason[0])
    assert info["status"] == "landed" and steps == -(-(res.end_step[0] + 1) // 5)
    env.close()


def _assert_single_episodes(rows, fed, base, n):
    """Every finished episode of a hover vector environment's rows (rows[i][e]: its first
    observation, then observation and reward per step; fed[i][e]: the actions) equals a single
    environment's of its seed, base + i + e n, bit for bit."""
    single = MjlanderEnv("hover")
    for i in range(n):
        for e, episode in enumerate(rows[i][:-1]):     # the finished episodes
            want = _episode(single, base + i + e * n, fed[i][e])
            assert len(want) == len(episode)
            for x, y in zip(want, episode):
                assert np.array_equal(x, y), (i, e)
    single.close()


def _actions_for(n, steps, seed):
    return np.random.default_rng(seed).uniform(-1.0, 1.0, (steps, n, 4))


def test_vector_rows_equal_single_environments_also_after_autoreset():
    """Hover with random actions tumbles within seconds: the rows reset at different steps
    (several cohorts), each episode equal to a single environment of its seed."""
    n, steps, base = 4, 400, 20
    vec = MjlanderVectorEnv(n, scenario="hover")
    acts = _actions_for(n, steps, 1)
    obs, _ = vec.reset(seed=base)
    rows = [[[obs[i]]] for i in range(n)]   # per row, per episode: obs then (obs, reward)
    fed = [[[]] for _ in range(n)]
    pending = np.zeros(n, bool)
    for k in range(steps):
        obs, rew, te, tr, info = vec.step(acts[k])
        for i in range(n):
            if pending[i]:   # next-step autoreset: the action was ignored, a new episode
                assert rew[i] == 0.0 and not te[i] and not tr[i]
                rows[i].append([obs[i]])
                fed[i].append([])
                pending[i] = False
                continue
            fed[i][-1].append(acts[k, i])
            rows[i][-1].append(np.append(obs[i], rew[i]))
            if te[i] or tr[i]:
                assert info["_status"][i]
                pending[i] = True
    assert sum(len(r) for r in rows) >= n + 3          # at least three autoresets happened
    _assert_single_episodes(rows, fed, base, n)
    vec.close()


def test_same_step_autoreset_is_what_stable_baselines3_takes():
    """autoreset_mode same_step: a finished row starts its next episode in the step that ended
    it; through sb3_step (mjlander.envs.sb3, Stable-Baselines3's VecEnv contract, checked here
    without the library) the row's info holds the finished episode's last observation, and
    every episode equals a single environment of its seed, bit for bit (float32 as SB3 keeps)."""
    from mjlander.envs.sb3 import sb3_step

    n, steps, base = 4, 400, 20
    vec = MjlanderVectorEnv(n, scenario="hover", autoreset_mode="same_step")
    acts = _actions_for(n, steps, 1)
    obs, _ = vec.reset(seed=base)
    rows = [[[obs[i]]] for i in range(n)]
    fed = [[[]] for _ in range(n)]
    ends = 0
    for k in range(steps):
        o, rew, te, tr, info = vec.step(acts[k])
        obs32, rew32, dones, infos = sb3_step(o, rew, te, tr, info, n)
        assert obs32.dtype == np.float32 and len(infos) == n
        for i in range(n):
            fed[i][-1].append(acts[k, i])
            if dones[i]:
                ends += 1
                last = infos[i]["terminal_observation"]
                assert infos[i]["TimeLimit.truncated"] is False   # random actions: a tumble
                assert infos[i]["episode_report"]["seed"] == base + i + (len(rows[i]) - 1) * n
                rows[i][-1].append(np.append(info["final_obs"][i], rew[i]))
                assert np.array_equal(last, info["final_obs"][i].astype(np.float32))
                rows[i].append([o[i]])                 # the next episode's first observation
                fed[i].append([])
            else:
                assert not infos[i]
                rows[i][-1].append(np.append(o[i], rew[i]))
    assert ends >= 3
    _assert_single_episodes(rows, fed, base, n)
    vec.close()
    with pytest.raises(ValueError, match="autoreset_mode"):
        MjlanderVectorEnv(1, scenario="hover", autoreset_mode="disabled")


def test_vector_landing_rows_equal_single_landings():
    n, steps = 3, 120
    vec = gymnasium.make_vec("mjlander/ShipLanding-v0", num_envs=n,
                             vectorization_mode="vector_entry_point")
    obs, _ = vec.reset(seed=40)
    got = [obs]
    for _ in range(steps):
        obs, rew, te, tr, _ = vec.step(vec.unwrapped.autopilot_action())
        got.append(np.column_stack([obs, rew]))
    single = MjlanderEnv("ship_landing")
    for i in range(n):
        obs, _ = single.reset(seed=40 + i)
        assert np.array_equal(obs, got[0][i])
        for k in range(steps):
            obs, r, *_ = single.step(single.autopilot_action())
            assert np.array_equal(np.append(obs, r), got[k + 1][i]), (i, k)
    vec.close()


def test_motors_at_the_hover_speed_hold_the_weight():
    """action: motors: omega = (a + 1) / 2 omega_max per rotor, thrust K omega (Table 1): at
    m g / 4 K each the vehicle hovers (the reference is the start point)."""
    sc = load_scenario("hover")
    v = sc.vehicle
    w = v.mass * 9.81 / (4 * v.thrust_constant)
    a = np.array([2 * w / v.omega_max - 1] * 4 + [0.0])
    env = MjlanderEnv("hover", action="motors",
                      set={"wind.min": 0.0, "wind.max": 0.0, "wind.model": "paper"})
    env.reset(seed=0)
    z0 = env._episodes.view.pos[0, 2]   # MuJoCo's true position (the observation is filtered)
    for _ in range(100):
        obs, *_ = env.step(a)
    # 1 s at the weight: within the gravity mismatch (model g vs 9.81)
    assert abs(env._episodes.view.pos[0, 2] - z0) < 0.01 and np.abs(obs[6:8]).max() < 0.01
    # all rotors at full speed: 4 omega_max K = 2000 N on 981 N: climbs at 10.2 m/s^2
    env.reset(seed=0)
    for _ in range(50):
        obs, *_ = env.step(np.array([1.0] * 4 + [0.0]))
    climb = 0.5 * (4 * v.omega_max * v.thrust_constant / v.mass - 9.81) * 0.5 ** 2
    assert env._episodes.view.pos[0, 2] - z0 == pytest.approx(climb, rel=0.005)
    env.close()


def test_outcomes_terminated_and_truncated():
    env = MjlanderEnv("hover", set={"simulation.duration": 0.5})
    env.reset(seed=0)
    for k in range(60):
        obs, r, te, tr, info = env.step(env.autopilot_action())
        if te or tr:
            break
    assert tr and not te and info["status"] == "completed" and k == 49
    env = MjlanderEnv("hover", action="motors")
    env.reset(seed=0)
    for _ in range(1000):   # motors 0 and 2 at full speed, 1 and 3 near hover: it flips
        obs, r, te, tr, info = env.step(np.array([1.0, -0.02, 1.0, -0.02, 0.0]))
        if te or tr:
            break
    assert te and not tr and info["status"] == "tumbled" and r < FAILURE_REWARD + 1
    env = MjlanderEnv("hover")
    env.reset(seed=0)
    # the thrust_attitude action's scales: powers of two at or above Table 2's limits (2000 N,
    # 45 deg); the attitude loops clip to the limits
    sp = env._episodes.space
    over = sp.override(np.array([[1.0, 1.0, -0.5, 0.5]]))
    assert over.attitude[0].tolist() == [2048.0, 1.0, -0.5, 2.0]
    assert sp.limits.uz_max == 2000.0 and sp.limits.max_tilt == pytest.approx(math.pi / 4)
    demand = np.array([[981.123456789, 0.123456789, -0.7, -3.1]])
    assert np.array_equal(sp.override(sp.normalise_demand(demand)).attitude, demand)


@pytest.mark.parametrize("env_id", ["mjlander/ShipLanding-v0", "mjlander/Hover-v0"])
def test_rgb_array_frames_only_read_the_state(env_id):
    from gymnasium.utils.env_checker import check_env

    env = gymnasium.make(env_id, render_mode="rgb_array", width=320, height=184)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        warnings.filterwarnings("ignore", message=".*infinity.*")
        check_env(env.unwrapped)
    assert env.metadata["render_fps"] == 100   # one frame per 10 ms control period
    plain = MjlanderEnv(env.unwrapped.scenario)
    u = env.unwrapped
    obs_r, _ = env.reset(seed=4)
    obs_p, _ = plain.reset(seed=4)
    frames = []
    for k in range(60):
        a = u.autopilot_action()
        assert np.array_equal(a, plain.autopilot_action())
        obs_r = env.step(a)[0]
        obs_p = plain.step(a)[0]
        assert np.array_equal(obs_r, obs_p)        # rendering changes nothing
        if k % 20 == 0:
            frames.append(env.render())
    f = frames[-1]
    assert f.shape == (184, 320, 3) and f.dtype == np.uint8 and f.std() > 10
    assert not np.array_equal(frames[0], frames[-1])   # the clock in the overlay at least
    env.close()
    plain.close()
    with pytest.raises(ValueError, match="render_mode"):
        MjlanderEnv("hover", render_mode="human")
    silent = MjlanderEnv("hover")
    silent.reset(seed=0)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        assert silent.render() is None
    silent.close()


def test_train_without_the_training_extra_is_one_line(tmp_path, capsys):
    # the test install has no Stable-Baselines3: the command says how to get it, exit code 2
    pytest.importorskip("gymnasium")
    try:
        import stable_baselines3  # noqa: F401
        pytest.skip("the training extra is installed here")
    except ImportError:
        pass
    from mjlander.app.cli import main

    assert main(["train", "hover", "--timesteps", "100", "--out", str(tmp_path / "t")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "pip install 'mjlander[train]'" in err[0], err
    assert not (tmp_path / "t").exists()            # checked before any work or folder


def test_attitude_offset_centres_the_action_on_the_hover_and_hover_pays_its_error():
    # zeros: the weight, level, the reference's heading; the reward on a path: the distance
    # closed, less 0.1 per second, plus 1 per second times exp(-error / 1 m)
    env = MjlanderEnv("hover", action="attitude_offset")
    env.reset(seed=4)
    ep = env._episodes
    over = ep.space.override(np.zeros((1, 4)), ep.view)
    np.testing.assert_allclose(over.attitude[0], [100.0 * 9.81, 0.0, 0.0, 0.0], atol=1e-9)
    over = ep.space.override(np.array([[1.0, -1.0, 0.5, 1.0]]), ep.view)
    np.testing.assert_allclose(over.attitude[0], [2.0 * 981.0, -math.pi / 4, math.pi / 8, 0.5],
                               atol=1e-9)   # twice the weight, Table 2's 45 deg tilt limit
    for _ in range(100):
        before = ep._progress[0]
        obs, r, te, tr, _ = env.step(np.zeros(4))
        after = ep._progress[0]
        assert r == pytest.approx(after - before - 0.1 * 0.01 + 0.01 * math.exp(after),
                                  abs=1e-12)
        assert not (te or tr)
    env.close()


@pytest.mark.parametrize("vector", [False, True])
def test_action_repeat_holds_the_action_and_sums_the_rewards(vector):
    # 23 control periods: four steps of 5 and a last of 3, truncated where the periods' own
    # episode is; every step's observation is its last period's, its reward their sum
    sets = {"simulation.duration": 0.23}
    one = MjlanderEnv("hover_wind", action="attitude_offset", set=sets)
    if vector:
        rep = MjlanderVectorEnv(2, "hover_wind", action="attitude_offset", set=sets,
                                action_repeat=5)
        obs_r, _ = rep.reset(seed=[7, 7])
    else:
        rep = MjlanderEnv("hover_wind", action="attitude_offset", set=sets, action_repeat=5)
        obs_r, _ = rep.reset(seed=7)
    obs1, _ = one.reset(seed=7)
    np.testing.assert_array_equal(np.atleast_2d(obs_r)[0], obs1)
    rng = np.random.default_rng(0)
    steps = 0
    while True:
        a = rng.uniform(-0.3, 0.3, 4)
        total, k = 0.0, 0
        while k < 5:
            obs1, r1, te1, tr1, _ = one.step(a)
            total, k = total + r1, k + 1
            if te1 or tr1:
                break
        if vector:
            o, r, te, tr, _ = rep.step(np.stack([a, a]))
            o, r, te, tr = o[0], r[0], te[0], tr[0]
        else:
            o, r, te, tr, _ = rep.step(a)
        steps += 1
        np.testing.assert_array_equal(o, obs1)
        assert r == pytest.approx(total, abs=1e-12)
        assert (te, tr) == (te1, tr1)
        if te or tr:
            break
    assert steps == 5 and k == 3 and tr
    one.close()
    rep.close()


def test_action_repeat_must_be_a_positive_integer():
    with pytest.raises(ValueError, match="action_repeat"):
        MjlanderEnv("hover", action_repeat=0)


def test_aligned_resets_start_every_episode_together_again():
    # sub-environment 1 falls (half the weight) and ends 5 cm off, restarting alone; when the
    # others reach the 0.5 s duration, its episode is cut (a time limit: truncated, its last
    # observation kept) and all three start again in one batch
    sets = {"simulation.duration": 0.5, "divergence.max_error": 0.05}
    a = np.zeros((3, 4))
    a[1, 0] = -1.0
    for aligned in (False, True):
        venv = MjlanderVectorEnv(3, "hover", action="attitude_offset", set=sets,
                                 autoreset_mode="same_step", aligned_resets=aligned)
        venv.reset(seed=0)
        ends = []
        for k in range(1, 51):
            obs, _, te, tr, info = venv.step(a)
            for i in np.flatnonzero(te | tr):
                ends.append((k, i, bool(te[i]), info["final_info"]["status"][i]))
        if aligned:
            assert len(venv._cohorts) == 1
            cut = [e for e in ends if e[0] == 50 and e[1] == 1]
            assert cut == [(50, 1, False, "interrupted")]
            assert info["_final_obs"][1]
        else:
            assert len(venv._cohorts) == 2
        assert ends[0][1:] == (1, True, "diverged")             # the fall, some steps in
        assert {(k, i) for k, i, _, s in ends if s == "completed"} == {(50, 0), (50, 2)}
        venv.close()
    with pytest.raises(ValueError, match="same_step"):
        MjlanderVectorEnv(2, "hover", aligned_resets=True)


def test_the_landing_evaluation_scores_a_zero_residual_as_the_autopilot():
    # mjlander train's landing evaluation (no Stable-Baselines3 needed): a policy of zeros
    # on the residual is the autopilot, run for run; seed 3 lands as `mjlander land` does
    from mjlander.studies.train import evaluate_landing

    class Zeros:
        def predict(self, obs, deterministic=True):
            assert obs.dtype == np.float32 and obs.shape == (1, LANDING_OBS)
            return np.zeros((len(obs), 4), np.float32), None

    out = evaluate_landing(load_scenario("ship_landing"), Zeros(), None, 10.0, 1e-8,
                           "residual", [3], action_repeat=5)
    assert out["policy"] == out["autopilot"]
    res, task = run_landing(load_scenario("ship_landing"), [3], lean=True)
    ref = task.report(0, res.status[0], res.reason[0])
    pol = out["policy"]
    assert pol["landed"] == 1 and pol["failures"] == {}
    assert pol["median_position_error"] == ref["position_error"]
    assert pol["median_sink_rate"] == ref["sink_rate_deck_normal"]


def test_the_hover_evaluation_scores_the_policy_beside_the_cascade():
    # mjlander train's path evaluation (no Stable-Baselines3 needed), over 10-40 s of the
    # windy hover: the cascade holds the point within 0.15 m (0.08 m here, still settling
    # from the wind's onset; Table 4's 0.02-0.03 m over 30-120 s); a level hover drifts off
    from mjlander.studies.train import evaluate

    class Level:
        def predict(self, obs, deterministic=True):
            return np.zeros((len(obs), 4), np.float32), None

    sc = load_scenario("hover_wind")
    import dataclasses
    sc = dataclasses.replace(sc, simulation=dataclasses.replace(sc.simulation, duration=40.0))
    out = evaluate(sc, Level(), None, 10.0, 1e-8, "attitude_offset", [0, 1], action_repeat=5)
    assert out["completed"] == 2 and out["cascade"]["completed"] == 2
    assert out["cascade"]["mean_error_median"] < 0.15
    assert out["mean_error_median"] > 10 * out["cascade"]["mean_error_median"]


def test_a_landing_report_reaches_stable_baselines3_nested():
    # the touchdown report is a dict in the info dict (gymnasium nests it, with its own masks):
    # sb3_step hands each finished sub-environment its own, whole
    from mjlander.envs.sb3 import sb3_step

    n = 3
    vec = MjlanderVectorEnv(n, scenario="ship_landing", autoreset_mode="same_step")
    vec.reset(seed=0)
    acts = _actions_for(n, 400, 2)
    for k in range(400):
        o, rew, te, tr, info = vec.step(acts[k])
        _, _, dones, infos = sb3_step(o, rew, te, tr, info, n)
        if dones.any():
            i = int(np.flatnonzero(dones)[0])
            rep = infos[i]["episode_report"]
            assert rep["status"] == info["final_info"]["status"][i] != "landed"
            assert isinstance(rep["touchdown"], dict) and not rep["touchdown"]["success"]
            assert rep["touchdown"]["status"] == rep["status"]
            break
    else:
        raise AssertionError("no random landing ended in 4 s")
    vec.close()


@pytest.mark.parametrize("bad", [["--action-repeat", "0"], ["--gamma", "1.5"],
                                 ["--minutes", "0"], ["--log-std-init", "3"],
                                 ["--train-set", "divergence.max_error=-1"]])
def test_train_options_are_checked_before_any_work(tmp_path, capsys, bad):
    from mjlander.app.cli import main

    assert main(["train", "hover", "--out", str(tmp_path / "t"), *bad]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and (bad[0] in err[0] or "max_error" in err[0]), err
    assert not (tmp_path / "t").exists()
