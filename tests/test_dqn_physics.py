"""The facts issue 11 builds on, checked: the error equation, the yardstick, the sampled loop."""

import numpy as np
import pytest

import elastolab as el
from elastolab.designs.dqn import ACTIONS, ElasticHandlingEnv
from elastolab.designs.dqn.feedback import (closed_loop_eigenvalues, linear_feedback_corrections,
                                    law_residuals, linear_feedback_design, training_returns,
                                    training_terms)
from elastolab.designs.dqn.smoothing import smooth, smooth_corrections
from elastolab.designs.dqn.tracking_error import error_equation
from elastolab.designs.dqn.validation import FINE_TIMES, Case, ResidualMap

LOAD = el.TESTBED


@pytest.mark.parametrize("profile", ["solid", "fbc", "fbc_damping", "feedback", "jerk-penalised"])
@pytest.mark.parametrize("mass", [0.15, 0.281, 0.45])
def test_error_equation_holds_along_the_exact_motion(profile, mass):
    reference = el.rest_to_rest(0.55, 0.5)
    plant = LOAD.with_mass(mass)
    if profile == "feedback":
        u = linear_feedback_design(reference, LOAD)
    elif profile == "jerk-penalised":
        u = smooth(el.design("fbc", reference, LOAD), 0.0, 0.55, jerk_weight=1e-11)
    else:
        u = el.design(profile, reference, LOAD)
    t = np.linspace(0.003, 0.497, 57)
    lhs, rhs = error_equation(u, reference, plant, t)
    scale = plant.mass * np.abs(reference(t, 2)).max()
    np.testing.assert_allclose(lhs, rhs, atol=1e-9 * scale)


def test_the_perfect_correction_is_a_function_of_time_not_of_the_error():
    """Along FBC's motion (undamped load) e = e' = 0 at every instant, yet the correction varies."""
    reference = el.rest_to_rest(0.55, 0.4)
    undamped = el.ElasticLoad(damping=0.0)
    u = el.design("fbc", reference, undamped)
    t = np.linspace(0.0, 0.4, 41)
    motion = el.simulate(u, undamped, t=t)
    assert np.abs(reference(t) - motion.position).max() < 1e-9
    assert np.abs(reference(t, 1) - motion.velocity).max() < 1e-8
    a = u(t) - reference(t)
    assert np.ptp(a) > 0.02  # 26 mm of correction at zero error: no a(e, e') can do this


def test_the_linear_yardstick_figures_of_the_issue():
    """a = 1.5 e + 0.03 e' on the grid, smoothed (pins 0-2): 94 % at 0.4 s, worse at the dips."""
    def reduction(duration, mass=LOAD.mass):
        reference = el.rest_to_rest(0.55, duration)
        u = linear_feedback_design(reference, LOAD)
        plant = LOAD.with_mass(mass)
        return el.reduction(el.residual_acceleration(u, plant),
                            el.residual_acceleration(reference, plant))

    assert reduction(0.4) == pytest.approx(0.942, abs=0.001)
    assert 0.86 < reduction(0.52) < 0.89 and 0.85 < reduction(0.63) < 0.87
    assert reduction(0.47) == pytest.approx(-1.70, abs=0.01)
    assert reduction(0.74) == pytest.approx(-1.06, abs=0.02)
    assert reduction(0.4, 0.15) < 0 and reduction(0.4, 0.2) < 0


def test_solid_has_spectral_dips():
    values = {T: el.residual_acceleration(el.rest_to_rest(0.55, T), LOAD)
              for T in (0.4, 0.47, 0.6, 0.74)}
    assert values[0.4] == pytest.approx(12.94, abs=0.01)
    for T, expected in ((0.47, 0.365), (0.6, 0.131), (0.74, 0.114)):
        assert values[T] == pytest.approx(expected, abs=0.001)


def test_the_old_agents_law_has_an_alternating_mode_and_fast_laws_do_not():
    slow = closed_loop_eigenvalues(0.72, 0.062)
    alternating = slow[np.abs(slow.imag) < 1e-12].real.min()
    assert alternating == pytest.approx(-0.64, abs=0.01)
    assert np.abs(closed_loop_eigenvalues(8.0, 0.06)).max() < 0.7
    assert np.abs(closed_loop_eigenvalues(12.0, 0.1)).max() > 1.0  # too stiff: unstable


def test_a_stiff_law_dithers_and_the_fit_removes_the_dither():
    """The sigma-delta effect: ke = 8 leaves 0.63 m/s^2 raw but 0.11 after the degree-19 fit."""
    from elastolab.designs.dqn.smoothing import raw_profile, raw_residual

    reference = el.rest_to_rest(0.55, 0.4)
    a = linear_feedback_corrections(reference, LOAD, 8.0, 0.06)
    raw = raw_residual(raw_profile(reference, a, 0.01), reference, LOAD)[0]
    smoothed = el.residual_acceleration(smooth_corrections(reference, a, 0.01)[0], LOAD)
    assert raw > 0.5 and smoothed < 0.2


