"""The robot model's tree queries, on a small hand-built tree."""

from kindsl.model import Inertia, Joint, JointKind, Link, Pose, Robot, expr


def _tree() -> Robot:
    base = Link("base", 0)
    links = [Link("a", 1, Inertia(1.0), "ja"), Link("b", 2, Inertia(1.0), "jb"),
             Link("c", 3, Inertia(1.0), "jc")]
    joints = [Joint("jc", JointKind.REVOLUTE, "a", "c"),
              Joint("ja", JointKind.REVOLUTE, "base", "a"),
              Joint("jb", JointKind.PRISMATIC, "a", "b", Pose((0.0, 0.0, 1.0)))]
    return Robot.build("t", base, links, joints)


def test_order_and_queries() -> None:
    r = _tree()
    assert [j.name for j in r.joints] == ["ja", "jb", "jc"]
    assert r.dof == 3
    assert r.parent("c") == "a" and r.parent("base") is None
    assert r.parent_indices() == (0, 1, 1)
    assert r.subtree("a") == ("a", "b", "c")
    assert r.chain("fr_c") == ("base", "a", "c")
    assert r.frame("b").name == "fr_b"
    assert r.frame("fr_jb").pose.translation == (0.0, 0.0, 1.0)


def test_snapped_rotation() -> None:
    import math

    r = Pose(angles=(math.pi / 2, 0.0, 0.0)).rotation
    assert r == ((1.0, 0.0, 0.0), (0.0, 0.0, -1.0), (0.0, 1.0, 0.0))
    assert expr.mul(expr.param("m"), 0.0) == 0.0
