# Type stubs for the intent package (the extension modules _intent and _intent_torch).
from typing import Any, Callable, Dict, Iterable, List, Optional, Sequence, Tuple, Union, overload

import numpy as np
import numpy.typing as npt

__version__: str
__isa__: str  # what the compiler built for under it: vector extensions, FMA, tuning ("avx512f avx512vl avx2 fma tune=znver3")
__march__: str  # the instruction set the package was built for: INTENT_MARCH ("native", "x86-64-v2", ...)

FloatArray = npt.NDArray[np.float64]
Trajectory = Tuple[Sequence[int], Sequence[int]]
DemosLike = Union["Demos", str, Iterable[Trajectory]]

class IntentError(ValueError):
    """Bad input; str() is the CLI's message, these are its parts."""

    file: str  # the file, or "" for an argument
    field: str  # the keyword or the file's field ("" for the whole file)
    message: str  # what was found and what was expected

class MDP:
    n_states: int
    n_actions: int
    horizon: int
    discount: float
    def __init__(
        self,
        transitions: object,
        start: npt.ArrayLike,
        horizon: int,
        discount: float = 1.0,
        features: Optional[npt.ArrayLike] = None,
        reward: Optional[npt.ArrayLike] = None,
    ) -> None: ...
    @staticmethod
    def load(path: str) -> MDP: ...
    def save(self, path: str) -> None: ...
    @property
    def start(self) -> FloatArray: ...
    @property
    def features(self) -> FloatArray: ...
    @property
    def reward(self) -> Optional[FloatArray]: ...
    def dense_transitions(self) -> FloatArray: ...

class Demos:
    def __init__(self, trajectories: Iterable[Trajectory]) -> None: ...
    @staticmethod
    def load(path: str) -> Demos: ...
    @staticmethod
    def coerce(demos: DemosLike) -> Demos: ...
    def save(self, path: str) -> None: ...
    def __len__(self) -> int: ...
    @property
    def trajectories(self) -> list[Tuple[npt.NDArray[np.int64], npt.NDArray[np.int64]]]: ...

class Solver:
    batch: int
    def __init__(self, mdp: MDP, batch: int = 1, threads: int = 1, reward: str = "state") -> None: ...
    def solve(self, rewards: npt.ArrayLike, start: Optional[npt.ArrayLike] = None) -> None: ...
    @property
    def visitation(self) -> FloatArray: ...
    @property
    def log_partition(self) -> FloatArray: ...
    def values(self) -> FloatArray: ...
    def policy(self, b: int, t: int) -> FloatArray: ...
    def hvp(self, tangents: npt.ArrayLike) -> FloatArray: ...

@overload
def maxent_loss(
    mdp: MDP, demos: DemosLike, rewards: FloatArray, reward: str = "state"
) -> Tuple[FloatArray, FloatArray]: ...
@overload
def maxent_loss(mdp: MDP, demos: DemosLike, rewards: npt.ArrayLike, reward: str = "state") -> Tuple[float, FloatArray]: ...
def maxent_hvp(
    mdp: MDP, demos: DemosLike, rewards: npt.ArrayLike, tangents: npt.ArrayLike, reward: str = "state"
) -> FloatArray: ...

class IrlResult:
    reward: FloatArray
    parameters: FloatArray
    loss_curve: list[float]
    iterations: int
    stop_reason: str
    converged: bool
    visitation_gap: float
    validation_curve: list[float]
    best_iteration: int

def maxent_irl(
    mdp: MDP,
    demos: DemosLike,
    model: str = "tabular",
    l2: float = 0.01,
    steps: int = 200,
    hidden: Sequence[int] = (64, 64),
    seed: int = 0,
    validation: Optional[DemosLike] = None,
    patience: int = 10,
    threads: int = 1,
    reward: str = "state",
) -> IrlResult: ...
def reward_sd(
    mdp: MDP, demos: DemosLike, reward: npt.ArrayLike, model: str = "tabular", l2: float = 0.01, prior_precision: float = 1.0
) -> FloatArray: ...
def risk_averse_reward(reward: npt.ArrayLike, sd: npt.ArrayLike, kappa: float) -> FloatArray: ...
def apply_reward(path: str, mdp: MDP) -> FloatArray: ...

class World:
    size: int
    @staticmethod
    def load(path: str) -> World: ...
    @staticmethod
    def generate(
        size: int = 8,
        seed: int = 0,
        *,
        family: str = "grid",
        split: Optional[str] = None,
        counts: str = "fixed",
        slip: float = 0.0,
        horizon: int = 0,
        discount: float = 0.99,
        object_types: int = 8,
    ) -> World: ...
    def save(self, path: str) -> None: ...
    def with_walls(self, walls: int = 4, seed: int = 0) -> World: ...
    def render(self) -> npt.NDArray[np.uint8]: ...
    def save_png(self, path: str) -> None: ...
    def mdp(self) -> MDP: ...
    def true_reward(self) -> FloatArray: ...
    def expert_demos(self, count: int = 8, seed: int = 0) -> Demos: ...