def test_pinning_derivatives_3_and_4_spoils_even_the_exact_correction():
    """Why the smoothing keeps pins 0-2 and penalises jerk instead (see smoothing's docstring)."""
    for duration, worse_than in ((0.6, 0.131), (0.47, 0.365)):
        reference = el.rest_to_rest(0.55, duration)
        exact = el.design("fbc_damping", reference, LOAD)
        assert el.residual_acceleration(smooth(exact, 0.0, 0.55), LOAD) < 1e-3
        assert el.residual_acceleration(smooth(exact, 0.0, 0.55, pinned=4), LOAD) > worse_than
        assert el.residual_acceleration(smooth(exact, 0.0, 0.55, jerk_weight=1e-12), LOAD) < 0.03


@pytest.mark.parametrize("duration, mass, jerk_weight", [(0.4, 0.281, 0.0), (0.47, 0.281, 1e-12),
                                                         (0.8, 0.15, 1e-12), (0.4, 0.098, 0.0)])
def test_residual_map_matches_the_exact_residual(duration, mass, jerk_weight):
    reference = el.rest_to_rest(0.55, duration)
    a = np.random.default_rng(0).choice([-0.0006, 0.0, 0.0006], (3, round(duration / 0.01)))
    a += linear_feedback_corrections(reference, LOAD)
    fast = ResidualMap(duration, LOAD.with_mass(mass), {"jerk_weight": jerk_weight})(a)
    profiles = smooth_corrections(reference, a, 0.01, jerk_weight=jerk_weight)
    exact = el.residual_acceleration(profiles, [LOAD.with_mass(mass)] * 3)
    np.testing.assert_allclose(fast, exact, rtol=1e-3)


def test_reported_and_validation_motion_times_are_disjoint():
    from elastolab.designs.dqn.validation import VALIDATION_TIMES

    assert not set(VALIDATION_TIMES) & set(FINE_TIMES)
    assert {0.4, 0.47, 0.5, 0.6, 0.7, 0.74, 0.8} <= set(FINE_TIMES)
    assert len(FINE_TIMES) + len(VALIDATION_TIMES) == 41


@pytest.mark.parametrize("actions", [101, 401])
@pytest.mark.parametrize("duration", [0.4, 0.57, 0.8])
def test_the_feed_forward_law_rounds_fbcs_correction_at_mid_step(duration, actions):
    """With no feedback the Markov law is (m/c) y_ref''(t_k + h/2) on the action grid (closed form),
    the paper's 101 actions 0.6 mm apart or 401 over the same +-3 cm."""
    grid = np.linspace(-0.03, 0.03, actions)
    reference = el.rest_to_rest(0.55, duration)
    k_ff = LOAD.mass / LOAD.stiffness
    a = linear_feedback_corrections(reference, LOAD, 0.0, 0.0, feedforward=k_ff, actions=actions)
    middle = 0.01 * (np.arange(a.size) + 0.5)
    exact = k_ff * reference(middle, 2)
    nearest = grid[np.abs(grid[None, :] - exact[:, None]).argmin(axis=1)]
    np.testing.assert_allclose(a, nearest, atol=1e-12)
    assert np.abs(a - exact).max() <= 0.5 * 0.06 / (actions - 1) + 1e-12


@pytest.mark.parametrize("actions", [0, 2, 100, 3.5, "101", True])
def test_an_action_grid_without_a_zero_correction_is_refused_by_name(actions):
    from elastolab.designs.dqn.dynamics import action_grid
    from elastolab.designs.dqn.vector_env import VectorElasticHandling

    for make in (action_grid, lambda n: VectorElasticHandling(1, actions=n),
                 lambda n: training_returns(gains=(1.0,), rate_gains=(0.0,), actions=n)):
        with pytest.raises(ValueError, match=r"^actions must be an (odd )?integer >= 3"):
            make(actions)


def test_a_finer_grid_holds_its_own_corrections():
    """Action i of a 401-action environment holds -3 cm + 0.15 mm i; the paper's grid is the default."""
    from elastolab.designs.dqn.vector_env import VectorElasticHandling

    envs = VectorElasticHandling(3, actions=401)
    envs.reset()
    envs.step(np.array([0, 200, 263]))
    np.testing.assert_allclose(envs.correction, [-0.03, 0.0, -0.03 + 263 * 0.00015], atol=1e-15)
    np.testing.assert_array_equal(VectorElasticHandling(1).actions, ACTIONS)


