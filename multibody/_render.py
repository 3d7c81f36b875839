"""Headless rendering of a simulated robot: PNG frames, an animated GIF or an MP4 video.

The robot is drawn as its blocks (boxes and prisms) in a matplotlib 3-D projection from the
body poses captured while stepping; no OpenGL, no display. :func:`save_animation` is the one
writer of frame sequences (GIF through Pillow, MP4 through ffmpeg if installed, or a folder of
PNG files), usable by any caller that supplies a figure and a draw function.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

import loco_io
from multibody._gaits import SineGait, demo_gait
from multibody._morphology import Morphology
from multibody._settings import SimSettings
from multibody._sim import RobotSim
from multibody.errors import SettingsError

VIDEO_SUFFIXES = (".gif", ".mp4")


@dataclass(frozen=True)
class RenderSettings:
    """How a clip looks.

    Parameters
    ----------
    fps : int
        Frames per second of simulated time (and of playback: clips play in real time), 1/s.
    width, height : int
        Image size, pixels.
    elevation, azimuth : float
        Camera elevation and azimuth, deg.
    view_radius : float
        Smallest half width of the field of view around the robot's centroid, m (widened to
        fit the whole robot).
    trail : bool
        Draw the path of the marker point.
    """

    fps: int = 20
    width: int = 640
    height: int = 480
    elevation: float = 25.0
    azimuth: float = -60.0
    view_radius: float = 0.2
    trail: bool = True

    def __post_init__(self) -> None:
        if not (isinstance(self.fps, int) and 1 <= self.fps <= 100):
            raise SettingsError(f"RenderSettings.fps must be an int in 1..100, got {self.fps!r}")
        if not (self.width >= 32 and self.height >= 32):
            raise SettingsError(
                f"RenderSettings: image must be at least 32x32 px, got {self.width}x{self.height}"
            )
        if not self.view_radius > 0:
            raise SettingsError(f"RenderSettings.view_radius must be > 0 m, got {self.view_radius}")


def _block_faces(n_vertices: int, sides: int) -> list[list[int]]:
    """Vertex index lists of the faces of a box (sides 0) or of a regular prism."""
    if sides == 0:  # vertices ordered by (sx, sy, sz) in {-1, 1}^3, index 4 sx' + 2 sy' + sz'
        return [[0, 1, 3, 2], [4, 5, 7, 6], [0, 1, 5, 4], [2, 3, 7, 6], [0, 2, 6, 4], [1, 3, 7, 5]]
    n = n_vertices // 2  # vertices alternate bottom, top around the prism
    faces = [[2 * k, 2 * k + 1, 2 * ((k + 1) % n) + 1, 2 * ((k + 1) % n)] for k in range(n)]
    faces.append([2 * k for k in range(n)])
    faces.append([2 * k + 1 for k in range(n)])
    return faces


class Recording:
    """Body poses of a :class:`RobotSim` captured over time, and their rendering.

    A co-simulation master calls :meth:`capture` whenever it wants a frame (e.g. every 50 ms),
    then :meth:`save`. Capturing copies the poses only (a few microseconds per body).

    Parameters
    ----------
    sim : RobotSim
        The robot whose block geometry is recorded.
    """

    def __init__(self, sim: RobotSim) -> None:
        self.name = sim.morphology.name
        self._blocks = sim.block_geometry()
        self.times: list[float] = []
        self.poses: list[np.ndarray] = []  # (n_bodies, 4, 4) per frame
        self.markers: list[np.ndarray] = []

    def __len__(self) -> int:
        return len(self.times)

    def capture(self, sim: RobotSim) -> None:
        """Append the current poses of ``sim`` (same robot as at construction)."""
        if sim.morphology.name != self.name:
            raise SettingsError(
                f"Recording of {self.name!r} cannot capture robot {sim.morphology.name!r}"
            )
        self.times.append(sim.time)
        self.poses.append(sim.body_poses())
        self.markers.append(sim.marker_pose()[1].copy())

    def block_vertices(self, frame: int) -> list[np.ndarray]:
        """World coordinates of every block's vertices in frame ``frame``, m."""
        poses = self.poses[frame]
        return [v @ poses[b][:3, :3].T + poses[b][:3, 3] for b, v, _, _ in self._blocks]

    def save(self, path: str | Path, settings: RenderSettings | None = None) -> Path:
        """Render every captured frame to ``path``.

        Parameters
        ----------
        path : str or Path
            ``*.gif`` (Pillow) or ``*.mp4`` (needs ffmpeg) for a clip; any other path is a
            folder that receives ``frame_00000.png``, ...
        settings : RenderSettings, optional
            Camera, size and frame rate (the clip's playback rate).

        Returns
        -------
        Path
        """
        if not self.times:
            raise SettingsError(f"Recording of {self.name!r} has no frames; call capture() first")
        rs = settings or RenderSettings()
        fig, draw = self._scene(rs)
        return save_animation(fig, draw, len(self.times), path, rs.fps)

    def _scene(self, rs: RenderSettings) -> tuple[object, Callable[[int], None]]:
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure
        from mpl_toolkits.mplot3d.art3d import Poly3DCollection

        fig = Figure(figsize=(rs.width / 100, rs.height / 100), dpi=100)
        FigureCanvasAgg(fig)
        ax = fig.add_subplot(projection="3d")
        ax.view_init(elev=rs.elevation, azim=rs.azimuth)
        ax.set_box_aspect((1.0, 1.0, 0.5))
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
        for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
            axis.pane.fill = False
        markers = np.asarray(self.markers)
        # view centred on the robot's centroid, wide enough for the whole robot at the start
        centres = np.array(
            [np.vstack(self.block_vertices(k)).mean(axis=0) for k in range(len(self))]
        )
        v0 = np.vstack(self.block_vertices(0))
        r = max(
            rs.view_radius, 1.1 * float(np.linalg.norm(v0[:, :2] - centres[0, :2], axis=1).max())
        )
        lo, hi = centres[:, :2].min(axis=0) - 2 * r, centres[:, :2].max(axis=0) + 2 * r
        for x in np.arange(np.floor(lo[0] / 0.05) * 0.05, hi[0], 0.05):  # 5 cm ground grid
            ax.plot([x, x], [lo[1], hi[1]], [0.0, 0.0], color="0.6", lw=0.5)
        for y in np.arange(np.floor(lo[1] / 0.05) * 0.05, hi[1], 0.05):
            ax.plot([lo[0], hi[0]], [y, y], [0.0, 0.0], color="0.6", lw=0.5)
        faces = [_block_faces(len(v), sides) for _, v, sides, _ in self._blocks]
        colours = [np.asarray(c) for *_, c in self._blocks]
        poly = Poly3DCollection([], edgecolor="0.2", linewidth=0.5)
        ax.add_collection3d(poly)
        (trail,) = ax.plot([], [], [], color="tab:blue", lw=1.0)
        title = ax.set_title("")
        light = np.array([0.3, -0.4, 0.87])

        def draw(k: int) -> None:
            verts, shades = [], []
            for v, fs, c in zip(self.block_vertices(k), faces, colours, strict=True):
                centre = v.mean(axis=0)
                for f in fs:
                    quad = v[f]
                    n = np.cross(quad[1] - quad[0], quad[2] - quad[0])
                    n = n / (np.linalg.norm(n) + 1e-15)
                    if n @ (quad.mean(axis=0) - centre) < 0:
                        n = -n  # outward normal
                    verts.append(quad)
                    shades.append(np.clip(c * (0.45 + 0.55 * max(0.0, float(n @ light))), 0, 1))
            poly.set_verts(verts)
            poly.set_facecolor(shades)
            c = centres[k]
            ax.set(xlim=(c[0] - r, c[0] + r), ylim=(c[1] - r, c[1] + r), zlim=(0.0, r))
            if rs.trail:
                trail.set_data_3d(markers[: k + 1, 0], markers[: k + 1, 1], 0 * markers[: k + 1, 2])
            title.set_text(f"{self.name}   t = {self.times[k]:.2f} s")

        return fig, draw


