"""A one-joint robot: cheap to generate and compile, for the tests of files and caches."""

from __future__ import annotations

ONE_LINK = """Robot tiny
{
RobotBase base {
    inertia_properties {
        mass = 1.0
        CoM = (0.0, 0.0, 0.0)
        Ix = 0.1
        Iy = 0.1
        Iz = 0.1
        Ixy = 0.0
        Ixz = 0.0
        Iyz = 0.0
    }
    children { arm via j1 }
}
link arm {
    id = 1
    inertia_properties {
        mass = 2.0
        CoM = (0.1, 0.0, 0.0)
        Ix = 0.01
        Iy = 0.02
        Iz = 0.03
        Ixy = 0.0
        Ixz = 0.0
        Iyz = 0.0
    }
    children {}
}
r_joint j1 {
    ref_frame {
        translation = (0.0, 0.0, 0.5)
        rotation = (0.0, 0.0, 0.0)
    }
}
}
"""
