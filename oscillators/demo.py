"""A command-line look at a CPG: ``python -m oscillators [--graph chain|ring|star] [-n 5] ...``.

Builds the network, compiles it, runs it and prints period, amplitudes, offsets, phase lags
against the desired ones, the pattern it locked to (see :mod:`oscillators.analysis.patterns`)
and the cycles to converge (paper Fig. 8 measure); ``--plot FILE.png`` writes the paper's
four-panel figure.

Start (``--start``): ``near`` (default) draws the phases within +-0.5 rad of the wanted
pattern, amplitudes and offsets at random, from ``--seed``, so that multistable networks
(rings of five and more) reach the wanted pattern; ``random`` draws every phase uniformly in
[0, 2 pi) (paper Fig. 4), which on such rings often locks to another pattern: the run then
prints a warning.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

import numpy as np

from .analysis import (
    cycles_to_converge,
    desired_phases,
    locked_pattern,
    phase_differences,
    phases_from_states,
    steady_state,
)
from .cpg import CpgNetwork
from .errors import OscillatorError
from .graph import chain, ring, star

__all__ = ["main"]


def _parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="python -m oscillators", description=__doc__.splitlines()[0])
    ap.add_argument("--graph", choices=("chain", "ring", "star"), default="chain")
    ap.add_argument("-n", type=int, default=5, help="oscillators (star: leaves + 1)")
    ap.add_argument("--omega", type=float, default=np.pi / 2, help="rad/s (default pi/2)")
    ap.add_argument("--amplitude", type=float, default=0.5, help="R, rad")
    ap.add_argument("--offset", type=float, default=0.0, help="X, rad")
    ap.add_argument("--weight", type=float, default=5.0, help="w_ij, 1/s")
    ap.add_argument("--bias", type=float, default=None, help="varphi_ij, rad (default 2 pi/n)")
    ap.add_argument("--gain", type=float, default=20.0, help="a_r = a_x, 1/s")
    ap.add_argument("--seconds", type=float, default=20.0)
    ap.add_argument("--dt", type=float, default=0.01, help="s")
    ap.add_argument("--method", choices=("euler", "rk4"), default="euler")
    ap.add_argument("--seed", type=int, default=0, help="random start (>= 0)")
    ap.add_argument(
        "--start",
        choices=("near", "random"),
        default="near",
        help="near the wanted phase pattern (default) or uniformly random phases",
    )
    ap.add_argument("--plot", default=None, help="write the four-panel PNG here")
    return ap


def main(argv: Sequence[str] | None = None) -> int:
    """Run the demo; returns the process exit code."""
    a = _parser().parse_args(argv)
    try:
        return _run(a)
    except OscillatorError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2


#: Largest state history the demo keeps (bytes): 1 GiB.
MAX_HISTORY_BYTES = 1 << 30


def _check(a: argparse.Namespace) -> None:
    smallest = {"chain": 2, "ring": 3, "star": 2}[a.graph]
    if a.n < smallest:
        raise OscillatorError(f"-n {a.n}: a {a.graph} needs at least {smallest} oscillators")
    if a.seed < 0:
        raise OscillatorError(f"--seed {a.seed}: a seed must be >= 0")
    for name, v in (("--seconds", a.seconds), ("--dt", a.dt)):
        if not (np.isfinite(v) and v > 0):
            raise OscillatorError(f"{name} {v}: must be a finite number > 0")
    for name, v in (("--omega", a.omega), ("--amplitude", a.amplitude), ("--offset", a.offset),
                    ("--weight", a.weight)):
        if not np.isfinite(v):
            raise OscillatorError(f"{name} {v}: must be finite")
    steps = a.seconds / a.dt
    need = (steps + 1) * 5 * a.n * 8 * 2  # states and outputs, float64
    if need > MAX_HISTORY_BYTES:
        raise OscillatorError(
            f"--seconds {a.seconds:g} at --dt {a.dt:g} for {a.n} oscillators would keep "
            f"{need / 2**30:.3g} GiB of history (limit {MAX_HISTORY_BYTES / 2**30:g} GiB); "
            f"shorten the run or raise --dt"
        )


def _run(a: argparse.Namespace) -> int:
    _check(a)
    bias = 2 * np.pi / a.n if a.bias is None else a.bias
    if a.graph == "chain":
        g = chain(a.n, a.weight, bias)
    elif a.graph == "ring":
        g = ring(a.n, a.weight, None if a.bias is None else bias)
    else:
        g = star(a.n - 1, a.weight, bias)
    net = CpgNetwork(g)
    p = net.parameters(a.omega, a.amplitude, a.offset, a_r=a.gain, a_x=a.gain)
    sim = net.simulator(dt=a.dt, method=a.method)
    rng = np.random.default_rng(a.seed)
    x0 = net.random_state(rng)
    if a.start == "near":
        phi = desired_phases(net, p) + rng.uniform(-0.5, 0.5, net.n)
        x0[0::5] = phi  # state layout: phi, r, dr, x, dx per oscillator
    tr = sim.run(
        x0,
        p,
        int(round(a.seconds / a.dt)),
        states=True,
    )
    s = net.split_state(tr.y)
    theta = s["x"] + s["r"] * np.cos(s["phi"])
    ph = phases_from_states(tr.t, s["phi"])
    pairs = [(g.index(c.i), g.index(c.j)) for c in g.couplings]
    desired = net.desired_phase_differences(p)
    lock = phase_differences(ph, pairs, desired)
    conv = cycles_to_converge(ph, pairs, desired, a.omega / (2 * np.pi))
    ss = steady_state(tr.t, theta)
    print(f"{a.graph} of {net.n} oscillators, {a.method} dt = {a.dt} s, {a.seconds} s simulated")
    print(f"period {ss.period:.4f} s ({ss.frequency:.4f} Hz); steady from t = {ss.t_steady:.2f} s")
    print("amplitude (rad):", np.round(ss.amplitude, 4).tolist())
    print("offset (rad):   ", np.round(ss.offset, 4).tolist())
    for (i, j), m, d, sd in zip(pairs, lock.mean, desired, lock.circular_sd, strict=True):
        print(
            f"  phi_{g.nodes[j]} - phi_{g.nodes[i]}: {m:+.4f} rad (desired {d:+.4f}, "
            f"circular SD {abs(sd):.1e})"
        )
    print(f"cycles to converge within 0.1 rad: {conv.cycles:.2f}")
    pattern = locked_pattern(lock, desired)
    print(f"pattern: {pattern.describe()}")
    if a.plot:
        import matplotlib

        matplotlib.use("Agg")
        import loco_io

        from .analysis import plot_cpg_run

        fig = plot_cpg_run(
            net, tr.t, tr.y, title=f"{a.graph}, N = {net.n}, {a.start} start, seed {a.seed}",
            pairs=pairs, desired=desired,
        )
        loco_io.save_figure(fig, a.plot, dpi=120)
        print(f"wrote {a.plot}")
    return 0
