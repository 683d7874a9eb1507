"""The shipped Maya node schema (crates/mayaio/data/schema/maya-nodes.json).

Two kinds of checks: the file is well formed (the loader relies on its shape), and it
covers what real files set. The coverage check reads the shared corpus with its own small
regex reader, independent of any mayaio code, so it cannot agree with a bug in the parser.
"""

from __future__ import annotations

import json
import re
from collections import Counter
from collections.abc import Iterator
from functools import cache
from pathlib import Path

import pytest

from conftest import ROOT, shared_path

SCHEMA_PATH = ROOT / "crates" / "mayaio" / "data" / "schema" / "maya-nodes.json"

# Maya's attribute types (addAttr -at) and data types (addAttr -dt / setAttr -type).
NUMERIC_TYPES = {
    "bool", "byte", "char", "short", "long", "enum", "float", "double",
    "doubleLinear", "doubleAngle", "floatLinear", "floatAngle", "time",
}  # fmt: skip
VECTOR_TYPES = {
    "float2", "float3", "double2", "double3", "double4", "long2", "long3", "short2",
    "short3",
}  # fmt: skip
OTHER_TYPES = {"string", "matrix", "fltMatrix", "message", "compound", "generic"}
DATA_TYPES = {
    "mesh", "nurbsCurve", "nurbsSurface", "nurbsTrimface", "lattice", "subd",
    "Int32Array", "doubleArray", "floatArray", "pointArray", "vectorArray",
    "stringArray", "matrixArray", "componentList", "attributeAlias", "polyFaces",
    "dataPolyComponent", "dataReferenceEdits", "sceneEdits", "sphere", "cone",
    "reflectanceRGB", "spectrumRGB", "characterMapping", "dynArrayAttrsData",
}  # fmt: skip
ALL_TYPES = NUMERIC_TYPES | VECTOR_TYPES | OTHER_TYPES | DATA_TYPES

UNIT_OF_TYPE = {
    "doubleLinear": "linear",
    "floatLinear": "linear",
    "doubleAngle": "angular",
    "floatAngle": "angular",
    "time": "time",
}
ATTRIBUTE_KEYS = {
    "long", "short", "type", "unit", "multi", "parent", "children", "default", "enum",
    "keyable", "storable", "readable", "writable", "usedAsColor", "usedAsFilename",
}  # fmt: skip
FLAG_KEYS = {"multi", "keyable", "storable", "readable", "writable", "usedAsColor",
             "usedAsFilename"}  # fmt: skip
TYPE_KEYS = {"parent", "abstract", "attributes", "plugin"}

# Inherited names a type deliberately redefines. Maya allows it only for a handful of
# plug-in nodes; the shipped schema needs none, and any future entry must say why.
DOCUMENTED_OVERRIDES: dict[tuple[str, str], str] = {}

# Coverage floor for (node type, attribute) pairs the corpus sets on types the schema knows.
MIN_COVERAGE = 0.97


@cache
def schema() -> dict:
    return json.loads(SCHEMA_PATH.read_text(encoding="utf-8"))


def types() -> dict[str, dict]:
    return schema()["types"]


def chain(type_name: str) -> list[str]:
    """The type and its ancestors, nearest first."""
    out: list[str] = []
    current: str | None = type_name
    while current is not None:
        out.append(current)
        current = types()[current]["parent"]
    return out


def names_in_chain(type_name: str) -> dict[str, tuple[str, dict]]:
    """Every long and short name reachable from a type -> (declaring type, attribute)."""
    found: dict[str, tuple[str, dict]] = {}
    for owner in reversed(chain(type_name)):
        for attr in types()[owner]["attributes"]:
            for name in {attr["long"], attr["short"]}:
                found[name] = (owner, attr)
    return found


# ---- well-formed ------------------------------------------------------------------


def test_top_level_shape() -> None:
    data = schema()
    assert set(data) == {"format", "source", "types"}
    assert data["format"] == 1
    assert isinstance(data["source"], str) and "Maya" in data["source"]
    assert isinstance(data["types"], dict) and len(data["types"]) >= 100


