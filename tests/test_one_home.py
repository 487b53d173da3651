"""One home per idea: each of these is defined once in src/kindsl (read from the source)."""

from __future__ import annotations

import ast
from pathlib import Path

SRC = Path(__file__).resolve().parent.parent / "src" / "kindsl"


def _definitions() -> list[tuple[str, str]]:
    """(module path, name) of every class and function defined anywhere in src/kindsl."""
    out = []
    for path in sorted(SRC.rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if isinstance(node, ast.ClassDef | ast.FunctionDef):
                out.append((str(path.relative_to(SRC)), node.name))
    return out


def _where(pred: object) -> list[str]:
    return [f"{mod}:{name}" for mod, name in _definitions() if pred(name)]  # type: ignore[operator]


def test_one_plain_math_namespace() -> None:
    """The scalar functions (sin, cos, sqrt) for floats: model.expr.Ops; the IR's Graph
    has its own as methods, so the generator needs no namespace of its own."""
    assert _where(lambda n: n.endswith("Ops")) == ["model/expr.py:Ops"]


def test_one_snap() -> None:
    """Model values, IR constants, URDF rotations and constant rotations in codegen snap
    onto 0 and +-1 by kindsl.rounding alone (there were three snaps, at 4 and 8 ulp)."""
    assert _where(lambda n: n.startswith("snap") or n.endswith("_snap")) == [
        "rounding.py:snap", "rounding.py:snap_matrix", "rounding.py:snap_rotation"]


def test_one_frame_data() -> None:
    """A resolved frame (link index and pose) is one type for the reference and codegen."""
    assert _where(lambda n: n == "FrameData") == ["model/robot.py:FrameData"]


def test_one_inertia_type_in_codegen() -> None:
    """codegen's rigid-body inertia is one type (BodyData and Body were two); the
    reference's is kindsl.spatial.RigidInertia, on purpose (NumPy, RBDA notation)."""
    assert _where(lambda n: n in ("Body", "BodyData", "RigidInertia")) == [
        "codegen/inertia.py:Body", "spatial/algebra.py:RigidInertia"]


def test_one_home_for_keywords() -> None:
    """The targets' keywords are listed in kindsl/names.py alone (the Octave backend kept
    its own list, the Python backend read the keyword module itself)."""
    from kindsl import names
    from kindsl.backends import octave, python
    homes = [str(p.relative_to(SRC)) for p in sorted(SRC.rglob("*.py"))
             if "unwind_protect_cleanup" in p.read_text() or "keyword.kwlist" in p.read_text()]
    assert homes == ["names.py"]
    assert names.OCTAVE_KEYWORDS.issubset(octave._RESERVED)
    assert names.PYTHON_KEYWORDS.issubset(python._RESERVED)
    assert (names.C_KEYWORDS | names.OCTAVE_KEYWORDS | names.PYTHON_KEYWORDS).issubset(
        names.KEYWORDS)


def test_g_names_a_graph_in_codegen() -> None:
    """`g` is an expression graph in codegen, never gravity nor a coupling matrix (mimic's
    columns of G were `g_cols`)."""
    for path in sorted((SRC / "codegen").glob("*.py")):
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if isinstance(node, ast.Attribute | ast.Name):
                name = node.attr if isinstance(node, ast.Attribute) else node.id
                assert not name.startswith("g_"), (path.name, node.lineno, name)
            if isinstance(node, ast.arg) and node.arg == "g":
                assert ast.unparse(node.annotation or ast.Constant(None)) == "Graph", (
                    path.name, node.lineno)


def test_one_declaration_type_in_the_builder() -> None:
    """A link's and a joint's block in dsl/builder.py are one _Decl (node, name, place, id)
    with their own fields added; they repeated those five."""
    from kindsl.dsl import builder
    assert [c.__mro__[1] for c in (builder._LinkDecl, builder._JointDecl)] == [builder._Decl] * 2


def test_one_spelling_of_a_row_major_element() -> None:
    """An element of a row-major array, `a[(r) * cols + c]`, is spelled by
    backends/common.flat_element alone (the C backend's element() had a copy)."""
    homes = [str(p.relative_to(SRC)) for p in sorted(SRC.rglob("*.py"))
             if "* {o.cols} + {col}]" in p.read_text()]
    assert homes == ["backends/common.py"]
