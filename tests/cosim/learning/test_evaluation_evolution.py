"""The GA/ES hybrid on the evaluation engines: same run on any engine, exact kill/resume."""

import json
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np

from cosim.learning.evaluation import ProcessEngine, SerialEngine, ToyTask
from cosim.learning.evolution import EvolutionSettings, GeneSpace, evolve

SPACE = GeneSpace(("a", "b", "c"), (0.0, 0.0, 0.0), (1.0, 1.0, 1.0))
SETTINGS = EvolutionSettings(population=6, elites=1, generations=3, seed=5)
NOISY = ToyTask(noise=0.05, target=0.7)
ROOT = Path(__file__).resolve().parents[3]


def _history(res):
    return [
        (h["generation"], h["best_fitness"], h["mean_fitness"], h["best_genome"])
        for h in res.history
    ]


def test_batched_evolution_equals_the_one_at_a_time_run():
    task = ToyTask(target=0.7)
    one_by_one = evolve(lambda g: 1.0 / (1.0 + float(np.sum((g - 0.7) ** 2))), SPACE, SETTINGS)
    batched = evolve(task, SPACE, SETTINGS, engine=SerialEngine())
    assert _history(batched) == _history(one_by_one)
    assert batched.evaluations == one_by_one.evaluations == 6 + 5 * 2


def test_same_run_on_every_engine(process_engine, dask_engine):
    ref = evolve(NOISY, SPACE, SETTINGS, engine=SerialEngine())
    for engine in (process_engine, dask_engine):
        res = evolve(NOISY, SPACE, SETTINGS, engine=engine)
        assert _history(res) == _history(ref), engine.describe()
        assert res.log == ref.log


def test_hooks_and_seed_threshold_in_batches(process_engine):
    s = EvolutionSettings(population=6, elites=1, generations=2, seed=2, seed_threshold=0.6)
    seen = []

    def before(gen, i, genome):
        return "skip" if (gen, i) == (1, 4) else "run"

    def after(gen, i, genome, fitness):
        seen.append((gen, i))
        return "repeat" if (gen, i) == (1, 3) and seen.count((1, 3)) == 1 else "accept"

    def run(engine):
        seen.clear()
        return evolve(NOISY, SPACE, s, before=before, after=after, engine=engine)

    a, b = run(SerialEngine()), run(process_engine)
    assert _history(a) == _history(b) and a.log == b.log
    trials = [e["trial"] for e in a.log if (e["generation"], e["index"]) == (1, 3)]
    assert trials == [0, 1]  # the repeat is a new random stream
    assert [e["action"] for e in a.log if (e["generation"], e["index"]) == (1, 4)] == ["skip"]
    replaced = [e for e in a.log if e["generation"] == 0 and e["trial"] > 0]
    assert replaced, "seed candidates below the threshold were replaced and evaluated anew"
    assert all(h["best_fitness"] > 0.6 for h in a.history[:1])


KILLED_RUN = textwrap.dedent(
    """
    import sys
    from cosim.learning.evolution import EvolutionSettings, GeneSpace, evolve
    from cosim.learning.evaluation import DaskEngine, ToyTask

    if __name__ == "__main__":
        space = GeneSpace(("a", "b", "c"), (0.0, 0.0, 0.0), (1.0, 1.0, 1.0))
        s = EvolutionSettings(population=6, elites=1, generations=3, seed=5)
        with DaskEngine(workers=2) as engine:
            evolve(ToyTask(noise=0.05, target=0.7, sleep=0.4), space, s, sys.argv[1],
                   engine=engine)
    """
)


def test_killed_distributed_evolution_resumes_on_other_workers_to_the_same_result(tmp_path):
    slow = ToyTask(noise=0.05, target=0.7, sleep=0.4)
    whole = evolve(slow, SPACE, SETTINGS, engine=SerialEngine())
    script = tmp_path / "run.py"
    script.write_text(KILLED_RUN)
    ckpt = tmp_path / "ckpt.json"
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    log = (tmp_path / "run.log").open("w")
    proc = subprocess.Popen(
        [sys.executable, str(script), str(ckpt)],
        env=env,
        start_new_session=True,
        stdout=log,
        stderr=subprocess.STDOUT,
    )
    state = None
    try:
        deadline = time.time() + 120
        while time.time() < deadline and proc.poll() is None:
            if ckpt.exists():
                try:
                    state = json.loads(ckpt.read_text())
                except json.JSONDecodeError:
                    state = None
                # stop in the middle of the second generation's batch
                if state and state["generation"] == 1 and len(state["batch"]["records"]) >= 1:
                    break
            time.sleep(0.05)
    finally:
        try:
            os.killpg(proc.pid, signal.SIGKILL)  # the driver, its scheduler and workers
        except ProcessLookupError:
            pass
        proc.wait()
        log.close()
    out = (tmp_path / "run.log").read_text()[-3000:]
    assert state is not None and state["generation"] == 1, f"not caught mid-batch:\n{out}"
    state = json.loads(ckpt.read_text())
    partial = len(state["batch"]["records"])
    assert 1 <= partial < 5
    with ProcessEngine(workers=1) as engine:
        resumed = evolve(slow, SPACE, SETTINGS, ckpt, engine=engine)
    assert _history(resumed) == _history(whole)
    assert resumed.evaluations == whole.evaluations
    # only the unfinished candidates of the interrupted batch were evaluated again
    assert len(resumed.log) == whole.evaluations - 6
    assert sum(e["from_checkpoint"] for e in resumed.log) == partial