def save_animation(
    fig: object, draw: Callable[[int], None], n_frames: int, path: str | Path, fps: int
) -> Path:
    """Write ``n_frames`` frames of a matplotlib figure, atomically.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure (an Agg canvas is attached if it has another one); the caller closes it.
    draw : callable
        ``draw(k)`` updates the figure to frame ``k`` (0 <= k < n_frames).
    n_frames : int
        Number of frames.
    path : str or Path
        ``*.gif`` (Pillow writer), ``*.mp4`` (ffmpeg writer, ffmpeg must be installed) or a
        folder for ``frame_00000.png``, ... (each PNG written atomically).
    fps : int
        Playback rate, frames per second.

    Returns
    -------
    Path
        The file or folder written.
    """
    from matplotlib import animation
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    path = Path(path)
    if n_frames < 1:
        raise SettingsError(f"save_animation({path}): need at least one frame, got {n_frames}")
    if not isinstance(fig.canvas, FigureCanvasAgg):
        FigureCanvasAgg(fig)
    suffix = path.suffix.lower()
    if suffix and suffix not in VIDEO_SUFFIXES and not path.is_dir():
        raise SettingsError(
            f"save_animation: unknown clip type {path.suffix!r} in {str(path)!r}; use one of "
            f"{VIDEO_SUFFIXES} or a folder name (no suffix) for PNG frames"
        )
    if suffix in VIDEO_SUFFIXES:
        if suffix == ".mp4" and not animation.FFMpegWriter.isAvailable():
            raise SettingsError(
                f"save_animation({str(path)!r}): MP4 needs ffmpeg on PATH, which is missing; "
                "write a .gif instead"
            )
        writer_cls = animation.PillowWriter if suffix == ".gif" else animation.FFMpegWriter
        path.parent.mkdir(parents=True, exist_ok=True)
        writer = writer_cls(fps=fps)
        with loco_io.atomic_path(path) as tmp, writer.saving(fig, str(tmp), dpi=fig.dpi):
            for k in range(n_frames):
                draw(k)
                writer.grab_frame()
        return path
    path.mkdir(parents=True, exist_ok=True)
    loco_io.clean_stale_temporaries(path)
    for k in range(n_frames):
        draw(k)
        loco_io.save_figure(fig, path / f"frame_{k:05d}.png", dpi=fig.dpi)
    return path