@pytest.mark.parametrize("method", ["dqn", "dqn_markov"])
def test_laws_linear_in_the_observation_chosen_on_held_out_cases_meet_the_targets(method):
    """validated_gains scores only the validation cases; on the reported cases the chosen law
    (a stiff tracking feedback, plus FBC's feed-forward for the Markov observation), checked with
    the exact metric, meets its agent's whole target: the training case, every motion time of the
    fine grid, every target mass.  The targets are within reach of the 101 actions."""
    from elastolab.designs.dqn.config import CONFIGS
    from elastolab.designs.dqn.feedback import validated_gains
    from elastolab.designs.dqn.validation import NOISE_FLOOR
    from elastolab.evaluation.generalisation import TARGETS

    config, target = CONFIGS[method], TARGETS[method]
    k_ff = LOAD.mass / LOAD.stiffness if method == "dqn_markov" else 0.0
    k_e, k_rate, score = validated_gains(k_ff, config.time_fraction, LOAD, config.smoothing)
    assert score < 1.0 and k_e >= 5.0
    ratios = []
    for t in FINE_TIMES:
        reference = el.rest_to_rest(0.55, t)
        u = linear_feedback_design(reference, LOAD, k_e, k_rate, feedforward=k_ff,
                                   **config.smoothing)
        solid = el.residual_acceleration(reference, LOAD)
        ratios.append(el.residual_acceleration(u, LOAD) / max(config.time_fraction * solid, NOISE_FLOOR))
        if t == 0.4:
            assert el.residual_acceleration(u, LOAD) < (1 - target.training_reduction) * solid
            for mass in target.masses:
                plant = LOAD.with_mass(mass)
                assert el.residual_acceleration(u, plant) < el.residual_acceleration(reference, plant)
    assert max(ratios) < 1.0


@pytest.mark.parametrize("feedforward", [0.0, LOAD.mass / LOAD.stiffness])
def test_training_returns_are_what_the_gymnasium_env_pays_the_laws(feedforward):
    pairs, returns = training_returns(feedforward, LOAD, gains=(1.0, 8.0), rate_gains=(0.03, 0.06))
    assert pairs.tolist() == [[1.0, 0.03], [1.0, 0.06], [8.0, 0.03], [8.0, 0.06]]
    for (k_e, k_rate), expected in zip(pairs, returns):
        corrections = linear_feedback_corrections(el.rest_to_rest(0.55, 0.4), LOAD, k_e, k_rate,
                                                  feedforward=feedforward)
        env = ElasticHandlingEnv(observation="markov")
        env.reset()
        total = sum(env.step(int(np.argmin(np.abs(ACTIONS - a))))[1] for a in corrections)
        assert total == pytest.approx(expected, rel=1e-12)


def test_on_a_finer_grid_a_law_acts_and_is_paid_as_the_exact_motion_says():
    """The law on 401 actions against an independent model: scipy's zero-order-hold
    discretisation of eq. (7) for the staircase, plus the exact response to y_ref.  Every
    correction is the law's value rounded to the 0.15 mm grid at the observed (e, e') (left
    limits, before the new action), and training_returns(actions=401) is eq. (18) summed over
    the 40 steps and the 20 samples of the settling window."""
    from scipy import signal

    m, d, c = LOAD.mass, LOAD.damping, LOAD.stiffness
    k_ff, k_e, k_rate, h = m / c, 5.0, 0.06, 0.01
    reference = el.rest_to_rest(0.55, 0.4)
    a = linear_feedback_corrections(reference, LOAD, k_e, k_rate, feedforward=k_ff, actions=401)
    assert not np.isin(a, ACTIONS).all()                          # the finer grid is used
    A, B, C, _ = signal.tf2ss([d, c], [m, d, c])                  # y_a = G(s) a, G strictly proper
    phi, gamma, *_ = signal.cont2discrete((A, B, C, np.zeros((1, 1))), h, "zoh")
    t = h * np.arange(61)
    plain = el.simulate(reference, LOAD, t)                       # the reference's own response
    x, held, cost, grid = np.zeros((2, 1)), 0.0, 0.0, np.linspace(-0.03, 0.03, 401)
    for k in range(60):
        position = (C @ x).item()
        rate = (C @ A @ x).item() + (C @ B).item() * held          # left limit: a_{k-1} still held
        e = reference(t[k], 0) - plain.position[k] - position
        e_rate = reference(t[k], 1) - plain.velocity[k] - rate
        if k:
            cost += abs(e) + abs(e_rate) + (0.5 * abs(a[k - 1]) if k <= 40 else 0.0)
        if k < 40:
            law = k_ff * reference(t[k] + h / 2, 2) + k_e * e + k_rate * e_rate
            assert a[k] == pytest.approx(grid[np.argmin(np.abs(grid - law))], abs=1e-12)
        held = a[k] if k < 40 else 0.0                             # after T the TCP is at the goal
        x = phi @ x + gamma * held
    e, e_rate = (reference(t[60], 0) - plain.position[60] - (C @ x).item(),
                 reference(t[60], 1) - plain.velocity[60] - (C @ A @ x).item())
    cost += abs(e) + abs(e_rate)
    _, returns = training_returns(k_ff, LOAD, (k_e,), (k_rate,), actions=401)
    assert returns[0] == pytest.approx(-cost, rel=1e-7)


