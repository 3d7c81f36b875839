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
):
    """Outputs ``theta_i``, amplitudes ``r_i``, offsets ``x_i`` and ``phi_{i+1} - phi_i``.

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

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt

    s = net.split_state(states)
    theta = s["x"] + s["r"] * np.cos(s["phi"])
    fig, axes = plt.subplots(4, 1, figsize=(8, 9), sharex=True)
    axes[0].plot(t, theta, lw=0.9)
    axes[0].set_ylabel("theta (rad)")
    axes[1].plot(t, s["r"], lw=0.9)
    axes[1].set_ylabel("r (rad)")
    axes[2].plot(t, s["x"], lw=0.9)
    axes[2].set_ylabel("x (rad)")
    axes[3].plot(t, wrap(np.diff(s["phi"], axis=1)), ".", ms=0.8)
    axes[3].set_ylabel("phi_i+1 - phi_i (rad)")
    axes[3].set_ylim(-np.pi, np.pi)
    axes[3].set_xlabel("time (s)")
    for ax in axes:
        for te, _label in events:
            ax.axvline(te, color="k", ls=":", lw=0.8)
        ax.grid(alpha=0.3)
    for te, label in events:
        axes[0].annotate(
            label, (te, 1.0), xycoords=("data", "axes fraction"), fontsize=7, va="bottom", ha="left"
        )
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return fig
