"""Random robots for tests and benchmarks: seedable trees of revolute and prismatic joints.

Links are numbered in creation order (a topological order, not depth first,
so that tools which need depth-first joint order must map it). Placements
mix the axis-aligned rotations of real models (0, +-pi/2) with arbitrary
angles; inertias are physically valid (positive principal moments that obey
the triangle inequality, shifted to the link origin).
"""

from __future__ import annotations

import math
import random

from kindsl.model.robot import (
    Frame,
    Inertia,
    Joint,
    JointKind,
    Link,
    Pose,
    Robot,
    parallel_axis,
)

_ANGLES = (0.0, 0.0, math.pi / 2, -math.pi / 2, math.pi)


def _angle(rng: random.Random) -> float:
    return rng.choice(_ANGLES) if rng.random() < 0.5 else rng.uniform(-math.pi, math.pi)


def _pose(rng: random.Random, scale: float = 0.5) -> Pose:
    t = tuple(rng.choice((0.0, rng.uniform(-scale, scale))) for _ in range(3))
    return Pose(t, (_angle(rng), _angle(rng), _angle(rng)))  # type: ignore[arg-type]


def random_inertia(rng: random.Random) -> Inertia:
    """A valid rigid-body inertia: mass, CoM, tensor about the link origin."""
    m = rng.uniform(0.2, 5.0)
    com = tuple(rng.uniform(-0.3, 0.3) for _ in range(3))
    # Second moments of the mass distribution about the CoM: any positive triple.
    sx, sy, sz = (rng.uniform(0.001, 0.05) for _ in range(3))
    principal = (m * (sy + sz), m * (sx + sz), m * (sx + sy))
    rot = Pose(angles=(rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-3, 3))).rotation
    r = [[float(x) for x in row] for row in rot]  # type: ignore[arg-type]  # angles are floats
    ic = [[sum((r[i][k] * principal[k] * r[j][k] for k in range(3)), 0.0)
           for j in range(3)] for i in range(3)]
    pa = parallel_axis(m, com)  # type: ignore[arg-type]  # three floats
    tensor = tuple(tuple(ic[i][j] + pa[i][j] for j in range(3)) for i in range(3))
    return Inertia(m, com, tensor)  # type: ignore[arg-type]


def random_tree(n_links: int = 10, *, seed: int = 0, branching: float = 0.3,
                prismatic: float = 0.2, floating: bool = False, user_frames: int = 3,
                name: str | None = None) -> Robot:
    """A random robot with `n_links` moving links.

    branching: probability that a link hangs from a random earlier link
      rather than from the previous one (0 gives a chain);
    prismatic: share of prismatic joints;
    floating: a floating base (then the base has a random inertia);
    user_frames: user frames `frame<k>` on random links.
    """
    rng = random.Random(seed)
    parents = [0] + [(rng.randrange(k) if rng.random() < branching else k - 1)
                     for k in range(1, n_links + 1)]
    frames: dict[int, list[Frame]] = {}
    names = ["base"] + [f"link{k}" for k in range(1, n_links + 1)]
    for k in range(user_frames):
        at = rng.randrange(n_links + 1)
        frames.setdefault(at, []).append(Frame(f"frame{k}", names[at], _pose(rng)))
    base = Link("base", 0, random_inertia(rng) if floating else Inertia(),
                frames=tuple(frames.get(0, ())))
    links, joints = [], []
    for k in range(1, n_links + 1):
        kind = JointKind.PRISMATIC if rng.random() < prismatic else JointKind.REVOLUTE
        joints.append(Joint(f"joint{k}", kind, names[parents[k]], names[k], _pose(rng)))
        links.append(Link(names[k], k, random_inertia(rng), f"joint{k}",
                          tuple(frames.get(k, ()))))
    return Robot.build(name or f"random{n_links}_{seed}", base, links, joints,
                       floating=floating)
