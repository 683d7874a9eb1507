"""The layering of crates/mayaio/src (issue 10): no import circle among the top-level modules,
and the file layers below the scene model.

The graph is read from the sources as text (no build needed): an edge a -> b for every
`crate::b` a file below top-level module `a` writes outside comments and string literals
(`use crate::b::..`, `crate::{b, c::..}`, a path in code, a `pub use` re-export alike).
The scene model sits over the file layers as OpenUSD's Usd sits over Sdf: `ascii` (the
lossless .ma document), `binary` (the .mb chunk tree) and `iff` never name `crate::scene`;
what both layers and the model share lives below them (`names`, `schema`, `value`).
"""

from __future__ import annotations

import re
from collections import defaultdict
from pathlib import Path

from test_module_graph import load_tool

from conftest import ROOT

SRC = ROOT / "crates" / "mayaio" / "src"

FILE_LAYERS = ("ascii", "binary", "iff")
# What the file layers and the scene model share, below both.
VOCABULARY = ("names", "schema", "value")

_CRATE_PATH = re.compile(r"(?<![\w:])crate\s*::\s*")


# One reader of Rust text: the comment and literal blanker of tools/module_graph.py.
strip = load_tool().strip_code


def _heads(text: str, at: int) -> list[str]:
    """The first segments of the path(s) starting at `at` (after `crate::`): one name, or
    every first name of a `{a, b::c, d::{e, f}}` group."""
    m = re.match(r"\s*([A-Za-z_]\w*)", text[at:])
    if m:
        return [m.group(1)]
    if not text[at:].lstrip().startswith("{"):
        return []
    start = text.index("{", at)
    depth, j, heads, item = 0, start, [], ""
    while j < len(text):
        c = text[j]
        if c == "{":
            depth += 1
            if depth == 1:
                item = ""
                j += 1
                continue
        elif c == "}":
            depth -= 1
            if depth == 0:
                heads.append(item)
                break
        elif c == "," and depth == 1:
            heads.append(item)
            item = ""
            j += 1
            continue
        if depth == 1:
            item += c
        j += 1
    names = [re.match(r"\s*([A-Za-z_]\w*)", h) for h in heads]
    return [h.group(1) for h in names if h]


def top_level_modules(src: Path) -> set[str]:
    return {p.stem for p in src.iterdir() if p.suffix == ".rs" and p.stem != "lib"} | {
        p.name for p in src.iterdir() if p.is_dir()
    }


def crate_edges(src: Path) -> dict[tuple[str, str], list[str]]:
    """(a, b) -> the file:line places where a file below `a` names `crate::b`."""
    tops = top_level_modules(src)
    edges: dict[tuple[str, str], list[str]] = defaultdict(list)
    for file in sorted(src.rglob("*.rs")):
        rel = file.relative_to(src)
        here = rel.parts[0].removesuffix(".rs")
        if here == "lib":
            continue
        code = strip(file.read_text(encoding="utf-8"))
        for m in _CRATE_PATH.finditer(code):
            line = code.count("\n", 0, m.start()) + 1
            for head in _heads(code, m.end()):
                if head in tops and head != here:
                    edges[(here, head)].append(f"{rel.as_posix()}:{line}")
    return dict(edges)


def find_cycle(edges) -> list[str] | None:
    """One import circle of the graph (a list of modules, first repeated last), or None."""
    graph: dict[str, set[str]] = defaultdict(set)
    for a, b in edges:
        graph[a].add(b)
    state: dict[str, int] = {}
    stack: list[str] = []

    def visit(node: str) -> list[str] | None:
        state[node] = 1
        stack.append(node)
        for nxt in sorted(graph[node]):
            if state.get(nxt) == 1:
                return [*stack[stack.index(nxt) :], nxt]
            if nxt not in state:
                found = visit(nxt)
                if found:
                    return found
        stack.pop()
        state[node] = 2
        return None

    for node in sorted(graph):
        if node not in state:
            found = visit(node)
            if found:
                return found
    return None


def describe(cycle: list[str], edges) -> str:
    steps = zip(cycle, cycle[1:])
    return "; ".join(f"{a} -> {b} at {', '.join(edges[(a, b)][:4])}" for a, b in steps)


def test_the_reader_sees_paths_in_code_only(tmp_path):
    src = tmp_path / "src"
    (src / "scene").mkdir(parents=True)
    (src / "ascii").mkdir()
    (src / "lib.rs").write_text("pub mod ascii;\npub mod scene;\npub mod error;\n")
    (src / "error.rs").write_text("pub struct E;\n")
    (src / "ascii" / "mod.rs").write_text(
        "//! [`crate::scene::Scene`] is above this layer.\n"
        "/* crate::scene in a block comment */\n"
        'const S: &str = "crate::scene::Scene";\n'
        "use crate::{error::E, scene};\n"
    )
    (src / "scene" / "mod.rs").write_text(
        "pub struct Scene;\nfn f() -> crate::ascii::X { todo!() }\n"
    )
    edges = crate_edges(src)
    assert set(edges) == {("ascii", "error"), ("ascii", "scene"), ("scene", "ascii")}
    assert edges[("ascii", "scene")] == ["ascii/mod.rs:4"]
    cycle = find_cycle(edges)
    assert cycle is not None and set(cycle) == {"ascii", "scene"}
    del edges[("scene", "ascii")]
    assert find_cycle(edges) is None


def test_no_import_circle_among_top_level_modules():
    edges = crate_edges(SRC)
    # the reader read the crate: many modules, many edges
    assert len({a for a, _ in edges}) >= 12
    assert ("scene", "ascii") in edges and ("binary", "iff") in edges
    cycle = find_cycle(edges)
    assert cycle is None, f"import circle among top-level modules: {describe(cycle, edges)}"


def test_file_layers_never_name_the_scene_model():
    edges = crate_edges(SRC)
    upward = {
        (layer, top): places
        for (layer, top), places in edges.items()
        if layer in FILE_LAYERS and top == "scene"
    }
    assert upward == {}, f"a file layer names crate::scene: {upward}"


def test_the_shared_vocabulary_sits_below_the_file_layers():
    edges = crate_edges(SRC)
    tops = top_level_modules(SRC)
    assert set(VOCABULARY) <= tops
    above = set(FILE_LAYERS) | {"scene"}
    upward = {k: v for k, v in edges.items() if k[0] in VOCABULARY and k[1] in above}
    assert upward == {}, f"the layer-neutral vocabulary names a layer above it: {upward}"
