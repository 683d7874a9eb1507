"""The Python scene model (``mayaio.read`` on .ma files, ``mayaio.scene``): corpus loading
against independent text counts, name resolution, typed values, world matrices against a
numpy computation, mesh arrays, and every semantic edit round-tripped through a file."""

from __future__ import annotations

import collections
import difflib
import re
from pathlib import Path
from typing import Callable

import numpy as np
import pytest

import mayaio
from conftest import shared_path
from mayaio import scene as mscene


def corpus_files() -> list[Path]:
    return sorted(shared_path("corpus", "ma").rglob("*.ma"))


def text_counts(path: Path) -> tuple[collections.Counter[str], int, int]:
    """createNode types, connections in effect, and file references, from the text alone
    (Maya writes one statement per line, commands at the start of the line)."""
    types: collections.Counter[str] = collections.Counter()
    connections = 0
    references = 0
    for line in path.read_bytes().decode("latin-1").splitlines():
        if line.startswith("createNode "):
            words = [w for w in line.split()[1:] if not w.startswith("-")]
            types[words[0].rstrip(";")] += 1
        elif line.startswith("connectAttr "):
            connections += 1
        elif line.startswith("disconnectAttr "):
            connections -= 1
        elif line.startswith("file ") and re.search(r"\s-r\s", line) and "-rdi" not in line:
            references += 1
    return types, connections, references


def test_every_corpus_file_loads_with_independent_counts() -> None:
    files = corpus_files()
    assert len(files) > 100
    for path in files:
        scene = mayaio.read(path)
        assert isinstance(scene, mscene.Scene), path
        types, connections, references = text_counts(path)
        assert scene.created_count == sum(types.values()), path
        assert scene.node_types == dict(types), path
        assert scene.connection_count == connections, path
        assert len(scene.references) == references, path
        assert len(scene.connections()) >= connections, path


def test_every_corpus_value_decodes() -> None:
    kinds: collections.Counter[str] = collections.Counter()
    for path in corpus_files():
        scene = mayaio.read(path)
        for node in scene.nodes():
            for value in node.values().values():
                kinds[type(value).__name__] += 1
                if isinstance(value, np.ndarray):
                    assert value.dtype != object
    # Every kind of Python value shows up on the corpus.
    for kind in ("bool", "int", "float", "str", "tuple", "ndarray", "dict"):
        assert kinds[kind] > 0, kinds


def test_corpus_meshes_are_consistent() -> None:
    meshes = 0
    for path in corpus_files():
        for node in mayaio.read(path).nodes(type="mesh"):
            m = node.mesh()
            if m is None:
                continue
            meshes += 1
            assert m.points.dtype == np.float64 and m.points.ndim == 2
            assert m.points.shape[1] == 3
            counts, indices = m.face_vertex_counts, m.face_vertex_indices
            assert counts.dtype == np.int32 and indices.dtype == np.int32
            assert int(counts.sum()) == len(indices), (path, node)
            assert m.face_count == len(counts)
            if len(indices):
                assert indices.min() >= 0 and indices.max() < len(m.points), (path, node)
            if len(m.edges):
                assert m.edges.shape[1] == 2 and m.edges.max() < len(m.points)
            for uv in m.uv_sets:
                assert uv.uvs.shape[1] == 2
                assert len(uv.face_vertex_uvs) == len(indices)
                assert uv.face_vertex_uvs.max(initial=-1) < len(uv.uvs)
            if len(m.normals):
                assert m.normals.shape[1] == 3
    assert meshes > 50


# ----- a hand-written scene ------------------------------------------------------------

