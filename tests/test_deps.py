"""mayaio.deps / mayaio.repath and their CLI: typed records, the Deadline Cloud
asset_references.yaml parsed by a YAML reader, exit codes, the repath log, corpus scenes
repathed there and back."""

from __future__ import annotations

import hashlib
import json
import subprocess
from pathlib import Path

import pytest
import yaml

import mayaio
from conftest import mayaio_exe, run_mayaio, shared_path


def make_tree(root: Path) -> Path:
    for rel in [
        "sourceimages/t.1001.exr",
        "sourceimages/t.1002.exr",
        "sourceimages/wood.png",
        "sourceimages/wood.tx",
        "plates/p.0001.png",
        "plates/p.0002.png",
        "cache/a.abc",
        "scenes/ref.ma",
    ]:
        p = root / rel
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_bytes(b"x")
    (root / "workspace.mel").write_text('workspace -fr "sourceImages" "sourceimages";\n')
    scene = root / "scenes" / "shot.ma"
    scene.write_text(
        "//Maya ASCII 2024 scene\n//Codeset: UTF-8\n"
        f'file -r -ns "r" -dr 1 -rfn "rRN" -typ "mayaAscii" "{root}/scenes/ref.ma";\n'
        'requires maya "2024";\n'
        'createNode file -n "udim";\n'
        f'\tsetAttr ".ftn" -type "string" "{root}/sourceimages/t.<UDIM>.exr";\n'
        'createNode file -n "wood";\n'
        '\tsetAttr ".ftn" -type "string" "sourceimages/wood.png";\n'
        'createNode imagePlane -n "plate";\n'
        f'\tsetAttr ".imn" -type "string" "{root}/plates/p.0001.png";\n'
        '\tsetAttr ".ufe" yes;\n'
        'createNode AlembicNode -n "abc";\n'
        f'\tsetAttr ".fn" -type "string" "{root}/cache/a.abc";\n'
        'createNode gpuCache -n "gone";\n'
        f'\tsetAttr ".cfn" -type "string" "{root}/cache/missing.abc";\n'
    )
    return scene


def test_deps_records_and_asset_references(tmp_path: Path) -> None:
    scene = make_tree(tmp_path)
    r = mayaio.deps(scene, project=tmp_path, sidecars=True)
    by = {d.node: d for d in r.dependencies}
    assert isinstance(by["udim"], mayaio.jobs.Dependency)
    assert by["udim"].tiles == ["1001", "1002"]
    assert len(by["udim"].resolved) == 2
    assert by["wood"].exists and by["wood"].sidecars
    assert by["plate"].frames == [1, 2]
    assert by["rRN"].deferred and by["rRN"].kind == "reference"
    assert by["gone"].missing and r.missing == 1
    refs = yaml.safe_load(r.asset_references_yaml)["assetReferences"]
    files = set(refs["inputs"]["filenames"])
    assert str(tmp_path / "sourceimages" / "t.1002.exr") in files
    assert str(tmp_path / "plates" / "p.0002.png") in files
    assert str(tmp_path / "sourceimages" / "wood.tx") in files
    assert any(p.endswith("missing.abc") for p in refs["referencedPaths"])
    assert refs["outputs"]["directories"] == []
    # Bytes work too (relative paths resolve through the project only).
    rb = mayaio.deps(scene.read_bytes(), project=tmp_path)
    assert {d.node for d in rb.dependencies} == set(by)