class Task:
    name: str
    split: str
    support: Optional[World]
    query: Optional[World]
    support_mdp: MDP
    query_mdp: MDP
    support_demos: Optional[Demos]
    query_demos: Optional[Demos]

class Tasks:
    family: str
    size: int
    feature_names: List[str]
    @staticmethod
    def load(directory: str) -> Tasks: ...
    def __len__(self) -> int: ...
    def __getitem__(self, i: int) -> Task: ...
    def split(self, name: str) -> List[Task]: ...

class Scene:
    positive: bool
    kind: str
    objects: List[Dict[str, Any]]
    zones: List[Tuple[int, float, float, float, float]]
    @staticmethod
    def load(path: str) -> Scene: ...
    def render(self) -> npt.NDArray[np.uint8]: ...
    def save_png(self, path: str) -> None: ...
    def save(self, path: str) -> None: ...

def scenes(
    concept: str = "0",
    concept_family: str = "present",
    split: str = "test",
    positives: int = 5,
    negatives: int = 5,
    seed: int = 0,
) -> List[Scene]: ...

class Plan:
    waypoints: FloatArray
    cost: float
    solved: bool
    message: str
    planner: str

def plan(
    world: World,
    reward: npt.ArrayLike,
    planner: str = "bitstar",
    time: float = 1.0,
    refine: bool = True,
    start: Optional[Tuple[float, float]] = None,
    goal: Optional[Tuple[float, float]] = None,
    seed: int = 0,
    robot: str = "disc:0.25",
    iterations: int = 0,
    tolerance: float = 0.25,
) -> Plan: ...

ImagesLike = Union[npt.NDArray[np.uint8], Sequence[str]]

class RewardPrior:
    inner_steps: int
    has_learned_precision: bool
    metadata: dict
    @staticmethod
    def load(path: str) -> RewardPrior: ...
    def adapt(
        self, world: World, demos: DemosLike, steps: Optional[int] = None, adaptation: Optional[str] = None
    ) -> RewardPrior: ...
    def reward(self, world: World) -> FloatArray: ...
    def save(self, path: str) -> None: ...

def eval_irl(
    prior: str = "",
    pretrained: str = "",
    setting: str = "test-seen",
    shots: Sequence[int] = (1, 2, 4, 8, 16),
    tasks: Optional[int] = None,
    methods: Sequence[str] = ("mandril", "scratch", "pretrain-all", "linear"),
    counts: str = "fixed",
    tuning_tasks: Optional[int] = None,
    seed: int = 1,
    size: Optional[int] = None,
    demo_policy: str = "optimal",
    rationality: float = 1.0,
    slip: float = 0.0,
    task_set: Optional[str] = None,
) -> Dict[str, Any]: ...

def meta_train(
    out: str,
    *,
    task_set: Optional[str] = None,
    family: str = "grid",
    size: int = 8,
    model: str = "",
    iterations: int = 2000,
    meta_batch: int = 8,
    inner_steps: int = 1,
    inner_lr: float = 0.1,
    learn_alpha: bool = False,
    outer: str = "maml",
    outer_lr: float = 1e-3,
    support_demos: Sequence[int] = (4,),
    query_demos: int = 16,
    validation_tasks: int = 64,
    validation_every: int = 100,
    hidden: int = 32,
    seed: int = 0,
    threads: int = 0,
    resume: bool = False,
    progress: Optional[Callable[[int, int], Any]] = None,
) -> RewardPrior: ...

def eval_plan(
    prior: str,
    setting: str = "test-seen",
    counts: str = "fixed",
    tasks: int = 32,
    shots: int = 4,
    walls: int = 4,
    risks: Sequence[float] = (0.0,),
    prior_precision: float = 1.0,
    tuning_tasks: int = 8,
    seed: int = 1,
    planner: str = "bitstar",
    time: float = 1.0,
    iterations: int = 0,
    refine: bool = True,
    robot: str = "disc:0.25",
    size: Optional[int] = None,
) -> Dict[str, Any]: ...
def goal_eval(
    prior: str = "",
    posterior: str = "",
    pretrained: str = "",
    autoencoder: str = "",
    methods: Sequence[str] = ("flo", "trunk-distance", "trunk-head", "pixel", "embedding", "scratch", "oracle"),
    families: Sequence[str] = ("present", "zone", "near", "offset"),
    shots: Sequence[int] = (1, 5, 10),
    concepts: int = 32,
    split: str = "test",
    query: int = 20,
    steps: int = -1,
    head_steps: int = 100,
    head_lr: float = 0.03,
    seed: int = 1,
) -> Dict[str, Any]: ...

class GoalClassifier:
    image_px: int
    metadata: dict
    @staticmethod
    def load(path: str) -> GoalClassifier: ...
    @staticmethod
    def learn(prior: Union[GoalClassifier, str], images: ImagesLike, steps: Optional[int] = None) -> GoalClassifier: ...
    method: str
    hypotheses: List[dict]
    explanation: Optional[dict]
    def score(self, images: ImagesLike) -> FloatArray: ...
    def log_odds(self, images: ImagesLike) -> FloatArray: ...
    def familiarity(self, images: ImagesLike) -> Optional[dict]: ...
    def save(self, path: str) -> None: ...
