"""No import circles among the files of crates/mayaio/src/ascii and scene (issue 10).

tools/module_graph.py reads the crate's sources as text and gives the strongly connected
components of its module graph; every component among ascii/ and scene/ files must lie
inside one of the allowed ones below. The tool itself is checked on small made-up crates
first, so that a broken resolver cannot pass the real check by finding nothing.
"""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

from conftest import ROOT

TOOL = ROOT / "tools" / "module_graph.py"

# The one circle allowed: the loader's recursion into references. A scene holds its
# references and a loaded reference holds its scene (scene/mod.rs <-> scene/references.rs);
# reading a .ma file runs the loader (scene/ma/load.rs), which feeds the model builder
# (scene/build.rs), which loads each `file -r` it meets as a scene of its own
# (scene/references.rs -> Scene::load -> scene/ma/load.rs) before the statements after it are
# read, because those may name the referenced nodes. A .mb scene is loaded the same way: its
# chunk loader (scene/mb/load.rs) feeds the same model builder, and a `.mb` reference is read
# by the same recursion.
ALLOWED = [
    {
        "scene/ma/load.rs",
        "scene/mb/load.rs",
        "scene/build.rs",
        "scene/mod.rs",
        "scene/references.rs",
    },
]


def load_tool():
    spec = importlib.util.spec_from_file_location("module_graph", TOOL)
    assert spec and spec.loader
    module = importlib.util.module_from_spec(spec)
    sys.modules["module_graph"] = module
    spec.loader.exec_module(module)
    return module


def write_crate(root: Path, files: dict[str, str]) -> Path:
    src = root / "src"
    for name, text in files.items():
        path = src / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, encoding="utf-8")
    return src


def test_tool_finds_a_circle_through_super_and_crate_paths(tmp_path):
    mg = load_tool()
    src = write_crate(
        tmp_path,
        {
            "lib.rs": "pub mod scene;\npub mod ascii;\n",
            "scene/mod.rs": "mod a;\nmod b;\nmod c;\npub use a::A;\n",
            "scene/a.rs": "use super::b::B;\npub struct A(B);\n",
            # a path in code, not a use line, closes the circle
            "scene/b.rs": "pub struct B;\nfn f() { let _ = crate::scene::c::C; }\n",
            "scene/c.rs": "// use super::a::A; (a comment is not an edge)\n"
            'pub struct C;\nconst S: &str = "super::a::A";\n'
            "fn g(_: &super::A) {}\n",
            "ascii/mod.rs": "pub struct D;\n",
        },
    )
    result = mg.analyse(src)
    assert result["files"] == [["scene/a.rs", "scene/b.rs", "scene/c.rs"]]
    assert result["top"] == []


def test_tool_follows_re_exports_and_skips_tests(tmp_path):
    mg = load_tool()
    src = write_crate(
        tmp_path,
        {
            "lib.rs": "pub mod scene;\npub mod ascii;\n",
            # mod.rs re-exports its children; the children use each other through it.
            "scene/mod.rs": "mod a;\nmod b;\npub use a::A;\npub use b::B;\n",
            "scene/a.rs": "pub struct A;\n#[cfg(test)]\nmod tests {\n    use super::super::B;\n}\n",
            "scene/b.rs": "use crate::scene::A;\npub struct B(A);\n",
            # the .ma layer naming a scene type, and the scene naming the layer: a circle
            # between the two top-level modules, none between files
            "ascii/mod.rs": "pub fn load(_: &crate::scene::B) {}\n",
            "scene/c.rs": "",
        },
    )
    result = mg.analyse(src)
    assert result["files"] == []
    assert ("scene/b.rs", "scene/a.rs") in result["file_edges"]
    assert ("scene/a.rs", "scene/b.rs") not in result["file_edges"]
    assert ("ascii/mod.rs", "scene/b.rs") in result["file_edges"]


def test_no_circles_among_ascii_and_scene_files():
    mg = load_tool()
    result = mg.analyse(ROOT / "crates" / "mayaio" / "src")
    # the tool read the crate: the layers have many files and edges between them
    assert len({a for a, _ in result["file_edges"]}) >= 40
    outside = [c for c in result["files"] if not any(set(c) <= allowed for allowed in ALLOWED)]
    why = {
        f"{a} -> {b}": places[:3]
        for comp in outside
        for (a, b), places in result["file_edges"].items()
        if a in comp and b in comp
    }
    assert outside == [], f"import circles among ascii/ and scene/ files: {outside}; {why}"
