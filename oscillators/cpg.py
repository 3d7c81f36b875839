"""The CPG of amplitude-controlled phase oscillators as CasADi expressions (paper eqs. 1-4).

For oscillator ``i`` with neighbours ``j``::

    dphi_i/dt = omega_i + sum_j w_ij r_j sin(phi_j - phi_i - varphi_ij)
    d2r_i/dt2 = a_r (a_r/4 (R_i - r_i) - dr_i/dt)
    d2x_i/dt2 = a_x (a_x/4 (X_i - x_i) - dx_i/dt)
    theta_i   = x_i + r_i cos(phi_i)

One oscillator is written once as a CasADi function and mapped over the network, with the
neighbours' states gathered by index; for small networks the map is expanded to a flat SX
expression (fastest code), for large ones it stays a loop (fast to compile). Both are the
same expression.

State layout (``5 N`` values, oscillator-major): ``[phi_0, r_0, dr_0, x_0, dx_0, phi_1, ...]``
(rad, rad, rad/s, rad, rad/s). Parameter vector layout (see :meth:`CpgNetwork.parameters`):
``[omega (N), R (N), X (N), a_r, a_x, w (E), varphi (E)]`` with ``E`` directed terms in the
order of :meth:`CouplingGraph.directed`.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import casadi as ca
import numpy as np

from ._checks import finite_vector
from .compile import CompileOptions
from .errors import ParameterError
from .graph import CouplingGraph
from .integrate import FLUSH_BELOW, Simulator

__all__ = ["STATE_NAMES", "CpgNetwork", "euler_step_shared", "oscillator_function"]

STATE_NAMES = ("phi", "r", "dr", "x", "dx")
_FLAT_LIMIT = 64  # networks up to this many oscillators are expanded to flat SX


def oscillator_function(n_neighbours: int) -> ca.Function:
    """Right-hand side of one oscillator with ``n_neighbours`` incoming couplings.

    Inputs: ``s`` (5: phi, r, dr, x, dx), ``q`` (3: omega rad/s, R rad, X rad), ``gains``
    (2: a_r, a_x 1/s), ``phi_n``, ``r_n`` (neighbours' phases and amplitudes, rad),
    ``w`` (weights, 1/s), ``bias`` (varphi_ij, rad), each of length ``n_neighbours``.
    Output: ``ds`` (5), the time derivative of ``s``. Unused neighbour slots take ``w = 0``.
    This is also the model of one module's oscillator in a distributed CPG.
    """
    k = int(n_neighbours)
    s = ca.SX.sym("s", 5)
    q = ca.SX.sym("q", 3)
    gains = ca.SX.sym("gains", 2)
    phi_n, r_n = ca.SX.sym("phi_n", k), ca.SX.sym("r_n", k)
    w, bias = ca.SX.sym("w", k), ca.SX.sym("bias", k)
    phi, r, dr, x, dx = (s[m] for m in range(5))
    omega, amp, off = q[0], q[1], q[2]
    a_r, a_x = gains[0], gains[1]
    # dphi = omega + sum_j w_ij r_j sin(phi_j - phi_i - varphi_ij)
    dphi = omega + (ca.sum1(w * r_n * ca.sin(phi_n - phi - bias)) if k else 0)
    # ddr = a_r (a_r/4 (R - r) - dr);  ddx = a_x (a_x/4 (X - x) - dx)
    ddr = a_r * (a_r / 4 * (amp - r) - dr)
    ddx = a_x * (a_x / 4 * (off - x) - dx)
    ds = ca.vertcat(dphi, dr, ddr, dx, ddx)
    return ca.Function(
        f"cpg_osc_k{k}",
        [s, q, gains, phi_n, r_n, w, bias],
        [ds],
        ["s", "q", "gains", "phi_n", "r_n", "w", "bias"],
        ["ds"],
    )


@dataclass(frozen=True)
class _Layout:
    n: int
    n_edges: int

    @property
    def n_params(self) -> int:
        return 3 * self.n + 2 + 2 * self.n_edges


class CpgNetwork:
    """Symbolic CPG on a fixed coupling topology; weights and biases stay run-time parameters.

    Parameters
    ----------
    graph
        Topology and default weights/biases (see :mod:`oscillators.graph`). Every bias must
        be set (use :func:`~oscillators.graph.resolve_biases` first).
    flat
        Expand the mapped oscillator into one flat SX expression. ``None`` chooses by size
        (flat up to 64 oscillators).
    """

    def __init__(self, graph: CouplingGraph, flat: bool | None = None) -> None:
        self.graph = graph
        self._directed = graph.directed()
        n, e = graph.n, len(self._directed)
        self.layout = _Layout(n, e)
        self.flat = n <= _FLAT_LIMIT if flat is None else bool(flat)
        incoming: list[list[int]] = [[] for _ in range(n)]
        for k, (i, _j, _w, _b) in enumerate(self._directed):
            incoming[i].append(k)
        self.max_in = max((len(v) for v in incoming), default=0)
        kk = self.max_in
        # Gather tables (K x N): neighbour index (self for padding) and edge index (E = 0-pad).
        self._nbr = np.array(
            [
                [self._directed[v[m]][1] if m < len(v) else i for i, v in enumerate(incoming)]
                for m in range(kk)
            ],
            dtype=int,
        ).reshape(kk, n)
        self._edge = np.array(
            [[v[m] if m < len(v) else e for v in incoming] for m in range(kk)], dtype=int
        ).reshape(kk, n)
        self.ode = self._build_ode()

    # ------------------------------------------------------------------ symbolic model
    def _build_ode(self) -> ca.Function:
        n, e, kk = self.layout.n, self.layout.n_edges, self.max_in
        x = ca.MX.sym("x", 5 * n)
        p = ca.MX.sym("p", self.layout.n_params)
        s = ca.reshape(x, 5, n)
        q = ca.reshape(p[: 3 * n], n, 3).T
        gains = p[3 * n : 3 * n + 2]
        w_ext = ca.vertcat(p[3 * n + 2 : 3 * n + 2 + e], 0)
        b_ext = ca.vertcat(p[3 * n + 2 + e :], 0)
        osc = oscillator_function(kk)
        if kk:
            phi_n = s[0, :][ca.DM(self._nbr)]
            r_n = s[1, :][ca.DM(self._nbr)]
            w = w_ext[ca.DM(self._edge)]
            b = b_ext[ca.DM(self._edge)]
        else:
            phi_n = r_n = w = b = ca.MX(0, n)
        mapped = osc.map(n, "serial") if n > 1 else osc
        ds = mapped(s, q, ca.repmat(gains, 1, n), phi_n, r_n, w, b)
        f = ca.Function("cpg_ode", [x, p], [ca.vec(ds)], ["x", "p"], ["dx"])
        return f.expand() if self.flat else f

    def output_function(self) -> ca.Function:
        """``theta = x + r cos(phi)`` for every oscillator (rad), from the state.

        Flat SX for small networks, one oscillator mapped over the network for large ones.
        """
        n = self.layout.n
        s = ca.SX.sym("s", 5)
        one = ca.Function("cpg_theta1", [s], [s[3] + s[1] * ca.cos(s[0])])
        x = ca.MX.sym("x", 5 * n)
        theta = one.map(n, "serial")(ca.reshape(x, 5, n)).T if n > 1 else one(x)
        f = ca.Function("cpg_theta", [x], [theta], ["x"], ["theta"])
        return f.expand() if self.flat else f

    def simulator(
        self,
        dt: float = 0.01,
        method: str = "euler",
        chunk: int = 100,
        options: CompileOptions | None = None,
    ) -> Simulator:
        """Compiled fixed-step simulator of this network with ``theta`` as output.

        Parameters
        ----------
        dt
            Step (s), 0.01 in the paper.
        method
            ``"euler"`` (the paper's) or ``"rk4"``.
        chunk
            Steps per compiled block.
        options
            Compiler settings.
        """
        return Simulator(self.ode, self.output_function(), dt, method, chunk, options)

    def sweep(
        self,
        params: np.ndarray,
        x0: np.ndarray | None = None,
        duration: float = 20.0,
        dt: float = 0.01,
        method: str = "euler",
        tol: float = 0.1,
        sd_tol: float = 0.1,
        window: float = 0.5,
        options=None,
    ):
        """Simulate many parameter sets at once and return their phase-locking analysis.

        Parameters
        ----------
        params
            Parameter vectors, shape ``(M, n_params)`` (e.g. from :meth:`parameter_sets`).
        x0
            Initial state(s): ``(5 N,)`` shared, ``(M, 5 N)`` per set, ``None`` all zero.
        duration
            Simulated time (s), a multiple of ``dt``.
        dt
            Step (s).
        method
            ``"euler"`` (the paper's) or ``"rk4"``.
        tol
            Convergence tolerance on every lag (rad), as ``cycles_to_converge`` (0.1).
        sd_tol
            Largest circular SD (rad) over the window for ``phase_locked``.
        window
            Fraction of the record before the analysis window (0.5: the last half).
        options
            :class:`~oscillators.population.PopulationOptions` (math, threads, compiler).

        Returns
        -------
        oscillators.sweep.SweepResult
            Lags, their SD and error, convergence time and cycles, flags, per set.
        """
        from .sweep import run_sweep

        return run_sweep(self, params, x0, duration, dt, method, tol, sd_tol, window, options)

    def parameter_sets(self, count: int | None = None, **values) -> np.ndarray:
        """Parameter vectors of many sets, ``(M, n_params)``.

        Keywords as :meth:`parameters` (``omega``, ``amplitude``, ``offset``, ``a_r``,
        ``a_x``, ``weight``, ``biases``), each a scalar, one value per set ``(M,)``, one per
        node / coupling shared by every set, or ``(M, N)`` / ``(M, C)``; ``weight`` may
        differ per coupling here. See :func:`oscillators.sweep.parameter_sets`.
        """
        from .sweep import parameter_sets

        return parameter_sets(self, count, **values)

    # ------------------------------------------------------------------ parameters
    @property
    def n(self) -> int:
        """Number of oscillators."""
        return self.layout.n

    @property
    def n_params(self) -> int:
        """Length of the parameter vector."""
        return self.layout.n_params

    def parameters(
        self,
        omega: float | Sequence[float] | Mapping[str, float] = np.pi / 2,
        amplitude: float | Sequence[float] | Mapping[str, float] = 0.5,
        offset: float | Sequence[float] | Mapping[str, float] = 0.0,
        a_r: float = 20.0,
        a_x: float = 20.0,
        weight: float | None = None,
        biases: Sequence[float] | None = None,
    ) -> np.ndarray:
        """Validated parameter vector.

        Parameters
        ----------
        omega
            Intrinsic frequencies ``omega_i`` (rad/s): scalar, one per node, or ``{name: value}``.
        amplitude
            Desired amplitudes ``R_i`` (rad), >= 0.
        offset
            Desired offsets ``X_i`` (rad).
        a_r, a_x
            Convergence gains of amplitude and offset (1/s), > 0. The paper uses 20.
        weight
            Override every coupling weight (1/s); ``None`` keeps the graph's weights.
        biases
            One ``varphi_ij`` per coupling of the graph (rad, in coupling order; the reverse
            direction gets ``-varphi_ij``); ``None`` keeps the graph's biases. Loop
            consistency is the caller's business here (see ``resolve_biases``).
        """
        n = self.n
        om = self._per_node("omega", omega)
        amp = self._per_node("amplitude", amplitude)
        off = self._per_node("offset", offset)
        if np.any(amp < 0):
            raise ParameterError(f"amplitude R_i must be >= 0 (rad), got {amp.tolist()}")
        for name, g in (("a_r", a_r), ("a_x", a_x)):
            if not np.isfinite(g) or g <= 0:
                raise ParameterError(f"gain {name} must be finite and > 0 (1/s), got {g}")
        w = np.array([d[2] for d in self._directed], dtype=float)
        if weight is not None:
            if not np.isfinite(weight) or weight < 0:
                raise ParameterError(f"coupling weight must be finite and >= 0, got {weight}")
            w[:] = weight
        b = np.array([d[3] for d in self._directed], dtype=float)
        if biases is not None:
            b = self._directed_biases(biases)
        p = np.concatenate([om, amp, off, [a_r, a_x], w, b])
        assert p.size == self.n_params and n == om.size
        return p

    def _per_node(self, name: str, value: object) -> np.ndarray:
        n = self.n
        if isinstance(value, Mapping):
            out = np.full(n, np.nan)
            for key, v in value.items():
                out[self.graph.index(key)] = v
            missing = [self.graph.nodes[k] for k in range(n) if np.isnan(out[k])]
            if missing:
                raise ParameterError(f"{name}: no value for node(s) {missing}")
        else:
            arr = np.asarray(value, dtype=float)
            if arr.ndim == 0:
                out = np.full(n, float(arr))
            elif arr.shape == (n,):
                out = arr.astype(float).copy()
            else:
                raise ParameterError(
                    f"{name} must be a scalar or have shape ({n},) (one per oscillator), "
                    f"got shape {arr.shape}"
                )
        if not np.all(np.isfinite(out)):
            raise ParameterError(f"{name} must be finite, got {out.tolist()}")
        return out

    def _directed_biases(self, biases: Sequence[float]) -> np.ndarray:
        cs = self.graph.couplings
        arr = np.asarray(biases, dtype=float)
        if arr.shape != (len(cs),):
            raise ParameterError(
                f"biases must have one value per coupling, shape ({len(cs)},), got {arr.shape}"
            )
        if not np.all(np.isfinite(arr)):
            raise ParameterError(f"biases must be finite (rad), got {arr.tolist()}")
        out = []
        for c, b in zip(cs, arr, strict=True):
            out.append(b)
            if c.bidirectional:
                out.append(-b)
        return np.array(out)

    def check_parameters(self, p: np.ndarray, where: str = "parameter vector") -> np.ndarray:
        """Validate a parameter vector's shape and values; return it as a float array."""
        arr = finite_vector(p, self.n_params, where, f"for this {self.n}-oscillator network")
        n, e = self.n, self.layout.n_edges
        if np.any(arr[n : 2 * n] < 0):
            raise ParameterError(f"{where}: amplitudes R_i must be >= 0, got {arr[n : 2 * n]}")
        if np.any(arr[3 * n : 3 * n + 2] <= 0):
            raise ParameterError(
                f"{where}: gains a_r, a_x must be > 0, got {arr[3 * n : 3 * n + 2]}"
            )
        if np.any(arr[3 * n + 2 : 3 * n + 2 + e] < 0):
            raise ParameterError(f"{where}: coupling weights must be >= 0")
        return arr

    # ------------------------------------------------------------------ states
    def initial_state(
        self,
        phi: float | Sequence[float] = 0.0,
        r: float | Sequence[float] = 0.0,
        x: float | Sequence[float] = 0.0,
        dr: float | Sequence[float] = 0.0,
        dx: float | Sequence[float] = 0.0,
    ) -> np.ndarray:
        """State vector from per-oscillator values (rad, rad/s)."""
        values = (phi, r, dr, x, dx)
        cols = [self._per_node(nm, v) for nm, v in zip(STATE_NAMES, values, strict=True)]
        return np.column_stack(cols).ravel()

    def random_state(self, rng: np.random.Generator, spread: float = 1.0) -> np.ndarray:
        """Random initial state: phases uniform in [0, 2 pi), r and x in [-spread, spread]/2."""
        n = self.n
        return self.initial_state(
            phi=rng.uniform(0, 2 * np.pi, n),
            r=rng.uniform(0, spread, n),
            x=rng.uniform(-spread / 2, spread / 2, n),
        )

    def check_state(self, x0: np.ndarray, where: str = "initial state") -> np.ndarray:
        """Validate a state vector's shape and finiteness."""
        return finite_vector(x0, 5 * self.n, where, f"5 states x {self.n} oscillators")

    @staticmethod
    def split_state(states: np.ndarray) -> dict[str, np.ndarray]:
        """Split states of shape (..., 5 N) into ``{phi, r, dr, x, dx}`` arrays (..., N)."""
        st = np.asarray(states)
        return {nm: st[..., k::5] for k, nm in enumerate(STATE_NAMES)}

    def desired_phase_differences(self, p: np.ndarray) -> np.ndarray:
        """Desired ``phi_j - phi_i`` per coupling of the graph (rad), from a parameter vector."""
        b = np.asarray(p)[3 * self.n + 2 + self.layout.n_edges :]
        idx, k = [], 0
        for c in self.graph.couplings:
            idx.append(k)
            k += 2 if c.bidirectional else 1
        return b[idx]


def _couplings(net):
    """Per coupling: ``(i, j, forward directed index, reverse directed index or None)``."""
    out, k = [], 0
    for c in net.graph.couplings:
        rev = k + 1 if c.bidirectional else None
        out.append((net.graph.index(c.i), net.graph.index(c.j), k, rev))
        k += 2 if c.bidirectional else 1
    return out


def euler_step_shared(net: CpgNetwork, x: ca.SX, p: ca.SX, dt: ca.SX):
    """One Euler step of the network with one sine per bidirectional coupling.

    The reverse term's ``sin((phi_i - phi_j) - (-varphi))`` is exactly
    ``-sin((phi_j - phi_i) - varphi)`` in IEEE arithmetic (negation is exact, rounding is
    symmetric, ``sin`` is odd in libm and in :mod:`oscillators.simd_math`), so this step
    equals :func:`~oscillators.integrate.discrete_step` of :attr:`CpgNetwork.ode` bit for
    bit (same operation order, tested) at half the sines, whenever every reverse bias of
    ``p`` is exactly minus its forward bias (what :meth:`CpgNetwork.parameters` builds).
    Returns ``(x_next, u, sin u)`` with ``u_c = (phi_j - phi_i) - varphi_c`` of every
    coupling at the *input* state.
    """
    n, e = net.n, net.layout.n_edges
    phi, r, dr, xo, dx = (x[c::5] for c in range(5))
    om, amp, off = p[:n], p[n : 2 * n], p[2 * n : 3 * n]
    a_r, a_x = p[3 * n], p[3 * n + 1]
    w, b = p[3 * n + 2 : 3 * n + 2 + e], p[3 * n + 2 + e :]
    directed = net.graph.directed()
    sines: dict[int, ca.SX] = {}
    us, fwd = [], []
    for i, j, f, rv in _couplings(net):
        u = (phi[j] - phi[i]) - b[f]
        us.append(u)
        sv = ca.sin(u)
        fwd.append(sv)
        sines[f] = sv
        if rv is not None:
            sines[rv] = -sv
    terms: list[list[ca.SX]] = [[] for _ in range(n)]
    for m in range(net.max_in):
        for i in range(n):
            q = int(net._edge[m, i])
            if q < e:
                src = directed[q][1]
                terms[i].append((w[q] * r[src]) * sines[q])
    out = []
    for i in range(n):
        acc = None
        for t in terms[i]:
            acc = t if acc is None else acc + t
        dphi = om[i] if acc is None else om[i] + acc
        ddr = a_r * ((a_r / 4) * (amp[i] - r[i]) - dr[i])
        ddx = a_x * ((a_x / 4) * (off[i] - xo[i]) - dx[i])
        out += [
            phi[i] + dt * dphi,
            r[i] + dt * dr[i],
            dr[i] + dt * ddr,
            xo[i] + dt * dx[i],
            dx[i] + dt * ddx,
        ]
    xn = ca.vertcat(*out)
    xn = ca.if_else(ca.fabs(xn) < FLUSH_BELOW, 0, xn)
    return xn, us, fwd
