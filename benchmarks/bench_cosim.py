"""Co-simulation master overhead, compiled controller call cost and link throughput.

Every figure is measured in this run. Prints ``BENCH <name> <value>`` lines:

* ``cosim_overhead_pct``        (time through the master - time of a hand-written loop) /
  wall time through the master, in %, for the Y-bot with its distributed CPG (4 compiled
  oscillators, 8 links, a mux and the Exudyn plant, 10 ms steps, the signals of
  ``python -m cosim.run`` recorded in both, its metrics observed by the master); target <= 5 %
* ``cosim_overhead_us_per_step`` the same difference per 10 ms macro step (us)
* ``cosim_ybot_rtf`` / ``direct_ybot_rtf``  real-time factors (wall) of the two loops
* ``cpg_module_buffer_call_us`` one compiled oscillator step from Python through
  ``Function.buffer()`` (:class:`oscillators.BufferedCall`); target <= ~1 us
* ``cpg_module_plain_call_us``  the same step as a plain ``Function`` call (for comparison)
* ``cpg_module_do_step_us``     the step through ``Component.do_step`` (contract bookkeeping)
* ``ring100_messages_per_s``    messages moved per wall second over the 200 links of a
  100-module distributed CPG ring (every link: 10 ms period, 20 ms delay, 5 % loss, hold)
* ``ring100_rtf``               real-time factor of that ring

The plant takes the same steps in both loops, but its time varies by several % from run to
run on the shared 2-core machine, more than the difference sought. So both loops also time
the plant's calls, and the overhead is the difference of the time spent *outside* the plant
(best of the interleaved repeats), relative to the master's total wall time; the plain
difference of total wall times is printed as a comment alongside.

The plant advances in place: :class:`cosim.RobotPlant` writes the set-points and continues
the same Exudyn solver every macro step (``RobotSim.advance``); the hand-written loop does the
same calls, so the difference is the master (links, scheduling, recording, contract). The two
loops are checked to produce the same joint trajectory bit for bit.

Usage: ``python benchmarks/bench_cosim.py [--quick]`` (quick: < 1 min).
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from cosim import LinkSettings, Master, distributed_cpg
from cosim.adapters.cpg import module_step_function
from cosim.experiment import RunConfig, build_master
from oscillators import BufferedCall, CpgNetwork, ring


def through_master(duration: float) -> tuple[float, float, np.ndarray, int]:
    """Wall time (s), the plant's share of it (s), joint angles (rad), macro steps."""
    m, _info = build_master(RunConfig(morphology="ybot", duration=duration))
    m.initialize()
    plant = m.components["plant"]
    t0 = time.perf_counter()
    res = m.run(duration)
    wall = time.perf_counter() - t0
    q = res["plant.q"][1]
    m.close()
    return wall, plant.wall_time, q, len(q) - 1


def direct_loop(duration: float) -> tuple[float, float, np.ndarray]:
    """The same experiment stepped by hand: modules (Jacobi), set-points, plant, records.

    Returns wall time (s), the plant's share (s: set-points, advance, reading the outputs,
    the same calls as :class:`cosim.RobotPlant`) and the joint angles (rad).
    """
    m, info = build_master(RunConfig(morphology="ybot", duration=duration))
    m.initialize()  # resets the components exactly as a master run would
    names = info["modules"]
    mods = [m.components[n] for n in names]
    sim = m.components["plant"].sim
    index = {n: k for k, n in enumerate(names)}
    h = mods[0].step
    calls = []
    for mod in mods:
        bc = mod._call
        ins = [(index[nb], 5 + 2 * j, 6 + 2 * j) for j, nb in enumerate(mod.neighbours)]
        calls.append((bc, bc.inputs[0], bc.inputs[1], bc.outputs[0], bc.outputs[1], ins))
        bc.inputs[2][0] = h
    pr = np.array([[mod.x0[0], mod.x0[1]] for mod in mods])
    theta = np.array([mod.y["theta"][0] for mod in mods])
    rec_q, rec_pos, rec_pr, rec_theta = [sim.joint_positions().copy()], [], [], []
    rec_pos.append(sim.marker_pose()[1].copy())
    n_steps = round(duration / h)
    clock = time.perf_counter
    in_plant = 0.0
    t0 = clock()
    for _ in range(n_steps):
        p0 = clock()
        sim.set_targets(theta)  # set-points valid at t drive the plant over [t, t + h]
        sim.advance(h)
        q = sim.joint_positions()
        rel, pos = sim.marker_pose()
        heading, upright = np.arctan2(rel[1, 0], rel[0, 0]), rel[2, 2] > 0
        in_plant += clock() - p0
        rec_q.append(q.copy())
        rec_pos.append((pos.copy(), heading, upright))
        old = pr.copy()  # Jacobi: every module sees its neighbours' (phi, r) at t
        for k, (bc, s_in, p, s_out, th, ins) in enumerate(calls):
            for j, i_phi, i_r in ins:
                p[i_phi] = old[j, 0]
                p[i_r] = old[j, 1]
            bc()
            s_in[:] = s_out
            pr[k] = s_out[:2]
            theta[k] = th[0]
        rec_pr.append(pr.copy())
        rec_theta.append(theta.copy())
    wall = clock() - t0
    m.close()
    return wall, in_plant, np.array(rec_q)


