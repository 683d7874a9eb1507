"""`mayaio info|ls|tree|get|set|connections|refs|to-json` on Maya ASCII scenes.

Counts are computed here by scanning the text (Maya writes every statement that matters at
the start of a line), never by the code under test.
"""

from __future__ import annotations

import json
import math
import os
import re
from collections import Counter
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest

from conftest import run_mayaio, shared_path

ROOT = Path(__file__).resolve().parent.parent
ANIM = ROOT / "crates" / "mayaio" / "tests" / "anim_data" / "joint_chain.anim"


def corpus_files() -> list[Path]:
    return sorted(shared_path("corpus", "ma").rglob("*.ma"))


def scan(path: Path) -> dict:
    """Independent counts from the file's lines."""
    lines = path.read_bytes().split(b"\n")
    creates = [ln for ln in lines if ln.startswith(b"createNode ")]
    types = Counter(ln.split()[1].decode() for ln in creates)
    header = re.match(rb"//Maya ASCII (\S+) scene", lines[0])
    return {
        "version": header.group(1).decode() if header else None,
        "nodes": len(creates),
        "node_types": dict(types),
        "connections": sum(1 for ln in lines if ln.startswith(b"connectAttr ")),
        "requires": sum(1 for ln in lines if ln.startswith(b"requires ")),
        "references": sum(
            1 for ln in lines if ln.startswith(b"file ") and re.search(rb"\s-r\s", ln)
        ),
        "script_nodes": types.get("script", 0),
    }


def each(function, items) -> list:
    """Runs `function` over items on every core (each call mostly waits for a process)."""
    with ThreadPoolExecutor(max_workers=os.cpu_count() or 2) as pool:
        return list(pool.map(function, items))


def ok(*args) -> bytes:
    r = run_mayaio(*args)
    assert r.returncode == 0, (args, r.stderr.decode())
    return r.stdout


def ok_json(*args):
    return json.loads(ok(*args, "--json"))


# --- info --------------------------------------------------------------------------------


def test_info_json_counts_match_an_independent_scan_on_every_corpus_scene() -> None:
    files = corpus_files()
    assert len(files) > 100

    def check(path: Path) -> None:
        want = scan(path)
        info = ok_json("info", path)
        for key in ("version", "nodes", "node_types", "connections", "script_nodes"):
            got = info[key] if key != "script_nodes" else len(info[key])
            assert got == want[key], (path, key, got, want[key])
        assert len(info["requires"]) == want["requires"], path
        assert len(info["references"]) == want["references"], path
        assert set(info["units"]) == {"linear", "angular", "time"}

    each(check, files)


def test_info_text_summarises_a_scene() -> None:
    path = shared_path("corpus", "ma", "maya-usd", "test", "testSamples", "parentCmd")
    path = path / "simpleHierarchy.ma"
    want = scan(path)
    text = ok("info", path).decode()
    assert f"Maya ASCII {want['version']}" in text
    assert f"nodes: {want['nodes']} created" in text
    assert f"connections: {want['connections']} connectAttr" in text
    assert "requires: maya 2020, mayaUsdPlugin 1.0" in text


def test_info_lists_references_of_a_corpus_scene() -> None:
    path = shared_path("corpus", "ma", "maya-usd", "test", "testSamples", "rhino_rig")
    info = ok_json("info", path / "anim_001.ma")
    assert [r["namespace"] for r in info["references"]] == ["rhino_rig_030"]
    assert info["references"][0]["deferred"] is True


def test_info_dispatches_on_other_kinds_of_file() -> None:
    image = shared_path("corpus", "iff", "cortex", "image.iff")
    assert "640x480" in ok("info", image).decode()
    assert ok_json("info", image)[0]["width"] == 640
    anim = ok_json("info", ANIM)
    assert anim["curves"][0]["channel"] == "joint1.rotateX"


def test_scene_commands_refuse_other_kinds_with_usage_status() -> None:
    r = run_mayaio("ls", shared_path("corpus", "iff", "cortex", "image.iff"))
    assert r.returncode == 2
    assert b"not a Maya ASCII scene" in r.stderr