SCENE = """//Maya ASCII 2024 scene
//Name: hand.ma
requires maya "2024";
requires -nodeType "fancyNode" "fancyPlugin" "1.0";
currentUnit -l centimeter -a degree -t film;
fileInfo "application" "maya";
createNode transform -n "grp";
\trename -uid "11111111-2222-3333-4444-555555555555";
\tsetAttr ".t" -type "double3" 1 2 3 ;
\tsetAttr ".r" -type "double3" 10 20 30 ;
\tsetAttr ".ro" 3;
\tsetAttr ".s" -type "double3" 1 2 0.5 ;
createNode transform -n "child" -p "grp";
\tsetAttr ".t" -type "double3" -4 5 6 ;
\tsetAttr ".r" -type "double3" 45 -30 60 ;
\tsetAttr ".ro" 5;
\tsetAttr ".s" -type "double3" 2 3 4 ;
\tsetAttr ".sh" -type "double3" 0.1 0.2 0.3 ;
\tsetAttr ".rp" -type "double3" 1 0.5 -2 ;
\tsetAttr ".rpt" -type "double3" 0.3 0.2 0.1 ;
\tsetAttr ".sp" -type "double3" -1 2 0.5 ;
\tsetAttr ".spt" -type "double3" 0.2 -0.1 0.4 ;
\tsetAttr ".ra" -type "double3" 15 25 35 ;
createNode joint -n "j1" -p "child";
\tsetAttr ".t" -type "double3" 0 3 0 ;
\tsetAttr ".r" -type "double3" 5 10 15 ;
\tsetAttr ".ra" -type "double3" 0 0 20 ;
\tsetAttr ".jo" -type "double3" 90 0 45 ;
createNode transform -n "a";
createNode transform -n "dup" -p "a";
createNode transform -n "b";
createNode transform -n "dup" -p "b";
\tsetAttr ".v" no;
createNode transform -n "ns:thing";
\taddAttr -ci true -sn "notes" -ln "notes" -dt "string";
\taddAttr -ci true -sn "weights" -ln "weights" -dt "doubleArray";
\tsetAttr ".notes" -type "string" "hello";
\tsetAttr ".weights" -type "doubleArray" 3 0.5 0.25 0.125 ;
\tsetAttr ".opm" -type "matrix" 1 0 0 0 0 1 0 0 0 0 1 0 7 8 9 1;
createNode mesh -n "tri" -p "a";
\tsetAttr -s 3 ".vt[0:2]"  0 0 0 1 0 0 0 1 0;
\tsetAttr -s 3 ".ed[0:2]"  0 1 0 1 2 0 2 0 0;
\tsetAttr -s 1 ".fc[0]" -type "polyFaces" f 3 0 1 2 ;
createNode script -n "evil";
\tsetAttr ".b" -type "string" "python(\\"import os; os.remove('x')\\")";
\tsetAttr ".st" 1;
connectAttr "grp.tx" "child.ty";
connectAttr "child.wm" "ns:thing.opm";
// End of hand.ma
"""


@pytest.fixture()
def hand(tmp_path: Path) -> Path:
    path = tmp_path / "hand.ma"
    path.write_text(SCENE, newline="\n")
    return path


def rot(axis: int, degrees: float) -> np.ndarray:
    """Row-vector rotation about one axis."""
    c, s = np.cos(np.radians(degrees)), np.sin(np.radians(degrees))
    m = np.eye(4)
    i, j = [(1, 2), (2, 0), (0, 1)][axis]
    m[i, i], m[i, j], m[j, i], m[j, j] = c, s, -s, c
    return m


ORDERS = {0: "xyz", 1: "yzx", 2: "zxy", 3: "xzy", 4: "yxz", 5: "zyx"}


def euler(r: tuple[float, float, float], order: int) -> np.ndarray:
    m = np.eye(4)
    for axis in ORDERS[order]:
        k = "xyz".index(axis)
        m = m @ rot(k, r[k])
    return m


def trans(v: tuple[float, float, float]) -> np.ndarray:
    m = np.eye(4)
    m[3, :3] = v
    return m


def scale(v: tuple[float, float, float]) -> np.ndarray:
    return np.diag([*v, 1.0])


def shear(xy: float, xz: float, yz: float) -> np.ndarray:
    m = np.eye(4)
    m[1, 0], m[2, 0], m[2, 1] = xy, xz, yz
    return m


def neg(v: tuple[float, float, float]) -> tuple[float, float, float]:
    return (-v[0], -v[1], -v[2])


def transform_matrix(
    t=(0, 0, 0), r=(0, 0, 0), ro=0, s=(1, 1, 1), sh=(0, 0, 0), rp=(0, 0, 0),
    rpt=(0, 0, 0), sp=(0, 0, 0), spt=(0, 0, 0), ra=(0, 0, 0),
) -> np.ndarray:  # fmt: skip
    """Maya's transform matrix, SP^-1 S SH SP ST RP^-1 RA R RP RT T (row vectors)."""
    return (
        trans(neg(sp)) @ scale(s) @ shear(*sh) @ trans(sp) @ trans(spt)
        @ trans(neg(rp)) @ euler(ra, 0) @ euler(r, ro) @ trans(rp) @ trans(rpt) @ trans(t)
    )  # fmt: skip


