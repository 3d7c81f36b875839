"""The runner's public state snapshot: what co-simulation components save and restore."""

import numpy as np


def test_get_and_set_state_resume_a_run_exactly(controllers):
    c = controllers["cpg"]
    inst = c.make_instance()
    inst.run_open_loop(50)
    snap = inst.get_state()
    after = inst.run_open_loop(30).copy()
    t_after = inst.time
    # the snapshot is a copy: stepping on does not change it
    assert not np.array_equal(snap[0], inst.state)
    inst.set_parameters(np.array(c.layout.defaults()) * 0.5)
    inst.set_state(snap)
    assert inst.n_steps == 50 and inst.time == snap[1] * 1e-9
    np.testing.assert_array_equal(inst.run_open_loop(30), after)
    assert inst.time == t_after