@pytest.mark.parametrize("feedforward", [0.0, LOAD.mass / LOAD.stiffness])
def test_training_terms_split_what_the_gymnasium_env_pays_the_laws(feedforward):
    """|e|, |e'| and 0.5 |a| of every step from the env's observations (float32), actions and
    rewards; the last step's |e| and |e'| include the settling window, so only their sum is
    checked there.  Discounted, minus their sum is training_returns'."""
    for gamma in (0.8, 1.0):
        _, terms = training_terms(feedforward, LOAD, (1.0, 8.0), (0.06,), gamma=gamma)
        _, returns = training_returns(feedforward, LOAD, (1.0, 8.0), (0.06,), gamma=gamma)
        np.testing.assert_allclose(-terms.sum(axis=1), returns, rtol=1e-12)
    pairs, terms = training_terms(feedforward, LOAD, (1.0, 8.0), (0.06,))
    for (k_e, k_rate), mine in zip(pairs, terms):
        corrections = linear_feedback_corrections(el.rest_to_rest(0.55, 0.4), LOAD, k_e, k_rate,
                                                  feedforward=feedforward)
        env = ElasticHandlingEnv(observation="markov")
        env.reset()
        errors, rewards = [], []
        for a in corrections:
            obs, reward, *_ = env.step(int(np.argmin(np.abs(ACTIONS - a))))
            errors.append(np.abs(obs[:2] * (0.002, 0.05)))
            rewards.append(reward)
        assert mine[2] == pytest.approx(0.5 * np.abs(corrections).sum(), rel=1e-12)
        last = mine[:2] - np.sum(errors[:-1], axis=0)                # the last step's |e|, |e'|
        assert last.sum() == pytest.approx(-rewards[-1] - 0.5 * np.abs(corrections[-1]), rel=1e-5)
        assert np.all(last >= errors[-1] * (1 - 1e-5))               # at T, then the window
        assert mine[1] > 5 * mine[0]                                 # in SI values e' outweighs e


@pytest.mark.parametrize("distance", [0.55, 0.6])
def test_law_residuals_of_a_grid_are_the_exact_residuals_of_each_law(distance):
    """The fast search (one rollout a motion time for the whole grid) against each law's
    smoothed design and the exact metric, on motion times and masses, on moves of two lengths."""
    cases = [Case(0.47, 0.281), Case(0.62, 0.281, 0.2), Case(0.4, 0.2)]
    k_ff, smoothing = LOAD.mass / LOAD.stiffness, {"jerk_weight": 1e-12}
    pairs, residuals, solid = law_residuals(cases, k_ff, LOAD, smoothing, (1.5, 8.0), (0.06,),
                                            distance)
    for j, (k_e, k_rate) in enumerate(pairs):
        for i, case in enumerate(cases):
            reference = el.rest_to_rest(distance, case.duration)
            u = linear_feedback_design(reference, LOAD, k_e, k_rate, feedforward=k_ff, **smoothing)
            plant = LOAD.with_mass(case.mass)
            assert residuals[i, j] == pytest.approx(el.residual_acceleration(u, plant), abs=1e-3)
            assert solid[i] == pytest.approx(el.residual_acceleration(reference, plant), rel=1e-9)


def test_law_residuals_name_a_bad_distance():
    with pytest.raises(ValueError, match="distance must be a finite number > 0"):
        law_residuals([Case(0.4, 0.281)], distance=0.0)


def test_the_law_grid_reaches_the_stiffest_stable_laws():
    """The law studies' grid ends where the 10 ms sampled loop does: at its largest k_e some k_rate
    of the grid keeps every closed-loop eigenvalue inside the unit circle, and from the next step
    on no k_rate in the grid's steps up to 0.1 s does: no law of that spacing that could meet a
    target lies beyond the grid."""
    from elastolab.designs.dqn.feedback import GAIN_GRID, RATE_GAIN_GRID

    def stable(k_e, k_rate):
        return np.abs(closed_loop_eigenvalues(k_e, k_rate)).max() < 1.0

    step = GAIN_GRID[1] - GAIN_GRID[0]
    assert any(stable(GAIN_GRID[-1], k_rate) for k_rate in RATE_GAIN_GRID)
    assert not any(stable(k_e, k_rate) for k_e in GAIN_GRID[-1] + step * np.arange(1, 30)
                   for k_rate in np.arange(0, 21) * (RATE_GAIN_GRID[1] - RATE_GAIN_GRID[0]))
