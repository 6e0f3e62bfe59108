"""Your own tasks from Python: meta-train a prior on a task set written by hand and test it.

    PYTHONPATH=build/release/python python3 examples/python/task_set.py

examples/task-set holds 5x5 rooms (examples/task-set/make_task_set.py is their whole rule): a robot goes to
its charger or to its dock, avoids stairs and puddles. The prior is meta-trained on the 24 train tasks,
keeps its best on the 8 validation tasks, and is tested on the 16 test tasks against linear MaxEnt IRL from
scratch, both from one demonstration. Prints the progress every 100 iterations and the paired difference.
"""

import pathlib
import tempfile

import intent

ROOT = pathlib.Path(__file__).resolve().parents[2]
TASKS = str(ROOT / "examples" / "task-set")

tasks = intent.Tasks.load(TASKS)
print(f"{len(tasks)} tasks of {tasks.size}x{tasks.size} {tasks.family} worlds:",
      {s: len(tasks.split(s)) for s in ("train", "validation", "test")})


def progress(done, total):
    if done % 100 == 0:
        print(f"meta-training {done}/{total}")


with tempfile.TemporaryDirectory() as tmp:
    prior = intent.meta_train(tmp + "/rooms.pt", task_set=TASKS, iterations=300, validation_every=50,
                              progress=progress)
    print("validation EVD of the prior kept:", round(prior.metadata["training"]["validation_evd"], 3))
    out = intent.eval_irl(prior=tmp + "/rooms.pt", task_set=TASKS, methods=["mandril", "linear"], shots=[1])
paired = next(p for p in out["summary"]["paired"] if p["baseline"] == "linear")
print(f"K=1 mandril - linear EVD over {paired['tasks']} test tasks: {paired['mean']:.3f} "
      f"[{paired['lo']:.3f}, {paired['hi']:.3f}]")