def test_types_are_well_formed() -> None:
    for name, node in types().items():
        assert re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", name), name
        assert set(node) <= TYPE_KEYS, (name, set(node) - TYPE_KEYS)
        assert {"parent", "abstract", "attributes"} <= set(node), name
        assert node["parent"] is None or isinstance(node["parent"], str), name
        assert isinstance(node["abstract"], bool), name
        assert isinstance(node["attributes"], list), name
        if "plugin" in node:
            assert isinstance(node["plugin"], str) and node["plugin"], name


def test_attributes_are_well_formed() -> None:
    for name, node in types().items():
        for attr in node["attributes"]:
            where = f"{name}.{attr.get('long')}"
            assert set(attr) <= ATTRIBUTE_KEYS, (where, set(attr) - ATTRIBUTE_KEYS)
            for key in ("long", "short", "type"):
                assert isinstance(attr.get(key), str) and attr[key], (where, key)
            assert re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", attr["long"]), where
            assert re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", attr["short"]), where
            assert attr["type"] in ALL_TYPES, (where, attr["type"])
            expected_unit = UNIT_OF_TYPE.get(attr["type"])
            if expected_unit is not None:
                assert attr.get("unit") == expected_unit, (where, attr.get("unit"))
            else:
                assert attr.get("unit") in (None, "linear", "angular", "time"), where
                if attr["type"] not in VECTOR_TYPES and attr["type"] != "compound":
                    assert attr.get("unit") is None, (where, "unit on a unitless type")
            for flag in FLAG_KEYS & set(attr):
                assert isinstance(attr[flag], bool), (where, flag)
            if "enum" in attr:
                assert attr["type"] == "enum", where
                assert attr["enum"], where
                for index, label in attr["enum"].items():
                    assert re.fullmatch(r"-?\d+", index), (where, index)
                    assert isinstance(label, str) and label, (where, index)
            if "default" in attr:
                check_default(where, attr)


def check_default(where: str, attr: dict) -> None:
    value, kind = attr["default"], attr["type"]
    if kind == "bool":
        assert isinstance(value, bool), where
    elif kind in {"byte", "char", "short", "long", "enum"}:
        assert isinstance(value, int) and not isinstance(value, bool), where
        if kind == "enum" and "enum" in attr:
            assert str(value) in attr["enum"], (where, value)
    elif kind in NUMERIC_TYPES:
        assert isinstance(value, (int, float)) and not isinstance(value, bool), where
    elif kind == "string":
        assert isinstance(value, str), where
    else:
        pytest.fail(f"{where}: a default on a {kind} attribute is not supported")


def test_parents_exist_and_have_no_cycles() -> None:
    roots = [name for name, node in types().items() if node["parent"] is None]
    assert roots == ["node"], roots
    for name, node in types().items():
        assert node["parent"] is None or node["parent"] in types(), (name, node["parent"])
        seen: set[str] = set()
        current: str | None = name
        while current is not None:
            assert current not in seen, f"cycle through {name}"
            seen.add(current)
            current = types()[current]["parent"]


def test_compound_links_agree() -> None:
    for name, node in types().items():
        by_long = {attr["long"]: attr for attr in node["attributes"]}
        for attr in node["attributes"]:
            where = f"{name}.{attr['long']}"
            for child in attr.get("children", []):
                assert child in by_long, (where, child)
                assert by_long[child].get("parent") == attr["long"], (where, child)
            if "parent" in attr:
                owner = by_long.get(attr["parent"])
                assert owner is not None, (where, attr["parent"])
                assert attr["long"] in owner.get("children", []), where
                assert owner["type"] in VECTOR_TYPES | {"compound"}, where
            if attr.get("children"):
                assert attr["type"] in VECTOR_TYPES | {"compound"}, where
                assert len(attr["children"]) == len(set(attr["children"])), where


