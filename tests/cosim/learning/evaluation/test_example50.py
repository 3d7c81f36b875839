"""Example 50 evolves the compiled sine controller on the engine; same run on every engine."""

from __future__ import annotations

from cosim.learning.evaluation import ProcessEngine


def test_example50_short_on_two_processes_equals_serial(tmp_path, load_example):
    ex = load_example("50_evolution_ybot_sine.py")
    serial = ex.run(tmp_path / "serial", short=True)
    with ProcessEngine(workers=2, timeout=180.0) as engine:
        parallel = ex.run(tmp_path / "process", short=True, engine=engine)
    assert serial["evaluations"] == parallel["evaluations"] == 4 + 3
    assert parallel["history"] == serial["history"]
    assert parallel["best_genome"] == serial["best_genome"]
    assert len(serial["best_genome"]) == 13 and "f" in serial["best_genome"]
    assert parallel["engine"].startswith("process engine, 2 worker")
    for f in ("evolution.png", "evolution_history.csv", "evolution.json"):
        assert (tmp_path / "process" / f).stat().st_size > 100
