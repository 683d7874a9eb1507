"""Issue 15, animation faces: nothing dropped silently, channel names as `ls` takes them,
script nodes reported by `check`. Hand-made scenes only."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from conftest import run_mayaio

# The same leg in two namespaces, another leg, and a curve that drives nothing.
SCENE = """//Maya ASCII 2024 scene
//Name: legs.ma
//Codeset: UTF-8
requires maya "2024";
currentUnit -l centimeter -a degree -t film;
createNode transform -n "rig:IKLeg_R";
createNode transform -n "rig2:IKLeg_R";
createNode transform -n "rig:IKLeg_L";
createNode animCurveTL -n "rig_IKLeg_R_translateY";
\tsetAttr -s 2 ".ktv[0:1]"  1 0 10 5;
createNode animCurveTL -n "rig2_IKLeg_R_translateY";
\tsetAttr -s 2 ".ktv[0:1]"  1 0 10 7;
createNode animCurveTL -n "rig_IKLeg_L_translateY";
\tsetAttr -s 2 ".ktv[0:1]"  1 0 10 3;
createNode animCurveTL -n "loose";
\tsetAttr -s 2 ".ktv[0:1]"  1 0 10 1;
createNode script -n "sceneConfigurationScriptNode";
\tsetAttr ".b" -type "string" "playbackOptions -min 1 -max 10";
\tsetAttr ".st" 6;
createNode script -n "onOpen";
\tsetAttr ".b" -type "string" "import os";
\tsetAttr ".st" 1;
\tsetAttr ".stp" 1;
connectAttr "rig_IKLeg_R_translateY.o" "rig:IKLeg_R.ty";
connectAttr "rig2_IKLeg_R_translateY.o" "rig2:IKLeg_R.ty";
connectAttr "rig_IKLeg_L_translateY.o" "rig:IKLeg_L.ty";
// End of legs.ma
"""


@pytest.fixture()
def legs(tmp_path: Path) -> Path:
    p = tmp_path / "legs.ma"
    p.write_text(SCENE)
    return p


def ok(r) -> str:  # type: ignore[no-untyped-def]
    assert r.returncode == 0, r.stderr.decode()
    return r.stdout.decode()


def values(scene: Path, *names: str) -> dict[str, float]:
    out = json.loads(ok(run_mayaio("anim", "eval", scene, *names, "--at", "10", "--json")))
    return {c["channel"]: c["values"][0] for c in out["curves"]}


def test_channel_names_take_namespace_wildcards_and_unique_short_names(legs: Path) -> None:
    assert values(legs, "*:IKLeg_R.translateY") == {
        "rig:IKLeg_R.translateY": 5.0,
        "rig2:IKLeg_R.translateY": 7.0,
    }
    assert values(legs, "rig:*.translateY") == {
        "rig:IKLeg_R.translateY": 5.0,
        "rig:IKLeg_L.translateY": 3.0,
    }
    # A short name is fine where only one namespace has it ...
    assert list(values(legs, "IKLeg_L.translateY").values()) == [3.0]
    # ... and refused, with the candidates, where two have it.
    r = run_mayaio("anim", "eval", legs, "IKLeg_R.translateY", "--at", "10")
    assert r.returncode == 2
    assert b"2 curves" in r.stderr and b"rig2:IKLeg_R.translateY" in r.stderr


def test_export_lists_the_curves_it_skips(legs: Path, tmp_path: Path) -> None:
    out = tmp_path / "legs.anim"
    r = run_mayaio("anim", "export", legs, "-o", out, "--json")
    report = json.loads(ok(r))
    assert [s["curve"] for s in report["skipped"]] == ["loose"]
    assert "unconnected" in report["skipped"][0]["reason"]
    assert b"skipped loose" in r.stderr
    assert "loose" not in out.read_text()
    assert len(report["entries"]) == 3
    # Asked for, it is exported and nothing is skipped.
    report = json.loads(
        ok(run_mayaio("anim", "export", legs, "-o", out, "--unconnected", "--json"))
    )
    assert report["skipped"] == [] and len(report["entries"]) == 4


def test_import_reports_replaced_curves_only_as_replaced(legs: Path, tmp_path: Path) -> None:
    anim = tmp_path / "legs.anim"
    ok(run_mayaio("anim", "export", legs, "-o", anim))
    report = json.loads(
        ok(run_mayaio("anim", "import", legs, anim, "-o", tmp_path / "again.ma", "--json"))
    )
    assert report["created"] == []
    assert sorted(c["plug"] for c in report["replaced"]) == [
        "rig2:IKLeg_R.translateY",
        "rig:IKLeg_L.translateY",
        "rig:IKLeg_R.translateY",
    ]
    assert {c["curve"] for c in report["replaced"]} == {
        "rig_IKLeg_R_translateY",
        "rig2_IKLeg_R_translateY",
        "rig_IKLeg_L_translateY",
    }


def test_import_that_pastes_nothing_fails(legs: Path, tmp_path: Path) -> None:
    anim = tmp_path / "legs.anim"
    ok(run_mayaio("anim", "export", legs, "-o", anim))
    anim.write_text(anim.read_text().replace(" rig:", " other:").replace(" rig2:", " other2:"))
    out = tmp_path / "x.ma"
    r = run_mayaio("anim", "import", legs, anim, "-o", out, "--skip-missing")
    assert r.returncode == 1, r.stderr.decode()
    assert b"nothing pasted" in r.stderr and b"3 curves skipped" in r.stderr
    assert not out.exists()
    # One curve still finds its node: that is a (partial) success, the rest listed.
    anim.write_text(anim.read_text().replace(" other:IKLeg_L", " rig:IKLeg_L"))
    r = run_mayaio("anim", "import", legs, anim, "-o", out, "--skip-missing", "--json")
    report = json.loads(ok(r))
    assert len(report["replaced"]) == 1 and len(report["skipped"]) == 2
    assert out.exists()


def test_check_reports_script_nodes(legs: Path) -> None:
    r = run_mayaio("check", legs, "--json")
    assert r.returncode == 0, r.stdout.decode()
    [report] = json.loads(r.stdout)
    scripts = [p for p in report["problems"] if p["code"] == "script-node"]
    assert [p["severity"] for p in scripts] == ["info", "info"]
    assert "MEL" in scripts[0]["message"] and "scriptType 6" in scripts[0]["message"]
    assert "Python" in scripts[1]["message"] and "batch mode" in scripts[1]["message"]
    text = ok(run_mayaio("check", legs))
    assert text.count("script-node") == 2 or text.count("script node") == 2
    assert ok(run_mayaio("check", "--quiet", legs)) == ""


# Tangent type codes: 29 is autoCustom (evaluated); 40 is no code Maya documents.
CODES = """//Maya ASCII 2024 scene
//Name: codes.ma
//Codeset: UTF-8
requires maya "2024";
currentUnit -l centimeter -a degree -t film;
createNode animCurveTL -n "custom";
\tsetAttr -s 3 ".ktv[0:2]"  0 0 10 5 20 0;
\tsetAttr -s 3 ".kit[0:2]"  29 29 29;
\tsetAttr -s 3 ".kot[0:2]"  29 29 29;
createNode animCurveTL -n "odd";
\tsetAttr -s 2 ".ktv[0:1]"  0 0 10 5;
\tsetAttr -s 2 ".kit[0:1]"  40 40;
\tsetAttr -s 2 ".kot[0:1]"  40 40;
"""


def test_unknown_tangent_codes_warn_on_every_face(tmp_path: Path) -> None:
    import mayaio.anim

    path = tmp_path / "codes.ma"
    path.write_text(CODES)
    with pytest.warns(UserWarning, match="odd: .*40") as caught:
        curves = {c.name: c for c in mayaio.anim.from_scene(path)}
    assert len(caught) == 4  # each key and side
    assert curves["custom"].warnings == ()
    assert curves["custom"].curve.keys[1]["in_type"] == "autocustom"
    assert len(curves["odd"].warnings) == 4 and all("40" in w for w in curves["odd"].warnings)
    r = run_mayaio("anim", "info", path)
    assert r.returncode == 0, r.stderr
    assert r.stderr.count(b"odd:") == 4 and b"40" in r.stderr