def test_world_matrices_match_numpy(hand: Path) -> None:
    scene = mayaio.read(hand)
    grp = transform_matrix(t=(1, 2, 3), r=(10, 20, 30), ro=3, s=(1, 2, 0.5))
    child = transform_matrix(
        t=(-4, 5, 6), r=(45, -30, 60), ro=5, s=(2, 3, 4), sh=(0.1, 0.2, 0.3),
        rp=(1, 0.5, -2), rpt=(0.3, 0.2, 0.1), sp=(-1, 2, 0.5), spt=(0.2, -0.1, 0.4),
        ra=(15, 25, 35),
    )  # fmt: skip
    # joint: S RA R JO IS T
    joint = euler((0, 0, 20), 0) @ euler((5, 10, 15), 0) @ euler((90, 0, 45), 0)
    joint = joint @ trans((0, 3, 0))
    g = scene["grp"].world_matrix
    assert isinstance(g, np.ndarray) and g.shape == (4, 4) and g.dtype == np.float64
    np.testing.assert_allclose(g, grp, atol=1e-12)
    np.testing.assert_allclose(scene["child"].world_matrix, child @ grp, atol=1e-12)
    np.testing.assert_allclose(scene["child"].local_matrix, child, atol=1e-12)
    np.testing.assert_allclose(scene["j1"].world_matrix, joint @ child @ grp, atol=1e-12)
    assert scene["evil"].world_matrix is None  # DG node


def test_world_matrix_uses_internal_units(tmp_path: Path) -> None:
    path = tmp_path / "m.ma"
    path.write_text(
        "//Maya ASCII 2024 scene\ncurrentUnit -l meter -a radian -t film;\n"
        'createNode transform -n "x";\n\tsetAttr ".t" -type "double3" 1 2 3 ;\n'
        '\tsetAttr ".r" -type "double3" 0 0 1.5707963267948966 ;\n'
    )
    scene = mayaio.read(path)
    assert scene.units.linear == "m" and scene.units.angular == "rad"
    assert scene["x"]["t"] == (1.0, 2.0, 3.0)  # as written
    m = scene["x"].world_matrix
    np.testing.assert_allclose(m, rot(2, 90) @ trans((100, 200, 300)), atol=1e-9)


def test_names_dag_and_values(hand: Path) -> None:
    scene = mayaio.read(hand)
    child = scene["child"]
    assert child == scene["|grp|child"] == scene["grp|child"] == scene[":child"]
    assert child.name == "child" and child.type == "transform"
    assert child.path == "|grp|child"
    assert child.parent == scene["grp"] and child.parents == [scene["grp"]]
    assert [c.name for c in scene["grp"].children] == ["child"]
    assert scene["grp"].uuid == "11111111-2222-3333-4444-555555555555"
    assert scene["ns:thing"].namespace == "ns"
    with pytest.raises(KeyError, match="more than one node"):
        scene["dup"]
    with pytest.raises(KeyError, match="no node named"):
        scene["nothing"]
    assert scene["|b|dup"]["v"] is False and scene["|a|dup"].parent == scene["a"]
    assert "dup" not in scene and "|a|dup" in scene
    assert [n.name for n in scene.nodes(type="joint")] == ["j1"]
    assert {n.path for n in scene.nodes(name="du?")} == {"|a|dup", "|b|dup"}
    # long and short names, typed values
    assert child["translate"] == child.attr("t") == (-4.0, 5.0, 6.0)
    assert child["ro"] == 5 and isinstance(child["ro"], int)
    assert child.attr("nope", 42) == 42
    with pytest.raises(KeyError, match="sets no value"):
        child["nope"]
    thing = scene["ns:thing"]
    assert thing["notes"] == "hello"
    w = thing["weights"]
    assert isinstance(w, np.ndarray) and w.dtype == np.float64
    np.testing.assert_array_equal(w, [0.5, 0.25, 0.125])
    opm = thing["opm"]
    assert opm.shape == (4, 4) and opm[3, 0] == 7.0
    vt = scene["tri"]["vt"]
    assert vt.shape == (3, 3) and vt.dtype == np.float64
    attr = child.attribute("r")
    assert attr is not None and attr.type == "double3" and attr.plugs == ["r"]
    internal = attr.internal_value
    assert internal[0] == pytest.approx(np.radians(45))
    # mesh
    m = scene["tri"].mesh()
    assert m is not None
    np.testing.assert_array_equal(m.face_vertex_counts, [3])
    np.testing.assert_array_equal(m.face_vertex_indices, [0, 1, 2])
    assert m.points.shape == (3, 3)
    assert scene["grp"].mesh() is None
    # connections
    up = child.inputs()
    assert [(c.source.name, c.source_attr, c.destination_attr) for c in up] == [("grp", "tx", "ty")]
    assert [c.destination.name for c in child.outputs("wm")] == ["ns:thing"]
    assert len(scene.connections(child)) == 2
    assert len(scene.connections(child, direction="upstream")) == 1
    assert len(scene.connections("grp", attr="tx")) == 1
    assert len(scene.connections()) >= 2
    hops = scene.traverse("grp", direction="downstream")
    assert [h[0].name for h in hops] == ["child", "ns:thing"] and hops[1][1] == 2
    # scene-level data
    assert scene.units.linear == "cm" and scene.units.time == "film"
    assert [r.plugin for r in scene.requires] == ["maya", "fancyPlugin"]
    assert scene.requires[1].node_types == ["fancyNode"]
    assert scene.file_info["application"] == "maya"
    (evil,) = scene.script_nodes
    assert evil.name == "evil" and evil.runs_on_open and "os.remove" in (evil.before or "")
    assert scene.document.to_bytes() == hand.read_bytes()
    assert scene.to_bytes() == hand.read_bytes()
    assert mscene.read(str(hand)).created_count == scene.created_count