def test_asset_references_are_absolute_from_relative_inputs(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    # A submitter runs deps on relative names; the job bundle is read from elsewhere, so
    # every file and directory it lists is absolute (the dependencies keep their own form).
    scene = make_tree(tmp_path / "proj")
    monkeypatch.chdir(tmp_path)
    rel_scene = Path("proj") / "scenes" / scene.name
    out = tmp_path / "asset_references.yaml"
    p = subprocess.run(
        [*mayaio_exe(), "deps", str(rel_scene), "--project", "proj", "--asset-references", out],
        capture_output=True,
        timeout=600,
    )
    assert p.returncode == 1, p.stderr
    inputs = yaml.safe_load(out.read_text())["assetReferences"]["inputs"]
    assert inputs["filenames"], inputs
    assert all(Path(f).is_absolute() for f in inputs["filenames"] + inputs["directories"])
    assert str(tmp_path / "proj" / "sourceimages" / "wood.png") in inputs["filenames"]
    assert str(tmp_path / rel_scene) in inputs["filenames"]
    # The Python face gives the same file.
    r = mayaio.deps(rel_scene, project="proj")
    py_inputs = yaml.safe_load(r.asset_references_yaml)["assetReferences"]["inputs"]
    assert py_inputs == inputs


def test_deps_cli_json_yaml_and_exit_codes(tmp_path: Path) -> None:
    scene = make_tree(tmp_path)
    out = tmp_path / "asset_references.yaml"
    p = run_mayaio("deps", scene, "--json", "--project", tmp_path, "--asset-references", out)
    assert p.returncode == 1, p.stderr  # one missing file
    reports = json.loads(p.stdout)
    assert reports[0]["missing"] == 1
    doc = yaml.safe_load(out.read_text())
    assert set(doc["assetReferences"]) == {"inputs", "outputs", "referencedPaths"}
    assert set(doc["assetReferences"]["inputs"]) == {"filenames", "directories"}
    listed = {d["written"] for d in reports[0]["dependencies"]}
    for d in reports[0]["dependencies"]:
        if d["exists"]:
            for f in d["resolved"]:
                assert f in doc["assetReferences"]["inputs"]["filenames"]
    assert len(listed) == 6
    p = run_mayaio("deps", scene, "--missing-only", "--project", tmp_path)
    assert p.returncode == 1 and b"MISSING" in p.stdout and b"udim" not in p.stdout
    (tmp_path / "cache" / "missing.abc").write_bytes(b"x")
    assert run_mayaio("deps", scene, "--project", tmp_path).returncode == 0
    assert run_mayaio("deps", tmp_path / "nope.ma").returncode == 2


def test_repath_report_write_log_and_back(tmp_path: Path) -> None:
    scene = make_tree(tmp_path)
    before = scene.read_bytes()
    rules = tmp_path / "rules.json"
    rules.write_text(
        json.dumps(
            {
                "version": "pathmapping-1.0",
                "path_mapping_rules": [
                    {
                        "source_path_format": "POSIX",
                        "source_path": str(tmp_path),
                        "destination_path": "Z:\\proj",
                    }
                ],
            }
        )
    )
    # Report only by default.
    p = run_mayaio("repath", scene, "--rules", rules)
    assert p.returncode == 0, p.stderr
    assert b"would change" in p.stdout and scene.read_bytes() == before
    out = tmp_path / "out.ma"
    log = tmp_path / "log.jsonl"
    p = run_mayaio("repath", scene, "--rules", rules, "-o", out, "--log", log)
    assert p.returncode == 0, p.stderr
    text = out.read_text()
    assert '"Z:\\\\proj\\\\cache\\\\a.abc"' in text
    assert '"sourceimages/wood.png"' in text  # relative: no rule applies
    lines = [json.loads(x) for x in log.read_text().splitlines()]
    assert len(lines) == 5 and all(len(x["sha256_after"]) == 64 for x in lines)
    # Without a log or JSON no hash is computed; the bytes are the same. With JSON the
    # hashes are those of the input and of the bytes written (hashed as they are written).
    plain, shown = tmp_path / "plain.ma", tmp_path / "shown.ma"
    assert run_mayaio("repath", scene, "--rules", rules, "-o", plain).returncode == 0
    p = run_mayaio("repath", scene, "--rules", rules, "-o", shown, "--json")
    assert p.returncode == 0, p.stderr
    (report,) = json.loads(p.stdout)
    assert plain.read_bytes() == shown.read_bytes() == out.read_bytes()
    assert report["sha256_before"] == hashlib.sha256(before).hexdigest()
    assert report["sha256_after"] == hashlib.sha256(out.read_bytes()).hexdigest()
    assert lines[0]["sha256_after"] == report["sha256_after"]
    (dry,) = json.loads(run_mayaio("repath", scene, "--rules", rules, "--json").stdout)
    assert (dry["sha256_before"], dry["sha256_after"]) == (
        report["sha256_before"],
        report["sha256_after"],
    )
    back = mayaio.repath(out, [f"Z:\\proj={tmp_path}"])
    assert back.data == before
    assert len(back.changes) == 5
    # In place.
    p = run_mayaio("repath", out, "--map", f"Z:\\proj={tmp_path}", "--in-place")
    assert p.returncode == 0 and out.read_bytes() == before
    assert run_mayaio("repath", scene).returncode == 2  # no rules


def test_corpus_repath_there_and_back() -> None:
    corpus = shared_path("corpus", "ma")
    n = 0
    for f in sorted(corpus.rglob("*.ma"))[:60]:
        data = f.read_bytes()
        try:
            there = mayaio.repath(data, rules=[[{"regex": "^(.+)$", "replacement": "/rt/$1"}]])
        except mayaio.FormatError:
            continue
        assert there.data is not None
        if not there.changes:
            assert there.data == data
            continue
        back = mayaio.repath(there.data, rules=[[{"regex": "^/rt/(.*)$", "replacement": "$1"}]])
        assert back.data == data, f
        n += 1
    if n == 0:
        pytest.skip("no corpus scene with path values in the first 60")