def render_clip(
    morph: Morphology,
    path: str | Path,
    duration: float = 3.0,
    gait: SineGait | None = None,
    settings: SimSettings | None = None,
    render: RenderSettings | None = None,
    macro_step: float = 0.01,
) -> Recording:
    """Simulate ``morph`` driven by ``gait`` for ``duration`` s and render it to ``path``.

    Parameters
    ----------
    morph : Morphology
        The robot.
    path : str or Path
        Output, see :meth:`Recording.save`.
    duration : float
        Simulated time, s.
    gait : SineGait, optional
        Set-points; :func:`multibody.demo_gait` of the robot by default.
    settings : SimSettings, optional
        Simulation settings (defaults: the validated default contact).
    render : RenderSettings, optional
        Camera, size and frame rate.
    macro_step : float
        Interval between set-point updates, s.

    Returns
    -------
    Recording
        The captured poses (frames at 0, 1/fps, ... s).
    """
    if not (np.isfinite(duration) and duration > 0):
        raise SettingsError(f"render_clip: duration must be > 0 s, got {duration}")
    rs = render or RenderSettings()
    every = max(1, int(round(1.0 / (rs.fps * macro_step))))
    if abs(every * macro_step * rs.fps - 1.0) > 1e-9:
        raise SettingsError(
            f"render_clip: 1/fps = {1 / rs.fps:.4g} s must be a whole number of macro steps "
            f"({macro_step} s)"
        )
    sim = RobotSim(morph, settings)
    g = gait or demo_gait(morph)
    rec = Recording(sim)
    rec.capture(sim)
    for k in range(int(round(duration / macro_step))):
        sim.set_targets(g.targets(k * macro_step))
        sim.advance(macro_step)
        if (k + 1) % every == 0:
            rec.capture(sim)
    rec.save(path, rs)
    return rec