# ----- edits ---------------------------------------------------------------------------


def diff_lines(before: bytes, after: bytes) -> tuple[list[str], list[str]]:
    """The lines removed from `before` and added in `after` (everything else is equal)."""
    a = before.decode().splitlines(keepends=True)
    b = after.decode().splitlines(keepends=True)
    removed: list[str] = []
    added: list[str] = []
    for op, i1, i2, j1, j2 in difflib.SequenceMatcher(None, a, b, autojunk=False).get_opcodes():
        if op != "equal":
            removed += a[i1:i2]
            added += b[j1:j2]
    return removed, added


Edit = Callable[[mscene.Scene], object]
Check = Callable[[mscene.Scene, list[str], list[str]], None]


def round_trip(path: Path, tmp_path: Path, edit: Edit, check: Check) -> None:
    before = path.read_bytes()
    scene = mayaio.read(path)
    report = edit(scene)
    assert isinstance(report, mscene.EditReport) and not report.is_empty
    out = tmp_path / "edited.ma"
    scene.write(out)
    after = out.read_bytes()
    assert after == scene.to_bytes() and after != before
    removed, added = diff_lines(before, after)
    check(mayaio.read(out), removed, added)


def _set_attr(s: mscene.Scene) -> object:
    return s.set_attr("child", "t", (7, 8, 9.5))


def _set_attr_check(s: mscene.Scene, removed: list[str], added: list[str]) -> None:
    assert s["child"]["t"] == (7.0, 8.0, 9.5)
    assert removed == ['\tsetAttr ".t" -type "double3" -4 5 6 ;\n'] and len(added) == 1
    assert added[0].startswith('\tsetAttr ".t" -type "double3" 7 8 9.5')


def _create_check(s: mscene.Scene, removed: list[str], added: list[str]) -> None:
    assert s["newGrp"].parent == s["grp"] and s["newGrp"].type == "transform"
    assert removed == [] and any('createNode transform -n "newGrp"' in a for a in added)


def _delete_check(s: mscene.Scene, removed: list[str], added: list[str]) -> None:
    assert "j1" not in s and s.nodes(type="joint") == []
    assert added == [] and removed[0].startswith('createNode joint -n "j1"')
    assert all(r.startswith("\tsetAttr") for r in removed[1:]) and len(removed) == 5


def _rename_check(s: mscene.Scene, removed: list[str], added: list[str]) -> None:
    assert "child" not in s and s["kid"].parent == s["grp"]
    assert s["j1"].path == "|grp|kid|j1"
    assert [r.replace('"child', '"kid') for r in removed] == added and len(added) == 4


def _namespace_check(s: mscene.Scene, removed: list[str], added: list[str]) -> None:
    assert s["zz:thing"]["notes"] == "hello" and "ns:thing" not in s
    assert [r.replace("ns:", "zz:") for r in removed] == added and len(added) == 2