def test_names_are_unique_along_each_inheritance_chain() -> None:
    for name in types():
        seen: dict[str, str] = {}
        for owner in reversed(chain(name)):
            for attr in types()[owner]["attributes"]:
                for label in {attr["long"], attr["short"]}:
                    if label in seen and (owner, label) not in DOCUMENTED_OVERRIDES:
                        pytest.fail(f"{name}: {label!r} on {owner} repeats {seen[label]}'s name")
                    seen[label] = f"{owner}.{attr['long']}"


def test_abstract_types_have_concrete_descendants() -> None:
    parents = {node["parent"] for node in types().values()}
    for name, node in types().items():
        if node["abstract"]:
            assert name in parents, f"abstract {name} has no subtype"


# ---- content the issue asks for ------------------------------------------------------

REQUIRED_TYPES = [
    "node", "containerBase", "entity", "dagNode", "transform", "joint", "shape",
    "geometryShape", "deformableShape", "controlPoint", "surfaceShape", "mesh",
    "curveShape", "nurbsCurve", "nurbsSurface", "locator", "camera", "animCurve",
    "animCurveTL", "animCurveTA", "animCurveTT", "animCurveTU", "animCurveUL",
    "animCurveUA", "animCurveUT", "animCurveUU", "file", "psdFileTex", "movie", "audio",
    "imagePlane", "reference", "light", "renderLight", "nonAmbientLightShapeNode",
    "nonExtendedLightShapeNode", "pointLight", "spotLight", "directionalLight",
    "areaLight", "ambientLight", "volumeLight", "lambert", "reflect", "blinn", "phong",
    "phongE", "surfaceShader", "standardSurface", "openPBRSurface", "shadingEngine",
    "objectSet", "materialInfo", "place2dTexture", "displacementShader", "bump2d",
    "script", "expression", "groupId", "groupParts", "displayLayer", "renderLayer",
    "polyCube", "polySphere", "polyPlane", "polyCone", "polyCylinder", "polyTorus",
    "skinCluster", "blendShape", "tweak", "dagPose", "AlembicNode", "gpuCache",
    "aiStandIn",
]  # fmt: skip


@pytest.mark.parametrize("type_name", REQUIRED_TYPES)
def test_required_type_present(type_name: str) -> None:
    assert type_name in types()


@pytest.mark.parametrize(
    ("type_name", "attribute", "unit"),
    [
        ("transform", "tx", "linear"),
        ("transform", "rotateY", "angular"),
        ("transform", "rpt", "linear"),
        ("joint", "jo", "angular"),
        ("joint", "jointOrientZ", "angular"),
        ("joint", "radi", None),
        ("mesh", "vt", "linear"),
        ("mesh", "vx", "linear"),
        ("mesh", "ed", None),
        ("mesh", "fc", None),
        ("mesh", "uvst", None),
        ("mesh", "n", None),
        ("mesh", "pt", "linear"),
        ("animCurveTL", "kv", "linear"),
        ("animCurveTA", "kv", "angular"),
        ("animCurveTT", "kv", "time"),
        ("animCurveTU", "kt", "time"),
        ("animCurveUL", "kt", None),
        ("animCurveTL", "kix", None),
        ("animCurveTA", "wgt", None),
        ("camera", "fl", None),
        ("camera", "coi", "linear"),
        ("spotLight", "ca", "angular"),
    ],
)
def test_units(type_name: str, attribute: str, unit: str | None) -> None:
    _, attr = names_in_chain(type_name)[attribute]
    assert attr.get("unit") == unit


@pytest.mark.parametrize(
    ("type_name", "attribute", "long_name"),
    [
        ("file", "ftn", "fileTextureName"),
        ("psdFileTex", "ftn", "fileTextureName"),
        ("movie", "ftn", "fileTextureName"),
        ("imagePlane", "imn", "imageName"),
        ("reference", "fn", "fileNames"),
        ("audio", "f", "filename"),
        ("AlembicNode", "fn", "abc_File"),
        ("gpuCache", "cfn", "cacheFileName"),
        ("aiStandIn", "dso", "dso"),
    ],
)
def test_path_attributes_are_marked(type_name: str, attribute: str, long_name: str) -> None:
    _, attr = names_in_chain(type_name)[attribute]
    assert attr["long"] == long_name
    assert attr["type"] == "string"
    assert attr.get("usedAsFilename") is True


