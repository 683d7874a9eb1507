"""The shipped Maya node schema (crates/mayaio/data/schema/maya-nodes.json).

Two kinds of checks: the file is well formed and consistent (the loader relies on its
shape), and it covers what real files set (tools/schema/coverage.py, on the shared corpus).
"""

from __future__ import annotations

import importlib.util
import json
import re
import sys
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
    "subdivEdgeCrease",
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


def test_enums_and_flags_are_consistent() -> None:
    for name, node in types().items():
        for attr in node["attributes"]:
            where = f"{name}.{attr['long']}"
            if "enum" in attr:
                labels = list(attr["enum"].values())
                assert len(labels) == len(set(labels)), (where, "repeated enum label")
            if attr.get("usedAsFilename"):
                assert attr["type"] in {"string", "stringArray"}, where
            if attr.get("usedAsColor"):
                assert attr["type"] in VECTOR_TYPES | {"float", "compound"}, where


def test_plugin_types_have_a_plugin_and_maya_types_have_none() -> None:
    for name, node in types().items():
        parent = node["parent"]
        if parent is not None and "plugin" in types()[parent]:
            assert "plugin" in node, f"{name} derives from a plug-in type"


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
        ("parentConstraint", "tot", "linear"),
        ("parentConstraint", "rsrr", "angular"),
        ("character", "av", "angular"),
        ("clipScheduler", "st", "time"),
        ("brush", "gsc", None),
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
        ("cacheFile", "cp", "cachePath"),
        ("colorManagementGlobals", "cfp", "configFilePath"),
    ],
)
def test_path_attributes_are_marked(type_name: str, attribute: str, long_name: str) -> None:
    _, attr = names_in_chain(type_name)[attribute]
    assert attr["long"] == long_name
    assert attr["type"] == "string"
    assert attr.get("usedAsFilename") is True


@pytest.mark.parametrize(
    ("type_name", "attribute", "long_name", "type_"),
    [
        # Seen unknown on real files (issue 15).
        ("cacheFile", "cn", "cacheName", "string"),
        ("cacheFile", "cp", "cachePath", "string"),
        ("cacheFile", "sf", "startFrame", "time"),
        ("colorManagementGlobals", "cfp", "configFilePath", "string"),
        ("colorManagementGlobals", "cme", "cmEnabled", "bool"),
        ("colorManagementGlobals", "cfe", "configFileEnabled", "bool"),
        # The shipped file paired motionBlur with vbo; vbo is the samples override.
        ("mesh", "vbo", "maxVisibilitySamplesOverride", "bool"),
        ("mesh", "mb", "motionBlur", "bool"),
        ("brush", "dep", "depth", "bool"),
        ("brush", "cl1", "color1", "float3"),
        ("character", "av", "angularValues", "doubleAngle"),
        ("character", "lv", "linearValues", "doubleLinear"),
        ("parentConstraint", "tor", "targetOffsetRotate", "double3"),
        ("animClip", "ss", "sourceStart", "time"),
        ("stroke", "psc", "pressureScale", "compound"),
        ("PxrRectLight", "fbda", "featureDisplacement", "bool"),
    ],
)
def test_attribute_types(type_name: str, attribute: str, long_name: str, type_: str) -> None:
    _, attr = names_in_chain(type_name)[attribute]
    assert (attr["long"], attr["type"]) == (long_name, type_)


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
# tools/schema/coverage.py reads the corpus with its own small regex reader, independent
# of any mayaio code, so it cannot agree with a bug in the parser.

COVERAGE_TOOL = ROOT / "tools" / "schema" / "coverage.py"

