"""MaxEnt IRL from Python recovers known rewards; plans are collision-free paths to the goal."""

import numpy as np

import intent


def test_linear_irl_puts_the_highest_reward_on_the_corridor_charger(corridor):
    mdp, demos = corridor
    fit = intent.maxent_irl(mdp, demos, model="linear")
    assert fit.converged, fit.stop_reason
    assert int(np.argmax(fit.reward)) == 4  # the charger, where every demonstration ends
    assert fit.parameters.shape == (mdp.features.shape[1],)


def test_every_model_recovers_the_goal_of_a_grid_world_from_expert_demos():
    for seed in (1, 2, 3):
        world = intent.World.generate(size=8, seed=seed)
        mdp = world.mdp()
        goal_cells = set(np.flatnonzero(mdp.reward == mdp.reward.max()))
        demos = world.expert_demos(count=16, seed=seed)
        for model in ("tabular", "linear", "mlp"):
            fit = intent.maxent_irl(mdp, demos, model=model, hidden=(16, 16))
            assert int(np.argmax(fit.reward)) in goal_cells, (seed, model)


def test_validation_demos_stop_the_fit_at_its_best_held_out_loss():
    world = intent.World.generate(size=8, seed=4)
    mdp = world.mdp()
    fit = intent.maxent_irl(mdp, world.expert_demos(4, seed=1), model="mlp", hidden=(16, 16), l2=1e-4,
                            validation=world.expert_demos(4, seed=2), patience=5)
    curve = np.array(fit.validation_curve)
    assert fit.best_iteration == int(np.argmin(curve))
    assert fit.iterations <= fit.best_iteration + 5


def test_a_plan_reaches_the_goal_along_a_path_of_waypoints():
    world = intent.World.generate(size=8, seed=5)
    reward = world.true_reward()
    result = intent.plan(world, reward, planner="bitstar", iterations=2000, time=30.0)
    assert result.solved, result.message
    assert result.waypoints.ndim == 2 and result.waypoints.shape[1] == 3
    goal = np.argmax(reward)
    centre = np.array([goal % world.size + 0.5, goal // world.size + 0.5])
    assert np.linalg.norm(result.waypoints[-1, :2] - centre) <= 0.25 + 1e-9