def test_plugin_types_name_their_plugin() -> None:
    assert types()["AlembicNode"]["plugin"] == "AbcImport"
    assert types()["gpuCache"]["plugin"] == "gpuCache"
    assert types()["aiStandIn"]["plugin"] == "mtoa"
    assert "plugin" not in types()["transform"]


def test_enums_resolve() -> None:
    _, ro = names_in_chain("joint")["ro"]
    assert ro["enum"]["3"] == "xzy"
    _, tan = names_in_chain("animCurveTA")["tan"]
    assert tan["enum"]["18"] == "auto"
    _, st = names_in_chain("script")["st"]
    assert st["enum"]["1"] == "Open/Close"


# ---- corpus coverage -------------------------------------------------------------------

CREATE_NODE = re.compile(r"^createNode\s+(\S+)")
SET_ATTR = re.compile(r'^\s+setAttr\b[^"]*"\.([^"]+)"')
ADD_ATTR = re.compile(r"^\s+addAttr\b(.*)")
ADD_ATTR_NAMES = re.compile(r'-(?:ln|longName|sn|shortName)\s+"([^"]+)"')


def corpus_pairs(root: Path) -> Iterator[tuple[str, str, str]]:
    """(node type, first attribute name, file) for every setAttr under a createNode,
    skipping the node's own addAttr attributes (dynamic, so not the schema's business)."""
    for path in sorted(root.rglob("*.ma")):
        node_type: str | None = None
        dynamic: set[str] = set()
        for line in path.read_bytes().decode("latin-1").splitlines():
            created = CREATE_NODE.match(line)
            if created:
                node_type, dynamic = created.group(1), set()
                continue
            if not line[:1].isspace():
                # Any other top-level statement ends the node's block (comments do not).
                if line.strip() and not line.startswith("//"):
                    node_type = None
                continue
            if node_type is None:
                continue
            added = ADD_ATTR.match(line)
            if added:
                dynamic.update(ADD_ATTR_NAMES.findall(added.group(1)))
                continue
            setattr_ = SET_ATTR.match(line)
            if setattr_:
                first = re.split(r"[.\[]", setattr_.group(1), maxsplit=1)[0]
                if first and first not in dynamic:
                    yield node_type, first, path.name


def test_corpus_reader_sees_real_files() -> None:
    root = shared_path("corpus", "ma")
    pairs = Counter((t, a) for t, a, _ in corpus_pairs(root))
    # The reader itself must work before its numbers mean anything.
    assert pairs[("transform", "t")] > 1000
    assert pairs[("mesh", "vt")] > 100
    assert ("script", "b") in pairs


def test_corpus_attributes_resolve() -> None:
    root = shared_path("corpus", "ma")
    occurrences: Counter[tuple[str, str]] = Counter()
    for node_type, attribute, _ in corpus_pairs(root):
        if node_type in types():
            occurrences[(node_type, attribute)] += 1
    assert occurrences, "no corpus node has a type the schema knows"
    lookup = {name: names_in_chain(name) for name in {t for t, _ in occurrences}}
    misses = sorted(pair for pair in occurrences if pair[1] not in lookup[pair[0]])
    distinct = 1 - len(misses) / len(occurrences)
    weighted = 1 - sum(occurrences[p] for p in misses) / sum(occurrences.values())
    report = ", ".join(f"{t}.{a}" for t, a in misses)
    print(
        f"\nschema coverage: {len(occurrences) - len(misses)}/{len(occurrences)} distinct "
        f"(type, attribute) pairs = {distinct:.2%}; "
        f"{weighted:.2%} of {sum(occurrences.values())} setAttr statements; misses: {report}"
    )
    assert distinct >= MIN_COVERAGE, f"distinct coverage {distinct:.2%}; misses: {report}"
    assert weighted >= MIN_COVERAGE, f"weighted coverage {weighted:.2%}; misses: {report}"
