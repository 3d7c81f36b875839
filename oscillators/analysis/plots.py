"""The paper's four-panel figure of a CPG run (Figs. 4, 6, 7): theta, r, x and phase differences."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ..cpg import CpgNetwork
from .phase import wrap

__all__ = ["plot_cpg_run"]


def plot_cpg_run(
    net: CpgNetwork,
    t: np.ndarray,
    states: np.ndarray,
    events: Sequence[tuple[float, str]] = (),
    title: str = "",
    pairs: Sequence[tuple[int, int]] | None = None,
    desired: Sequence[float] | None = None,
):
    """Outputs ``theta_i``, amplitudes ``r_i``, offsets ``x_i`` and phase differences.

    Parameters
    ----------
    net
        The network (for the state layout).
    t
        Times (s).
    states
        Full states per time, shape ``(len(t), 5 N)``.
    events
        ``(time, label)`` pairs drawn as vertical lines (perturbations, parameter changes).
    title
        Figure title.
    pairs, desired
        Pairs ``(i, j)`` whose ``phi_j - phi_i`` the last panel shows (default neighbours
        ``(i, i + 1)``) and their desired values (rad), drawn dashed.

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt

    s = net.split_state(states)
    theta = s["x"] + s["r"] * np.cos(s["phi"])
    names = net.graph.nodes
    if pairs is None:
        pairs = [(k, k + 1) for k in range(net.n - 1)]
    pairs = [(int(i), int(j)) for i, j in pairs]
    fig, axes = plt.subplots(4, 1, figsize=(9, 9), sharex=True)
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for k, nm in enumerate(names):
        c = colours[k % len(colours)]
        axes[0].plot(t, theta[:, k], lw=0.9, color=c, label=nm)
        axes[1].plot(t, s["r"][:, k], lw=0.9, color=c, label=nm)
        axes[2].plot(t, s["x"][:, k], lw=0.9, color=c, label=nm)
    for k, (i, j) in enumerate(pairs):
        c = colours[k % len(colours)]
        axes[3].plot(
            t, wrap(s["phi"][:, j] - s["phi"][:, i]), ".", ms=0.8, color=c,
            label=f"{names[j]} - {names[i]}",
        )
        if desired is not None:
            axes[3].axhline(desired[k], color=c, ls="--", lw=0.8)
    axes[0].set(ylabel="theta (rad)", title="Outputs theta_i")
    axes[1].set(ylabel="r (rad)", title="Amplitudes r_i")
    axes[2].set(ylabel="x (rad)", title="Offsets x_i")
    axes[3].set(
        ylabel="phase difference (rad)",
        title="Phase differences phi_j - phi_i" + (" (dashed: desired)" if desired is not None
                                                   else ""),
        ylim=(-np.pi, np.pi),
        xlabel="time (s)",
    )
    for ax in axes:
        for te, _label in events:
            ax.axvline(te, color="k", ls=":", lw=0.8)
        ax.grid(alpha=0.3)
    for ax in (axes[0], axes[3]):  # legends beside the data, never on it
        leg = ax.legend(
            loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize="small", frameon=False,
            markerscale=8,
        )
        leg.set_title("oscillator" if ax is axes[0] else "pair", prop={"size": "small"})
    for te, label in events:
        axes[0].annotate(
            label, (te, 1.0), xycoords=("data", "axes fraction"), fontsize=7, va="bottom", ha="left"
        )
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return fig
