"""Property-based tests of the bindings' arguments (Hypothesis): hostile shapes,
dtypes, NaN and inf, negative and huge sizes, wrong lengths and non-contiguous
arrays give an IntentError or a correct result. Never a crash (which would
kill this process), a hang, or an exception of another type. TypeError is
pybind11's own refusal of an argument that is not of the parameter's type at
all (an integer beyond a C int); it is allowed only where a test says so.

derandomize: the examples are the same in every run, like everything else here."""

import json
import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

import intent
from conftest import EXAMPLES, random_mdp

SETTINGS = settings(max_examples=150, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
INT32 = st.integers(-(2**31), 2**31 - 1)
FLOATS = st.floats(allow_nan=True, allow_infinity=True)


def refused_or(check, call, also=()):
    """call() raises IntentError (with a message), or its result passes check()."""
    try:
        result = call()
    except intent.IntentError as e:
        assert str(e)
        return
    except also:
        return
    check(result)


@st.composite
def arrays(draw, max_dims=3, max_side=6):
    """Arrays of any of the dtypes numpy users pass, any shape up to max_dims, any values
    (NaN and inf included), C-contiguous or not."""
    dtype = draw(st.sampled_from([np.float64, np.float32, np.int64, np.int32, np.uint8, np.bool_]))
    a = draw(hnp.arrays(dtype, hnp.array_shapes(min_dims=0, max_dims=max_dims, min_side=0, max_side=max_side)))
    layout = draw(st.sampled_from(["c", "reversed", "fortran"]))
    if layout == "reversed" and a.ndim > 0:
        a = a[::-1]
    elif layout == "fortran":
        a = np.asfortranarray(a)
    return a


def near(valid):
    """Arrays that are mostly `valid` with one entry spoiled (NaN, inf, huge, negative) or a
    wrong length: the inputs that pass the first checks and test the later ones."""
    spoil = st.sampled_from([np.nan, np.inf, -np.inf, 1e308, -1.0, 0.0])
    return st.one_of(
        st.just(valid),
        st.tuples(st.integers(0, max(valid.size - 1, 0)), spoil).map(
            lambda ix: np.where(np.arange(valid.size).reshape(valid.shape) == ix[0], ix[1], valid)),
        st.integers(0, 2 * valid.shape[0] + 1).map(lambda n: np.resize(valid, (n,) + valid.shape[1:])),
        arrays(),
    )


VALID_MDP, VALID_P = random_mdp(1)
START = np.full(VALID_P.shape[0], 1.0 / VALID_P.shape[0])


@SETTINGS
@given(transitions=near(VALID_P), start=near(START), horizon=INT32, discount=FLOATS)
def test_an_mdp_is_built_from_consistent_arrays_or_refused(transitions, start, horizon, discount):
    def check(mdp):
        assert mdp.n_states == transitions.shape[0] and 1 <= mdp.horizon <= 10**6 and 0 <= mdp.discount <= 1
        if mdp.horizon <= 1000:
            solver = intent.Solver(mdp)
            solver.solve(np.zeros(mdp.n_states))
            assert np.isfinite(solver.visitation).all()

    refused_or(check, lambda: intent.MDP(transitions, start, horizon, discount))


@SETTINGS
@given(batch=INT32, threads=INT32, rewards=near(np.zeros((2, VALID_MDP.n_states))),
       reward=st.sampled_from(["state", "state-action", "", "State"]))
def test_a_solver_solves_rewards_of_its_shape_or_refuses(batch, threads, rewards, reward):
    def check(solver):
        def solved(_):
            assert solver.visitation.shape[0] == batch and np.isfinite(solver.visitation).all()
            assert np.isfinite(solver.log_partition).all()

        refused_or(solved, lambda: solver.solve(rewards))

    refused_or(check, lambda: intent.Solver(VALID_MDP, batch=batch, threads=threads, reward=reward))


@st.composite
def demos(draw):
    """(states, actions) pairs, ragged and out of range at times."""
    n = draw(st.integers(0, 3))
    index = st.integers(-3, 12) | INT32
    return [(draw(st.lists(index, max_size=7)), draw(st.lists(index, max_size=7))) for _ in range(n)]


@SETTINGS
@given(trajectories=demos(), rewards=near(np.zeros(VALID_MDP.n_states)))
def test_the_maxent_loss_of_any_demonstrations_is_finite_or_refused(trajectories, rewards):
    def check(out):
        loss, gradient = out
        assert np.isfinite(loss) and np.isfinite(gradient).all()

    refused_or(check, lambda: intent.maxent_loss(VALID_MDP, trajectories, rewards))


@SETTINGS
@given(size=st.integers(-5, 24) | st.sampled_from([4097, 10**6, 2**31 - 1, -(2**31)]), seed=st.integers(0, 2**64 - 1))
def test_a_world_of_any_size_is_generated_or_refused(size, seed):
    def check(world):
        assert world.size == size and world.true_reward().shape == (size * size,)

    refused_or(check, lambda: intent.World.generate(size=size, seed=seed))


WORLD = intent.World.load(str(EXAMPLES / "grid8-world.json"))
POINT = st.none() | st.tuples(FLOATS, FLOATS)


@settings(SETTINGS, max_examples=80)
@given(reward=near(WORLD.true_reward()),
       planner=st.sampled_from(["bitstar", "rrtstar", "fmt", "grid-optimal", "grid-soft"]) | st.text(max_size=6),
       time=FLOATS, start=POINT, goal=POINT,
       robot=st.sampled_from(["disc:0.3", "box:0.4x0.2"]) | st.text(max_size=8),
       iterations=st.integers(1, 300) | st.integers(-(2**31), -1), tolerance=FLOATS)
def test_a_plan_is_collision_checked_or_refused_and_never_hangs(reward, planner, time, start, goal, robot, iterations,
                                                                tolerance):
    # Iterations >= 1 bound every OMPL run whatever the time; 0 (time alone) is the CLI's default, not tried here.
    def check(plan):
        assert np.isfinite(plan.waypoints).all() and np.isfinite(plan.cost) or not plan.solved

    refused_or(check, lambda: intent.plan(WORLD, reward, planner=planner, time=time, start=start, goal=goal,
                                          robot=robot, iterations=iterations, tolerance=tolerance, refine=False))


@SETTINGS
@given(reward=near(np.linspace(-1, 1, 6)), sd=near(np.full(6, 0.5)), kappa=FLOATS)
def test_a_risk_averse_reward_is_lower_everywhere_but_the_goal_or_refused(reward, sd, kappa):
    def check(lower):
        assert lower.shape == reward.shape and not np.isnan(lower).any()  # -inf: kappa * sd beyond a double
        if reward.size:
            goal = int(np.argmax(reward))
            assert lower[goal] == reward[goal] and (lower <= reward).all()

    refused_or(check, lambda: intent.risk_averse_reward(reward, sd, kappa))


@SETTINGS
@given(path=st.text(max_size=12))
def test_a_path_that_is_no_file_of_its_kind_is_refused(path):
    for load in (intent.MDP.load, intent.World.load, intent.Demos.load, intent.Tasks.load,
                 lambda p: intent.apply_reward(p, VALID_MDP)):
        try:
            load(path)
        except intent.IntentError as e:
            assert str(e)
        else:
            raise AssertionError(f"{path!r} was read")


@SETTINGS
@given(content=st.binary(max_size=64) | st.sampled_from([b"\x89PNG\r\n\x1a\n\x00\x00", b"\xff\xd8\xff\xe0", b"{\"a\": \"\xc3\x28\"}"]))
def test_a_file_of_any_bytes_is_refused_as_bad_input(tmp_path_factory, content):
    # A picture or any binary given where a JSON file belongs: an IntentError whose text is printable (a
    # parser quoting the bytes it read once made it a UnicodeDecodeError).
    path = tmp_path_factory.mktemp("bytes") / "file.json"
    path.write_bytes(content)
    for load in (intent.MDP.load, intent.World.load, intent.Demos.load):
        try:
            load(str(path))
        except intent.IntentError as e:
            assert str(e).isprintable() and e.file == str(path)


@SETTINGS
@given(concept=st.sampled_from(["0", "7", "near(3,17,14)", "zone(yellow,3)", "offset(1,2,3,4,5)", "99999999999999999999",
                                "", "near(3", "zone(purple,1)"]) | st.text(max_size=8),
       family=st.sampled_from(["present", "zone", "near", "offset", "between", ""]),
       split=st.sampled_from(["train", "test", "validation"]), positives=st.integers(-2, 3) | st.just(10**6),
       negatives=st.integers(-2, 3), seed=st.integers(0, 2**64 - 1))
def test_scenes_of_any_concept_are_drawn_or_refused(concept, family, split, positives, negatives, seed):
    try:
        scenes = intent.scenes(concept, concept_family=family, split=split, positives=positives, negatives=negatives,
                               seed=seed)
    except intent.IntentError as e:
        assert e.field in {"concept", "concept_family", "split", "positives", "negatives"}, str(e)
    else:
        assert [s.positive for s in scenes] == [True] * positives + [False] * negatives


TASK_SET = EXAMPLES.parent.parent / "examples" / "task-set"
# What an index entry may name: worlds of the example set (5x5), a world of another size, demonstrations of
# another world, a file that is not there, and values of other types.
ENTRY_VALUES = st.sampled_from([str(TASK_SET / "train-00-a.json"), str(TASK_SET / "test-03-b.json"),
                                str(EXAMPLES / "grid8-world.json"), str(EXAMPLES / "grid8-demos.json"),
                                "nowhere.json", "train-01-a.json"]) | st.integers(-2, 2) | st.none()
ENTRIES = st.lists(st.fixed_dictionaries({}, optional={
    "support": ENTRY_VALUES, "query": ENTRY_VALUES, "support_demos": ENTRY_VALUES, "query_demos": ENTRY_VALUES,
    "split": st.sampled_from(["train", "validation", "test", "holdout", ""]) | st.integers(0, 1),
    "name": st.text(max_size=6) | st.integers(0, 9)}), max_size=3)


@SETTINGS
@given(tasks=ENTRIES | st.integers() | st.text(alphabet="ab{[\"", max_size=4), version=st.sampled_from([1, 1, 2, "1"]))
def test_a_task_set_index_of_any_entries_is_read_or_refused_naming_the_index_or_a_file(tmp_path_factory, tasks,
                                                                                        version):
    directory = tmp_path_factory.mktemp("set")
    index = directory / "tasks.json"
    index.write_text(json.dumps({"format": "intent.tasks", "version": version, "tasks": tasks}))
    try:
        loaded = intent.Tasks.load(str(directory))
    except intent.IntentError as e:
        named = {str(index), str(directory / "nowhere.json"), str(directory / "train-01-a.json")}
        assert str(e).isprintable() and (e.file in named or e.file.startswith(str(EXAMPLES.parent.parent))), str(e)
    else:
        assert len(loaded) == len(tasks) and {t.support.size for t in loaded} == {loaded.size}


MODEL_FILES = [EXAMPLES.parent / "goals" / "flo.pt", EXAMPLES.parent / "goals" / "posterior.pt",
               EXAMPLES.parent / "priors" / "grid8.pt"]


def pickle_range(archive):
    """The byte range of the archive's (uncompressed) data.pkl entry in the zip file's bytes."""
    import zipfile
    with zipfile.ZipFile(archive) as z:
        info = next(i for i in z.infolist() if i.filename.endswith("/data.pkl"))
    raw = archive.read_bytes()
    name_length, extra_length = int.from_bytes(raw[info.header_offset + 26:info.header_offset + 28], "little"), \
        int.from_bytes(raw[info.header_offset + 28:info.header_offset + 30], "little")
    start = info.header_offset + 30 + name_length + extra_length
    return start, start + info.compress_size


@settings(SETTINGS, max_examples=40)
@given(model=st.sampled_from(MODEL_FILES), flips=st.lists(st.tuples(st.floats(0, 1, exclude_max=True),
                                                                     st.integers(0, 7)), min_size=1, max_size=3))
def test_a_model_file_with_flipped_bits_in_its_pickle_loads_or_is_refused_naming_the_file(tmp_path_factory, model,
                                                                                          flips):
    # LibTorch does not check the zip's CRCs: a flipped bit in the tensors' pickle reaches its unpickler,
    # which let a std::out_of_range through once ("Argument passed to at() was not in the map", exit 1).
    start, end = pickle_range(model)
    raw = bytearray(model.read_bytes())
    for where, bit in flips:
        raw[start + int(where * (end - start))] ^= 1 << bit
    path = tmp_path_factory.mktemp("flipped") / model.name
    path.write_bytes(bytes(raw))
    load = intent.RewardPrior.load if model.parent.name == "priors" else intent.GoalClassifier.load
    try:
        load(str(path))
    except intent.IntentError as e:
        assert e.file == str(path) or str(path) in str(e), str(e)


CLASSIFIER = intent.GoalClassifier.load(str(EXAMPLES.parent / "goals" / "flo.pt"))


@settings(SETTINGS, max_examples=60)
@given(images=arrays(max_dims=4, max_side=4) | hnp.arrays(np.uint8, st.sampled_from([(1, 64, 64, 3), (2, 64, 64, 3)])))
def test_goal_images_of_any_shape_and_dtype_are_scored_or_refused(images):
    def check(p):
        assert p.shape == (images.shape[0],) and ((0 <= p) & (p <= 1)).all()

    refused_or(check, lambda: CLASSIFIER.score(images))
