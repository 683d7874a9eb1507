"""`mayaio clean` of a .mb whose worm sits inside Maya's own configuration script node: the
CLI and :func:`mayaio.clean` write the same bytes, which are the corpus file the fixture was
made from. The fixture is built here with our own writer: the real `uifiguration` stage-one
statement (read from the infected key.ma) appended to normal.mb's
``uiConfigurationScriptNode.b``."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

import mayaio
from conftest import ROOT, run_mayaio, shared_path

UI = "uiConfigurationScriptNode"


def test_cli_and_python_cut_the_same_bytes(tmp_path: Path) -> None:
    pair = shared_path("corpus", "mb-pairs", "cpcgskill+VirusKiller_240429", "testfiles")
    key = shared_path(
        "corpus", "malware", "infected", "cpcgskill+VirusKiller_240429", "testfiles", "key.ma"
    )
    original = (pair / "normal.mb").read_bytes()
    worm = next(n for n in mayaio.scene.read(key).nodes(name="uifiguration"))["b"]
    assert worm.startswith('python("import base64;')
    scene = mayaio.scene.read(pair / "normal.mb")
    legit = scene[UI]["b"]
    scene.set_attr(UI, "b", legit + worm, type="string")
    infected = tmp_path / "infected.mb"
    scene.write(infected)
    assert infected.read_bytes()[:4] == b"FOR8"
    assert len(infected.read_bytes()) > len(original)
    assert mayaio.audit(infected)["verdict"] == "infected"

    cli_out, py_out = tmp_path / "cli.mb", tmp_path / "py.mb"
    done = run_mayaio("clean", infected, "-o", cli_out, "--json")
    assert done.returncode == 0, done.stderr
    cli = json.loads(done.stdout)
    # The record with its `excised` entries is what docs/schemas/clean.schema.json says.
    jsonschema = pytest.importorskip("jsonschema")
    schema = json.loads((ROOT / "docs" / "schemas" / "clean.schema.json").read_text())
    jsonschema.validate(cli, schema)
    py = mayaio.clean(infected, output=py_out)
    assert cli_out.read_bytes() == py_out.read_bytes() == original
    assert cli["excised"] == py["excised"]
    assert [(e["node"], e["attribute"], e["start"]) for e in py["excised"]] == [
        (UI, "b", len(legit.encode()))
    ]
    assert py["nodes"] == [] and py["verdict_after"] == "notice"
    assert mayaio.audit(py_out)["verdict"] == "notice"