def overhead(duration: float, repeats: int) -> dict[str, float]:
    """Best-of-``repeats`` (interleaved) time outside the plant in both loops, and the overhead.

    The plant (Exudyn) takes the same steps in both loops but its time varies by several %
    between runs on a shared machine, more than the difference sought; so the overhead is
    the difference of the time spent *outside* the plant's calls, relative to the master's
    total wall time.
    """
    rm, rd = [], []
    for _ in range(repeats):
        wall, in_plant, q_master, n = through_master(duration)
        rm.append((wall - in_plant, wall))
        wall, in_plant, q_direct = direct_loop(duration)
        rd.append((wall - in_plant, wall))
    same = np.array_equal(q_master, q_direct)
    if not same:
        diff = float(np.max(np.abs(q_master - q_direct)))
        print(f"# WARNING: master and direct joint trajectories differ by up to {diff:.3g} rad")
    outside_m, outside_d = min(r[0] for r in rm), min(r[0] for r in rd)
    wall_m = min(r[1] for r in rm)
    wall_d = min(r[1] for r in rd)
    return {
        "pct": 100 * (outside_m - outside_d) / wall_m,
        "wall_pct": 100 * (wall_m - wall_d) / wall_m,
        "us_per_step": 1e6 * (outside_m - outside_d) / n,
        "outside_master_us": 1e6 * outside_m / n,
        "outside_direct_us": 1e6 * outside_d / n,
        "rtf_master": duration / wall_m,
        "rtf_direct": duration / wall_d,
        "identical": same,
    }


def controller_call(n: int) -> dict[str, float]:
    """Per-step cost of one compiled oscillator (2 neighbours), three ways (us)."""
    f = module_step_function(2)
    bc = BufferedCall(f)
    bc.inputs[0][:] = [0.1, 0.5, 0.0, 0.0, 0.0]
    bc.inputs[1][:5] = [np.pi / 2, 0.5, 0.0, 20.0, 20.0]
    bc.inputs[2][0] = 0.01
    buffered = min(bc.timeit(n) for _ in range(3))
    s, p = np.array(bc.inputs[0]), np.array(bc.inputs[1])
    t0 = time.perf_counter()
    for _ in range(n // 20):
        f(s, p, 0.01)
    plain = (time.perf_counter() - t0) / (n // 20)
    net = CpgNetwork(ring(3, 5.0, 2 * np.pi / 3))
    d = distributed_cpg(net, net.parameters(), net.random_state(np.random.default_rng(0)))
    mod = d.modules[0]
    t0 = time.perf_counter()
    for k in range(n):
        mod.do_step(k * 0.01, 0.01)
    do_step = (time.perf_counter() - t0) / n
    return {"buffer": 1e6 * buffered, "plain": 1e6 * plain, "do_step": 1e6 * do_step}


def ring100(duration: float) -> dict[str, float]:
    """Messages per wall second over the links of a 100-module distributed CPG ring."""
    net = CpgNetwork(ring(100, 5.0, 2 * np.pi / 100))
    x0 = net.random_state(np.random.default_rng(1))
    link = LinkSettings(period="10ms", delay="20ms", loss=0.05, policy="hold")
    d = distributed_cpg(net, net.parameters(), x0, link=link)
    m = Master(tick="10ms", seed=0)
    d.add_to(m)
    m.initialize()
    t0 = time.perf_counter()
    res = m.run(duration)
    wall = time.perf_counter() - t0
    tot = res.link_totals()
    return {
        "links": len(res.links),
        "sent": tot["sent"],
        "rate": tot["sent"] / wall,
        "rtf": duration / wall,
        "loss": tot["loss_ratio"],
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="short runs (< 1 min)")
    args = ap.parse_args()
    dur, rep = (3.0, 2) if args.quick else (10.0, 3)
    module_step_function(2)  # compile (or load from the cache) before timing anything
    ov = overhead(dur, rep)
    print(f"# Y-bot {dur:g} s, best of {rep}: trajectories identical: {ov['identical']}")
    print(
        f"# per 10 ms step outside the plant: master {ov['outside_master_us']:.0f} us, "
        f"hand-written loop {ov['outside_direct_us']:.0f} us"
    )
    print(f"BENCH cosim_overhead_pct {ov['pct']:.2f}")
    print(f"# from total wall times instead: {ov['wall_pct']:.2f} % (noisy: plant time varies)")
    print(f"BENCH cosim_overhead_us_per_step {ov['us_per_step']:.1f}")
    print(f"BENCH cosim_ybot_rtf {ov['rtf_master']:.2f}")
    print(f"BENCH direct_ybot_rtf {ov['rtf_direct']:.2f}", flush=True)
    cc = controller_call(20_000 if args.quick else 200_000)
    print(f"BENCH cpg_module_buffer_call_us {cc['buffer']:.3f}")
    print(f"BENCH cpg_module_plain_call_us {cc['plain']:.2f}")
    print(f"BENCH cpg_module_do_step_us {cc['do_step']:.2f}", flush=True)
    r = ring100(5.0 if args.quick else 30.0)
    print(f"# ring100: {r['links']} links, {r['sent']} messages, loss {100 * r['loss']:.1f} %")
    print(f"BENCH ring100_messages_per_s {r['rate']:.0f}")
    print(f"BENCH ring100_rtf {r['rtf']:.2f}")


if __name__ == "__main__":
    main()