def test_a_broken_file_is_located(tmp_path: Path) -> None:
    bad = tmp_path / "bad.ma"
    bad.write_bytes(
        b'//Maya ASCII 2024 scene\ncreateNode transform -n "a";\n'
        b'\tsetAttr ".t" -type "double3" 1 2 ;\ncreateNode "b\n'
    )
    r = run_mayaio("info", bad)
    assert r.returncode == 1
    assert re.search(rb"bad\.ma:4:\d+", r.stderr), r.stderr
    # A value that does not decode is located too.
    bad.write_bytes(
        b'//Maya ASCII 2024 scene\ncreateNode transform -n "a";\n'
        b'\tsetAttr ".t" -type "double3" 1 2 ;\n'
    )
    r = run_mayaio("get", bad, "a.t")
    assert r.returncode == 1
    assert b"bad.ma:3:" in r.stderr


# --- hand-written scenes -------------------------------------------------------------------

SCENE = """//Maya ASCII 2024 scene
//Name: shot.ma
//Codeset: UTF-8
requires maya "2024";
currentUnit -l meter -a degree -t film;
fileInfo "application" "maya";
createNode transform -n "group1";
\trename -uid "11111111-0000-0000-0000-000000000001";
createNode transform -n "pCube1" -p "group1";
\tsetAttr ".t" -type "double3" 1 2 3 ;
\tsetAttr ".r" -type "double3" 0 90 0 ;
\tsetAttr ".ro" 2;
createNode mesh -n "pCubeShape1" -p "pCube1";
\tsetAttr -k off ".v";
\tsetAttr -s 4 ".vt[0:3]"  -0.5 -0.5 0.5 0.5 -0.5 0.5 -0.5 0.5 0.5 0.5 0.5 0.5;
createNode transform -n "group2";
createNode joint -n "joint1" -p "group2";
parent -s -nc -r -add "|group1|pCube1|pCubeShape1" "group2";
createNode file -n "file1";
\tsetAttr ".ftn" -type "string" "/tex/wood.exr";
createNode place2dTexture -n "place1";
createNode lambert -n "lambert2";
createNode shadingEngine -n "lambert2SG";
createNode script -n "evil";
\tsetAttr ".b" -type "string" "system(\\"touch /tmp/mayaio-was-run\\")";
\tsetAttr ".st" 1;
connectAttr "place1.o" "file1.uv";
connectAttr "file1.oc" "lambert2.c";
connectAttr "lambert2.oc" "lambert2SG.ss";
connectAttr "pCube1.t" "group2.t";
// End of shot.ma
"""


@pytest.fixture
def scene(tmp_path: Path) -> Path:
    path = tmp_path / "shot.ma"
    path.write_text(SCENE)
    return path


def test_info_on_a_written_scene(scene: Path) -> None:
    info = ok_json("info", scene)
    assert info["nodes"] == 10
    assert info["node_types"]["transform"] == 3
    assert info["connections"] == 4
    assert info["units"]["linear"] in ("m", "meter")
    [script] = info["script_nodes"]
    assert script["name"] == "evil" and script["runs_on_open"] is True
    assert "touch" in script["before"]
    assert not Path("/tmp/mayaio-was-run").exists()


def test_ls_by_type_name_and_long_paths(scene: Path) -> None:
    assert ok("ls", scene, "--type", "mesh").decode().split() == ["pCubeShape1"]
    # Derived types count: a joint is a transform.
    transforms = ok("ls", scene, "--type", "transform").decode().split()
    assert transforms == ["group1", "pCube1", "group2", "joint1"]
    exact = ok("ls", scene, "--type", "transform", "--exact-type").decode().split()
    assert "joint1" not in exact and len(exact) == 3
    assert ok("ls", scene, "--name", "p*", "--long").decode().split() == [
        "|group1|pCube1",
        "|group1|pCube1|pCubeShape1",
        "place1",
    ]
    nodes = ok_json("ls", scene, "--type", "mesh")
    assert nodes[0]["paths"] == ["|group1|pCube1|pCubeShape1", "|group2|pCubeShape1"]
    uuid = ok_json("ls", scene, "--name", "group1")[0]["uuid"]
    assert uuid == "11111111-0000-0000-0000-000000000001"