# Lower bounds (the corpus grows; the figures must not fall): of the (node type, attribute)
# pairs and statements that setAttr uses under createNode in ma/, ma-anim/ and malware/.
# Measured 1778/2338 pairs (76.0%), 41377/43477 statements (95.2%); on Maya's own node
# types in the schema 575/584 pairs (98.5%) (schema15: the RenderMan for Maya parameters of
# PxrSurface, PxrPathTracer, PxrManifold2D and eight Pxr*Light shapes; controlPoint's tweak,
# surfaceShape's ignoreHwShader and boundingBoxScale).
# schema15b: nParticle and nBase (nBase's collisionFlag/selfCollide), hyperView, deformFunc's
# deformerData/handleWidth, bump2d's vertexCameraOne/Two: 1803/2338 (77.1%), 41437/43477
# (95.3%); Maya-own 600/626 (95.8%), lower than before only because nParticle now counts, with
# 21 ramp/collision pairs (bosc, rdc, igsg ...) no reachable page gives short names for.
# schema15c: those 21 (nParticle's ramps, nBase's, particle's lifespanMode/instanceData),
# pointLight.us, blendShape.dfo, nodeGraphEditorInfo.pee, timeEditor, and the lookdevKit
# colorCorrect/floatCorrect/colorComposite: 1840/2338 (78.7%), 41521/43477 (95.5%);
# Maya-own 625/627 (99.7%; left: MtoA's ai_translator on mesh and camera).
MIN_DISTINCT = 0.786
MIN_STATEMENTS = 0.955
MIN_MAYA_TYPES = 0.996


@cache
def coverage_tool():
    spec = importlib.util.spec_from_file_location("schema_coverage", COVERAGE_TOOL)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return module


@cache
def corpus_coverage():
    tool = coverage_tool()
    roots = [shared_path("corpus", d) for d in ("ma", "ma-anim", "malware")]
    return tool.measure(roots, types())


def test_corpus_reader_sees_real_files() -> None:
    cov = corpus_coverage()
    # The reader itself must work before its numbers mean anything.
    assert cov.files >= 180
    assert cov.occurrences[("transform", "t")] > 1000
    assert cov.occurrences[("mesh", "vt")] > 100
    assert ("script", "b") in cov.occurrences
    # addAttr attributes are dynamic, not schema material.
    assert not any(a == "lifespan" for t, a in cov.occurrences if t == "nParticle")


def test_corpus_attributes_resolve() -> None:
    cov = corpus_coverage()
    tool = coverage_tool()
    maya_own = {t for t, node in types().items() if "plugin" not in node}
    distinct = tool.ratio(cov.distinct())
    statements = tool.ratio(cov.statements())
    maya = tool.ratio(cov.distinct(maya_own))
    misses = [f"{t}.{a}" for t, a in cov.misses if t in maya_own]
    print(
        f"\nschema coverage: {distinct:.2%} of {len(cov.occurrences)} distinct (type, "
        f"attribute) pairs, {statements:.2%} of {sum(cov.occurrences.values())} setAttr "
        f"statements; Maya's own types {maya:.2%}, misses: {' '.join(misses)}"
    )
    assert distinct >= MIN_DISTINCT, distinct
    assert statements >= MIN_STATEMENTS, statements
    assert maya >= MIN_MAYA_TYPES, f"{maya:.2%}; misses: {misses}"


def test_coverage_tool_reports(tmp_path: Path) -> None:
    """The tool on a hand-written scene: typed, untyped and dynamic attributes."""
    scene = tmp_path / "s.ma"
    scene.write_text(
        "//Maya ASCII 2024 scene\n"
        'createNode cacheFile -n "c";\n'
        '\tsetAttr ".cp" -type "string" "./nCache/";\n'
        '\tsetAttr ".noSuchAttr" 1;\n'
        'createNode studioThing -n "s";\n'
        '\taddAttr -ci true -sn "mine" -ln "mine" -at "double";\n'
        '\tsetAttr ".mine" 2;\n'
        '\tsetAttr ".ihi" 0;\n'
        '\tsetAttr ".tx" 1;\n'
        "select -ne :defaultColorMgtGlobals;\n"
        '\tsetAttr ".cfp" -type "string" "c.ocio";\n',
        encoding="utf-8",
    )
    tool = coverage_tool()
    cov = tool.measure([scene], types())
    assert cov.files == 1
    assert cov.misses == [("cacheFile", "noSuchAttr"), ("studioThing", "tx")]
    assert cov.distinct() == (2, 4)
    with_defaults = tool.measure([scene], types(), with_defaults=True)
    assert ("colorManagementGlobals", "cfp") in with_defaults.typed
    assert tool.main([str(scene), "--json"]) == 0
    assert tool.main([str(tmp_path / "missing")]) == 2
