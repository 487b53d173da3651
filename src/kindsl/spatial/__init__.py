"""6D spatial algebra in Featherstone's conventions, over any scalar type.

Spatial vectors are NumPy arrays of length 6, [angular; linear]; 3-vectors
and 3x3 matrices are arrays too. Entries may be floats or symbolic scalars
(dtype=object) that overload + - * / and unary minus (a scalar times an
array is written array * scalar, so NumPy drives it), so the same code
evaluates numbers (the reference) and traces expressions (the code
generator). Nothing here branches on, or calls NumPy's math on, a value.

- `Transform(E, r)` is the Pluecker transform B_X_A: E = B_R_A rotates A
  coordinates into B coordinates, r is B's origin in A coordinates.
- `RigidInertia(m, h, I)`: mass, first moment h = m c, and the rotational
  inertia about the frame's origin (not the CoM), all in that frame.
"""

from kindsl.spatial.algebra import (
    Composite,
    RigidInertia,
    Transform,
    array,
    crf,
    crm,
    cross3,
    matrix,
    rot_z,
    skew,
    solve_spd,
    to_homogeneous,
    xlt_z,
)

__all__ = [
    "Composite", "RigidInertia", "Transform", "array", "crf", "crm", "cross3", "matrix",
    "rot_z", "skew", "solve_spd", "to_homogeneous", "xlt_z",
]