def test_ls_counts_corpus_meshes() -> None:
    def check(path: Path) -> None:
        want = scan(path)["node_types"].get("mesh", 0)
        got = ok_json("ls", path, "--type", "mesh", "--exact-type", "--origin", "created")
        assert len(got) == want, path

    files = corpus_files()
    each(check, files[:: max(1, len(files) // 20)])


def test_tree_shows_the_dag_with_instances(scene: Path) -> None:
    text = ok("tree", scene).decode().splitlines()
    assert text[0] == "group1 (transform)"
    assert text[1] == "  pCube1 (transform)"
    assert text[2].startswith("    pCubeShape1 (mesh)") and "2 parents" in text[2]
    assert "group2 (transform)" in text
    assert any(ln.startswith("  pCubeShape1 (mesh) [instance 2 of 2]") for ln in text)
    tree = ok_json("tree", scene)
    assert [t["name"] for t in tree] == ["group1", "group2"]
    under_group2 = tree[1]["children"]
    # Children in creation order: the shape was created (under pCube1) before joint1.
    assert [c["name"] for c in under_group2] == ["pCubeShape1", "joint1"]
    assert under_group2[0]["instance"] is True and under_group2[0]["parents"] == 2
    assert tree[0]["children"][0]["children"][0]["instance"] is False


def test_tree_of_a_corpus_scene_has_every_created_dag_root() -> None:
    path = shared_path("corpus", "ma", "maya-usd", "test", "testSamples", "parentCmd")
    tree = ok_json("tree", path / "simpleHierarchy.ma")
    text = (path / "simpleHierarchy.ma").read_text()
    roots = re.findall(r'^createNode transform -s -n "(\w+)";', text, re.M)
    roots += re.findall(r'^createNode transform -n "(\w+)";', text, re.M)
    assert sorted(t["name"] for t in tree) == sorted(roots)


def test_get_by_long_and_short_name_in_file_and_internal_units(scene: Path) -> None:
    assert ok("get", scene, "pCube1.t").decode().split() == ["1", "2", "3"]
    assert ok("get", scene, "pCube1.translate") == ok("get", scene, "pCube1.t")
    got = ok_json("get", scene, "pCube1.translate")
    assert got["plain"] == [1.0, 2.0, 3.0] and got["units"] == "file"
    # The file is in metres and degrees: internal units are cm and radians.
    assert ok_json("get", scene, "pCube1.t", "--internal")["plain"] == [100.0, 200.0, 300.0]
    r = ok_json("get", scene, "pCube1.rotate", "--internal")["plain"]
    assert math.isclose(r[1], math.pi / 2)
    assert ok("get", scene, "file1.fileTextureName").decode() == "/tex/wood.exr\n"
    assert ok("get", scene, "pCube1.rotateOrder").decode().split()[0] == "2"
    vt = ok("get", scene, "pCubeShape1.vt").decode().splitlines()
    assert vt[-1] == "[3] 0.5 0.5 0.5"
    # Not set in the file: the schema's default.
    assert ok_json("get", scene, "pCube1.sx")["default"] is True


def test_get_problems_and_usage(scene: Path) -> None:
    r = run_mayaio("get", scene, "pCube1.noSuchAttr")
    assert r.returncode == 1 and b"noSuchAttr" in r.stderr
    assert run_mayaio("get", scene, "nobody.t").returncode == 2
    assert run_mayaio("get", scene, "pCube1").returncode == 2


def changed_lines(before: bytes, after: bytes) -> list[tuple[bytes, bytes]]:
    a, b = before.split(b"\n"), after.split(b"\n")
    assert len(a) == len(b)
    return [(x, y) for x, y in zip(a, b) if x != y]


def test_set_changes_one_statement_and_nothing_else(scene: Path, tmp_path: Path) -> None:
    out = tmp_path / "out.ma"
    before = scene.read_bytes()
    ok("set", scene, "pCube1.translate", "4", "-5", "6.5", "-o", out)
    assert scene.read_bytes() == before
    assert changed_lines(before, out.read_bytes()) == [
        (
            b'\tsetAttr ".t" -type "double3" 1 2 3 ;',
            b'\tsetAttr ".t" -type "double3" 4 -5 6.5 ;',
        )
    ]
    assert ok("get", out, "pCube1.t").decode().split() == ["4", "-5", "6.5"]
    # Typed: a string, an enum by label, a bool.
    ok("set", scene, "file1.ftn", "/tex/new wood.exr", "-o", out)
    assert ok("get", out, "file1.ftn").decode() == "/tex/new wood.exr\n"
    ok("set", scene, "pCube1.ro", "yxz", "-o", out)
    assert ok("get", out, "pCube1.ro").decode().split()[0] == "4"
    assert run_mayaio("set", scene, "pCube1.ro", "sideways", "-o", out).returncode == 2
    assert run_mayaio("set", scene, "pCube1.t", "1", "2", "-o", out).returncode == 2


def test_set_inserts_into_the_node_block_when_unset(scene: Path) -> None:
    r = run_mayaio("set", scene, "pCube1.sx", "2", "-o", "-")
    assert r.returncode == 0, r.stderr
    before = scene.read_bytes().split(b"\n")
    after = r.stdout.split(b"\n")
    assert len(after) == len(before) + 1
    i = after.index(b'\tsetAttr ".sx" 2;')
    assert after[:i] == before[:i] and after[i + 1 :] == before[i:]
    # Right after pCube1's last statement, before its shape's createNode.
    assert after[i + 1].startswith(b'createNode mesh -n "pCubeShape1"')


def test_set_in_internal_units_writes_file_units(scene: Path, tmp_path: Path) -> None:
    out = tmp_path / "out.ma"
    ok("set", scene, "pCube1.t", "100", "250", "0", "--internal", "-o", out)
    assert ok("get", out, "pCube1.t").decode().split() == ["1", "2.5", "0"]


def test_set_refuses_to_overwrite_its_input_unless_in_place(scene: Path) -> None:
    before = scene.read_bytes()
    r = run_mayaio("set", scene, "pCube1.t", "0", "0", "0", "-o", scene)
    assert r.returncode == 2 and b"--in-place" in r.stderr
    assert run_mayaio("set", scene, "pCube1.t", "0", "0", "0").returncode == 2
    assert scene.read_bytes() == before
    ok("set", scene, "pCube1.t", "7", "8", "9", "--in-place")
    assert ok("get", scene, "pCube1.t").decode().split() == ["7", "8", "9"]
    assert len(changed_lines(before, scene.read_bytes())) == 1


def test_set_on_a_corpus_scene_keeps_every_other_byte(tmp_path: Path) -> None:
    src = shared_path("corpus", "ma", "maya-usd", "test", "testSamples", "parentCmd")
    src = src / "simpleHierarchy.ma"
    out = tmp_path / "edited.ma"
    before = src.read_bytes()
    old = ok_json("get", src, "persp.translate")["plain"]
    ok("set", src, "persp.translate", "10", "20", "30", "-o", out)
    after = out.read_bytes()
    [(was, now)] = changed_lines(before, after)
    assert b'".t"' in was and now.endswith(b" 10 20 30 ;")
    assert ok_json("get", out, "persp.t")["plain"] == [10.0, 20.0, 30.0] != old
    assert ok_json("info", out)["nodes"] == scan(src)["nodes"]
    assert run_mayaio("check", out).returncode == 0


def test_connections_direct_traversed_and_filtered(scene: Path) -> None:
    up = ok_json("connections", scene, "lambert2SG", "--upstream")
    assert [(h["source"], h["destination"]) for h in up] == [("lambert2.oc", "lambert2SG.ss")]
    deep = ok_json("connections", scene, "lambert2SG", "--upstream", "--depth", "0")
    assert [(h["node"], h["depth"]) for h in deep] == [
        ("lambert2", 1),
        ("file1", 2),
        ("place1", 3),
    ]
    assert [
        h["node"] for h in ok_json("connections", scene, "lambert2SG", "--upstream", "--depth", "2")
    ] == ["lambert2", "file1"]
    only_files = ok_json(
        "connections", scene, "lambert2SG", "--upstream", "--depth", "0", "--type", "file"
    )
    assert [h["node"] for h in only_files] == ["file1"]
    down = ok_json("connections", scene, "pCube1.t", "--downstream")
    assert [h["destination"] for h in down] == ["group2.t"]
    assert ok_json("connections", scene, "pCube1.r") == []
    text = ok("connections", scene, "file1").decode()
    assert "place1.o -> file1.uv" in text and "file1.oc -> lambert2.c" in text


def test_connections_of_a_corpus_scene_match_the_text() -> None:
    path = shared_path("corpus", "ma", "maya-usd", "test", "testSamples", "parentCmd")
    path = path / "simpleHierarchy.ma"
    text = path.read_text()
    links = re.findall(r'^connectAttr "([^".]+)\.[^"]*" "([^".]+)\.', text, re.M)
    node = links[0][1].lstrip(":")
    want = sum(1 for _, dst in links if dst.lstrip(":") == node)
    got = ok_json("connections", path, node, "--upstream")
    assert len(got) == want > 0


# --- references ----------------------------------------------------------------------------


def write_ref_scenes(tmp_path: Path) -> Path:
    (tmp_path / "lib").mkdir()
    top = tmp_path / "top.ma"
    top.write_text(
        "//Maya ASCII 2024 scene\n"
        'file -r -ns "chr" -rfn "chrRN" -typ "mayaAscii" "chr.ma";\n'
        'file -r -ns "gone" -dr 1 -rfn "goneRN" -typ "mayaAscii" "missing/prop.ma";\n'
        'requires maya "2024";\n'
        'createNode transform -n "top1";\n'
    )
    # chr.ma references top.ma back: a cycle.
    (tmp_path / "chr.ma").write_text(
        "//Maya ASCII 2024 scene\n"
        'file -r -ns "back" -rfn "backRN" -typ "mayaAscii" "top.ma";\n'
        'createNode transform -n "body";\n'
        '\tsetAttr ".t" -type "double3" 0 5 0 ;\n'
    )
    return top


def test_refs_lists_and_reports_missing_files(tmp_path: Path) -> None:
    top = write_ref_scenes(tmp_path)
    r = run_mayaio("refs", top, "--json")
    assert r.returncode == 1
    refs = json.loads(r.stdout)
    assert [x["namespace"] for x in refs] == ["chr", "gone"]
    assert refs[0]["resolved"] == str((tmp_path / "chr.ma").resolve())
    assert refs[1]["resolved"] is None and refs[1]["deferred"] is True
    assert refs[0]["references"] == []  # not read without --recursive
    r = run_mayaio("refs", top)
    assert b"MISSING" in r.stdout and b"missing/prop.ma" in r.stdout


def test_refs_recursive_reports_the_cycle(tmp_path: Path) -> None:
    top = write_ref_scenes(tmp_path)
    r = run_mayaio("refs", top, "--recursive", "--json")
    assert r.returncode == 1
    refs = json.loads(r.stdout)
    assert refs[0]["status"] == "loaded"
    [back] = refs[0]["references"]
    assert back["namespace"] == "back" and back["status"] == "cycle"
    r = run_mayaio("refs", top, "--recursive")
    assert b"CYCLE" in r.stdout and b"reference-cycle" in r.stderr
    assert b"chr.ma:2:" in r.stderr


def test_mb_references_load_recursively_like_ma_ones(tmp_path: Path) -> None:
    # The asset as a Maya binary scene, made by our own ma -> mb writer; the shot (.ma)
    # references it as Maya does (`-typ "mayaBinary"`), and a second level (.ma) under it.
    (tmp_path / "assets").mkdir()
    prop_ma = tmp_path / "prop_src.ma"
    prop_ma.write_text(
        "//Maya ASCII 2018 scene\n"
        'createNode transform -n "lid";\n'
        '\tsetAttr ".t" -type "double3" 1 2 3 ;\n'
        'createNode transform -n "hinge" -p "lid";\n'
    )
    prop_mb = tmp_path / "assets" / "prop.mb"
    ok("convert", prop_ma, prop_mb)
    assert prop_mb.read_bytes()[:4] == b"FOR8"
    shot = tmp_path / "shots" / "shot.ma"
    shot.parent.mkdir()
    shot.write_text(
        "//Maya ASCII 2018 scene\n"
        'file -r -ns "prop" -rfn "propRN" -typ "mayaBinary" "prop.mb";\n'
        'createNode transform -n "cam";\n'
    )
    refs = ok_json("refs", shot, "--recursive", "--search-path", tmp_path / "assets")
    assert refs[0]["status"] == "loaded", refs
    assert refs[0]["resolved"] == str(prop_mb.resolve())
    names = ok("ls", shot, "--references", "loaded", "--search-path", tmp_path / "assets")
    assert {"prop:lid", "prop:hinge"} <= set(names.decode().split())
    # The referenced .mb's values answer through the namespace, as a .ma reference's do.
    got = ok_json(
        "get", shot, "prop:lid.t", "--references", "loaded", "--search-path", tmp_path / "assets"
    )
    assert got["node"] == "prop:lid" and got["plain"] == [1.0, 2.0, 3.0], got


def test_refs_clean_and_found_through_search_path(tmp_path: Path) -> None:
    (tmp_path / "assets").mkdir()
    (tmp_path / "assets" / "prop.ma").write_text(
        '//Maya ASCII 2024 scene\ncreateNode transform -n "lid";\n'
    )
    shot = tmp_path / "shots" / "shot.ma"
    shot.parent.mkdir()
    shot.write_text(
        "//Maya ASCII 2024 scene\n"
        'file -r -ns "prop" -rfn "propRN" -typ "mayaAscii" "prop.ma";\n'
        'createNode transform -n "cam";\n'
    )
    assert run_mayaio("refs", shot).returncode == 1
    refs = ok_json("refs", shot, "--recursive", "--search-path", tmp_path / "assets")
    assert refs[0]["status"] == "loaded"
    assert refs[0]["resolved"] == str((tmp_path / "assets" / "prop.ma").resolve())
    # Loaded references make their nodes addressable through the namespace.
    names = ok("ls", shot, "--references", "loaded", "--search-path", tmp_path / "assets").decode()
    assert "prop:lid" in names.split()


def test_refs_of_the_corpus_scene_that_references() -> None:
    path = shared_path("corpus", "ma", "maya-usd", "test", "testSamples", "rhino_rig")
    r = run_mayaio("refs", path / "anim_001.ma", "--json")
    refs = json.loads(r.stdout)
    text = (path / "anim_001.ma").read_text()
    want = re.findall(r'^file -r -ns "([^"]+)"', text, re.M)
    assert [x["namespace"] for x in refs] == want
    assert r.returncode == (0 if all(x["resolved"] for x in refs) else 1)


# --- to-json -------------------------------------------------------------------------------


def test_to_json_of_a_written_scene(scene: Path, tmp_path: Path) -> None:
    out = tmp_path / "shot.json"
    ok("to-json", scene, "-o", out)
    doc = json.loads(out.read_text())
    nodes = {n["name"]: n for n in doc["nodes"]}
    assert nodes["pCube1"]["parents"] == ["|group1"]
    assert nodes["pCubeShape1"]["parents"] == ["|group1|pCube1", "|group2"]
    t = next(a for a in nodes["pCube1"]["attributes"] if a["plug"] == "t")
    assert t["attribute"] == "translate" and t["value"]["value"]["values"][:3] == [1, 2, 3]
    vt = next(a for a in nodes["pCubeShape1"]["attributes"] if a["plug"].startswith("vt"))
    assert vt["value"]["type"] == "elements" and vt["value"]["value"]["count"] == 4
    assert len(doc["connections"]) == 4
    assert {"source": "file1.oc", "destination": "lambert2.c"}.items() <= doc["connections"][
        1
    ].items()
    internal = json.loads(ok("to-json", scene, "--internal"))
    t = next(
        a
        for n in internal["nodes"]
        if n["name"] == "pCube1"
        for a in n["attributes"]
        if a["plug"] == "t"
    )
    assert t["value"]["value"]["values"][:3] == [100, 200, 300]


def test_to_json_of_corpus_scenes_decodes_every_value(tmp_path: Path) -> None:
    def check(path: Path) -> None:
        # Corpus files in different folders share names: one output per input.
        out = tmp_path / f"{abs(hash(str(path)))}-{path.stem}.json"
        r = run_mayaio("to-json", path, "-o", out)
        assert r.returncode == 0, (path, r.stderr)
        doc = json.loads(out.read_text())
        want = scan(path)
        created = [n for n in doc["nodes"] if n["origin"] == "created"]
        assert len(created) == want["nodes"], path
        assert len(doc["connections"]) == want["connections"], path
        set_attrs = path.read_bytes().count(b"\n\tsetAttr ")
        decoded = sum(len(n["attributes"]) for n in created)
        # Chunk runs merge into one entry each; none is an error.
        assert 0 < decoded <= set_attrs or set_attrs == 0, path
        assert not any("error" in a for n in doc["nodes"] for a in n["attributes"]), path

    files = corpus_files()
    each(check, files[:: max(1, len(files) // 30)])
