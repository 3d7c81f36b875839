"""Robots as data: the :class:`Morphology` (parts + face-to-face connections) and its kinematics."""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from multibody._geometry import face_frame, hinge_transform, homogeneous, inverse, rot_axis
from multibody._parts import PartType
from multibody.errors import MorphologyError

Segment = tuple[str, str]  # (part name, segment name)
_MATE = np.diag([1.0, -1.0, -1.0, 1.0])  # rotation by pi about the face's up axis


@dataclass(frozen=True)
class PartInstance:
    """One module or passive part of a robot.

    Parameters
    ----------
    name : str
        Unique name in the robot.
    part_type : PartType
        Its type (geometry, masses, servo).
    """

    name: str
    part_type: PartType


@dataclass(frozen=True)
class Connection:
    """A rigid face-to-face connection.

    Parameters
    ----------
    part_a, face_a, part_b, face_b : str
        The two parts and their faces.
    rotation_deg : float
        Rotation of part b about the connection axis relative to the aligned mate, deg.
    where : str
        Where it was declared (file, line, key) for error messages.
    """

    part_a: str
    face_a: str
    part_b: str
    face_b: str
    rotation_deg: float
    where: str = ""


def _face_h(part: PartType, face: str) -> np.ndarray:
    f = part.faces[face]
    return homogeneous(face_frame(f.normal, f.up), f.origin)