def _reparent_check(s: mscene.Scene, removed: list[str], added: list[str]) -> None:
    assert s["j1"].parent == s["b"]
    assert removed == [] and len(added) == 1 and added[0].startswith("parent ")


def _connect_check(s: mscene.Scene, removed: list[str], added: list[str]) -> None:
    assert [c.source.name for c in s["child"].inputs("tz")] == ["j1"]
    assert removed == [] and added == ['connectAttr "j1.ty" "child.tz";\n']


def _disconnect_check(s: mscene.Scene, removed: list[str], added: list[str]) -> None:
    assert s["child"].inputs() == [] and s.connection_count == 1
    assert removed == ['connectAttr "grp.tx" "child.ty";\n'] and added == []


def _requires_check(s: mscene.Scene, removed: list[str], added: list[str]) -> None:
    assert ("mtoa", "5.0") in [(r.plugin, r.version) for r in s.requires]
    assert removed == [] and added == ['requires "mtoa" "5.0";\n']


def _remove_requires_check(s: mscene.Scene, removed: list[str], added: list[str]) -> None:
    assert [r.plugin for r in s.requires] == ["maya"]
    assert removed == ['requires -nodeType "fancyNode" "fancyPlugin" "1.0";\n'] and added == []


def _file_info_check(s: mscene.Scene, removed: list[str], added: list[str]) -> None:
    assert s.file_info["studio"] == "acme"
    assert removed == [] and added == ['fileInfo "studio" "acme";\n']


def _remove_file_info_check(s: mscene.Scene, removed: list[str], added: list[str]) -> None:
    assert "application" not in s.file_info
    assert removed == ['fileInfo "application" "maya";\n'] and added == []


def _add_reference_check(s: mscene.Scene, removed: list[str], added: list[str]) -> None:
    (r,) = s.references
    assert r.path == "/assets/chair.ma" and r.namespace == "chair" and not r.loaded
    assert removed == [] and any(a.startswith("file -r") for a in added)


EDITS: dict[str, tuple[Edit, Check]] = {
    "set_attr": (_set_attr, _set_attr_check),
    "create_node": (lambda s: s.create_node("transform", "newGrp", parent="grp"), _create_check),
    "delete_node": (lambda s: s.delete_node("j1"), _delete_check),
    "rename_node": (lambda s: s.rename_node(s["child"], "kid"), _rename_check),
    "rename_namespace": (lambda s: s.rename_namespace("ns", "zz"), _namespace_check),
    "reparent": (lambda s: s.reparent("j1", "b"), _reparent_check),
    "connect": (lambda s: s.connect("j1.ty", "child.tz"), _connect_check),
    "disconnect": (lambda s: s.disconnect("grp.tx", "child.ty"), _disconnect_check),
    "add_requires": (lambda s: s.add_requires("mtoa", "5.0"), _requires_check),
    "remove_requires": (lambda s: s.remove_requires("fancyPlugin"), _remove_requires_check),
    "set_file_info": (lambda s: s.set_file_info("studio", "acme"), _file_info_check),
    "remove_file_info": (lambda s: s.remove_file_info("application"), _remove_file_info_check),
    "add_reference": (
        lambda s: s.add_reference(Path("/assets/chair.ma"), "chair"),
        _add_reference_check,
    ),
}


@pytest.mark.parametrize("name", sorted(EDITS))
def test_edit_round_trips(name: str, hand: Path, tmp_path: Path) -> None:
    edit, check = EDITS[name]
    round_trip(hand, tmp_path, edit, check)


def test_reference_retarget_and_remove(hand: Path, tmp_path: Path) -> None:
    scene = mayaio.read(hand)
    scene.add_reference("/assets/chair.ma", "chair")
    with_ref = tmp_path / "with_ref.ma"
    scene.write(with_ref)

    def retarget_check(s: mscene.Scene, removed: list[str], added: list[str]) -> None:
        assert [r.path for r in s.references] == ["/assets/table.ma"]
        assert len(removed) == len(added) >= 1
        assert all("chair.ma" in r for r in removed) and all("table.ma" in a for a in added)

    def remove_check(s: mscene.Scene, removed: list[str], added: list[str]) -> None:
        assert s.references == [] and added == []
        assert any(r.startswith("file -r") for r in removed)

    retarget = lambda s: s.retarget_reference("chair", Path("/assets/table.ma"))  # noqa: E731
    round_trip(with_ref, tmp_path, retarget, retarget_check)
    round_trip(with_ref, tmp_path, lambda s: s.remove_reference("chair"), remove_check)