@dataclass(frozen=True, eq=False)
class Morphology:
    """A robot configuration: parts and connections, validated.

    Use :func:`multibody.load_morphology` to create one from a file; joint ``i`` is the hinge of
    active module ``i`` (order of declaration).

    Parameters
    ----------
    name : str
        Robot name.
    parts : tuple of PartInstance
        Modules and passive parts.
    connections : tuple of Connection
        Rigid connections.
    description : str
        Free text.
    marker : str
        Part whose segment ``a`` carries the pose marker (default: the first module).
    source : str
        File it came from.
    """

    name: str
    parts: tuple[PartInstance, ...]
    connections: tuple[Connection, ...]
    description: str = ""
    marker: str = ""
    source: str = "<memory>"

    # ------------------------------------------------------------------ names and graphs
    @cached_property
    def _by_name(self) -> dict[str, PartInstance]:
        return {p.name: p for p in self.parts}

    def part(self, name: str) -> PartInstance:
        """The part called ``name``."""
        return self._by_name[name]

    @property
    def module_names(self) -> tuple[str, ...]:
        """Names of the active modules, in joint order."""
        return tuple(p.name for p in self.parts if p.part_type.active)

    @property
    def joint_names(self) -> tuple[str, ...]:
        """Hinge names, ``<module>_hinge``, joint ``i`` belonging to module ``i``."""
        return tuple(f"{m}_hinge" for m in self.module_names)

    @property
    def marker_part(self) -> str:
        """Part carrying the pose marker."""
        return self.marker or self.module_names[0]

    def connection_graph(self) -> tuple[tuple[str, ...], tuple[tuple[str, str], ...]]:
        """Coupling graph between active modules (passive parts contracted).

        Directly connected modules are coupled. A connected group of passive parts couples the
        modules attached to it: all pairs if there are at most three, otherwise the modules
        next to each other around the parts' face ring (a hub of four gives a 4-cycle).

        Returns
        -------
        nodes : tuple of str
            Module names (joint order).
        edges : tuple of (str, str)
            Undirected edges, each ordered by joint index, sorted.
        """
        nodes = self.module_names
        order = {m: i for i, m in enumerate(nodes)}
        neigh: dict[str, list[tuple[str, str]]] = {p.name: [] for p in self.parts}
        for c in self.connections:
            neigh[c.part_a].append((c.face_a, c.part_b))
            neigh[c.part_b].append((c.face_b, c.part_a))
        edges: set[tuple[str, str]] = set()

        def add(u: str, v: str) -> None:
            if u != v:
                edges.add((u, v) if order[u] < order[v] else (v, u))

        seen: set[str] = set()
        for p in self.parts:
            if p.part_type.active:
                for _, other in neigh[p.name]:
                    if self.part(other).part_type.active:
                        add(p.name, other)
            elif p.name not in seen:
                ring = self._passive_ring(p.name, neigh, seen)
                if len(ring) <= 3:
                    for i in range(len(ring)):
                        for j in range(i + 1, len(ring)):
                            add(ring[i], ring[j])
                else:
                    for i in range(len(ring)):
                        add(ring[i], ring[(i + 1) % len(ring)])
        return nodes, tuple(sorted(edges, key=lambda e: (order[e[0]], order[e[1]])))

    def _passive_ring(self, start: str, neigh: dict, seen: set[str]) -> list[str]:
        ring: list[str] = []
        stack = [start]
        while stack:
            name = stack.pop()
            if name in seen:
                continue
            seen.add(name)
            pt = self.part(name).part_type
            rank = {f: i for i, f in enumerate(pt.face_ring)}
            for _, other in sorted(neigh[name], key=lambda fo: rank.get(fo[0], len(rank))):
                if self.part(other).part_type.active:
                    if other not in ring:
                        ring.append(other)
                else:
                    stack.append(other)
        return ring

    # ------------------------------------------------------------------ kinematics
    @cached_property
    def segments(self) -> tuple[Segment, ...]:
        """All (part, segment) pairs."""
        return tuple((p.name, s) for p in self.parts for s in p.part_type.blocks)

    @cached_property
    def clusters(self) -> tuple[tuple[Segment, ...], ...]:
        """Rigid bodies: segments joined by connections (not hinges), in part order."""
        parent = {s: s for s in self.segments}

        def find(s: Segment) -> Segment:
            while parent[s] != s:
                parent[s] = parent[parent[s]]
                s = parent[s]
            return s

        for c in self.connections:
            sa = (c.part_a, self.part(c.part_a).part_type.faces[c.face_a].segment)
            sb = (c.part_b, self.part(c.part_b).part_type.faces[c.face_b].segment)
            parent[find(sb)] = find(sa)
        groups: dict[Segment, list[Segment]] = {}
        for s in self.segments:
            groups.setdefault(find(s), []).append(s)
        return tuple(tuple(g) for g in groups.values())

    @property
    def has_loops(self) -> bool:
        """True if hinges and connections form a closed kinematic loop."""
        n_edges = len(self.connections) + len(self.module_names)
        return n_edges > len(self.segments) - 1

    def _edges(self) -> dict[Segment, list[tuple[Segment, str, object]]]:
        adj: dict[Segment, list[tuple[Segment, str, object]]] = {s: [] for s in self.segments}
        for p in self.parts:
            if p.part_type.active:
                adj[(p.name, "a")].append(((p.name, "b"), "hinge+", p.name))
                adj[(p.name, "b")].append(((p.name, "a"), "hinge-", p.name))
        for c in self.connections:
            fa = self.part(c.part_a).part_type.faces[c.face_a]
            fb = self.part(c.part_b).part_type.faces[c.face_b]
            adj[(c.part_a, fa.segment)].append(((c.part_b, fb.segment), "conn+", c))
            adj[(c.part_b, fb.segment)].append(((c.part_a, fa.segment), "conn-", c))
        return adj

    def _step(self, t: np.ndarray, kind: str, item: object, q: dict[str, float]) -> np.ndarray:
        if kind.startswith("hinge"):
            pt = self.part(item).part_type  # type: ignore[arg-type]
            h = hinge_transform(pt.hinge_origin, pt.hinge_axis, q.get(item, 0.0))  # type: ignore
            return t @ h if kind == "hinge+" else t @ inverse(h)
        c: Connection = item  # type: ignore[assignment]
        fa = _face_h(self.part(c.part_a).part_type, c.face_a)
        fb = _face_h(self.part(c.part_b).part_type, c.face_b)
        rz = homogeneous(rot_axis([0, 0, 1], math.radians(c.rotation_deg)), [0, 0, 0])
        rel = fa @ rz @ _MATE @ inverse(fb)  # pose of b's segment in a's segment frame
        return t @ rel if kind == "conn+" else t @ inverse(rel)

    def segment_poses(
        self, q: np.ndarray | None = None, check_loops: bool = False
    ) -> dict[Segment, np.ndarray]:
        """Pose (4x4, m) of every segment with the first part's segment ``a`` at the origin.

        Parameters
        ----------
        q : ndarray, optional
            Joint angles, rad, shape (n_joints,); zeros by default.
        check_loops : bool
            Verify that every loop-closing edge is consistent (raises MorphologyError).
        """
        qd = dict(
            zip(
                self.module_names, np.zeros(len(self.module_names)) if q is None else q, strict=True
            )
        )
        adj = self._edges()
        root = self.segments[0]
        poses = {root: np.eye(4)}
        queue = deque([root])
        while queue:
            s = queue.popleft()
            for nxt, kind, item in adj[s]:
                t = self._step(poses[s], kind, item, qd)
                if nxt not in poses:
                    poses[nxt] = t
                    queue.append(nxt)
                elif check_loops and not np.allclose(poses[nxt], t, atol=1e-6):
                    where = item.where if isinstance(item, Connection) else f"hinge of {item}"
                    raise MorphologyError(
                        f"{self.source}: {where}: closes a kinematic loop inconsistently "
                        f"(part {nxt[0]!r} would be placed at two different poses); "
                        "change the faces or rotations of the loop"
                    )
        return poses