def test_edits_on_a_corpus_file(tmp_path: Path) -> None:
    path = shared_path("corpus", "ma", "maya-usd", "test", "testSamples", "parentCmd")
    path = path / "simpleHierarchy.ma"
    scene = mayaio.read(path)
    persp = scene["persp"]
    scene.set_attr(persp, "t", np.array([1.0, 2.0, 3.0]))
    scene.rename_node("persp", "perspective")
    out = tmp_path / "edited.ma"
    scene.write(out)
    removed, added = diff_lines(path.read_bytes(), out.read_bytes())
    assert all("persp" in r or 'setAttr ".t"' in r for r in removed)
    assert len(removed) == len(added) <= 4
    again = mayaio.read(out)
    assert again["perspective"]["t"] == (1.0, 2.0, 3.0)
    assert again["|perspective|perspShape"].type == "camera"
    assert again.created_count == scene.created_count


def test_stale_nodes_and_errors(hand: Path) -> None:
    scene = mayaio.read(hand)
    j1 = scene["j1"]
    scene.delete_node(j1)
    with pytest.raises(LookupError, match="deleted"):
        _ = j1.name
    with pytest.raises(ValueError, match="no node named"):
        scene.rename_node("j1", "x")
    with pytest.raises(ValueError, match="references must be"):
        mscene.read(hand, references="some")
    with pytest.raises(FileNotFoundError):
        mayaio.scene.read(hand.with_name("missing.ma"))
    bad = hand.with_name("bad.ma")
    bad.write_bytes(b'//Maya ASCII 2024 scene\ncreateNode transform -n "x";\n\tsetAttr ".t" 1 2')
    with pytest.raises(mayaio.FormatError) as e:
        mayaio.read(bad)
    assert e.value.line == 3


def test_references_are_loaded_on_request(tmp_path: Path) -> None:
    (tmp_path / "assets").mkdir()
    (tmp_path / "assets" / "chair.ma").write_text(
        '//Maya ASCII 2024 scene\ncreateNode transform -n "seat";\n'
        '\tsetAttr ".t" -type "double3" 0 4 0 ;\n'
        'createNode mesh -n "seatShape" -p "seat";\n'
    )
    shot = tmp_path / "shot.ma"
    shot.write_text(
        "//Maya ASCII 2024 scene\n"
        'file -rdi 1 -ns "c" -rfn "cRN" -op "v=0;" -typ "mayaAscii" "chair.ma";\n'
        'file -r -ns "c" -dr 1 -rfn "cRN" -op "v=0;" -typ "mayaAscii" "chair.ma";\n'
        'createNode transform -n "root";\n'
        'connectAttr "c:seat.t" "root.t";\n'
    )
    listed = mscene.read(shot)
    (r,) = listed.references
    assert (r.namespace, r.deferred, r.loaded, r.status) == ("c", True, False, "deferred")
    assert listed["c:seat"].origin == "unloaded"
    # deferred: "loaded" leaves it, "all" reads it (found through the search path).
    assert mscene.read(shot, references="loaded").references[0].status == "deferred"
    missing = mscene.read(shot, references="all")
    assert missing.references[0].status == "missing" and missing.references[0].tried
    scene = mscene.read(shot, references="all", search_paths=[tmp_path / "assets"])
    (r,) = scene.references
    assert r.loaded and Path(r.resolved or "").name == "chair.ma"
    seat = scene["c:seat"]
    assert seat.origin == "referenced" and seat.type == "transform"
    assert seat["t"] == (0.0, 4.0, 0.0)
    assert [c.name for c in seat.children] == ["c:seatShape"]
    assert [c.source.name for c in scene["root"].inputs()] == ["c:seat"]


def test_corpus_deferred_reference_is_listed() -> None:
    rig = shared_path("corpus", "ma", "maya-usd", "test", "testSamples", "rhino_rig")
    scene = mscene.read(rig / "anim_001.ma", references="loaded")
    (r,) = scene.references
    assert r.deferred and r.status == "deferred" and r.namespace == "rhino_rig_030"
    assert r.file_type == "mayaAscii" and r.reference_node == "rhino_rig_029RN"
