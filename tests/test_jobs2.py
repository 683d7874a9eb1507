"""diff, textconv, requires, downgrade and check --rules: the Python faces and the CLI give
the same reports (one library underneath), exit codes, the write convention, git use."""

from __future__ import annotations

import json
import shlex
import shutil
import subprocess
from pathlib import Path

import pytest

import mayaio
from conftest import ROOT, mayaio_exe, run_mayaio, shared_path

SCENE = """//Maya ASCII 2024 scene
//Name: a.ma
//Codeset: UTF-8
requires maya "2024";
requires "stereoCamera" "10.0";
requires -nodeType "aiOptions" "mtoa" "5.3.1";
currentUnit -l centimeter -a degree -t film;
fileInfo "product" "Maya 2024";
createNode transform -n "pCube1";
\trename -uid "11111111-0000-0000-0000-000000000001";
\tsetAttr ".tx" 5;
createNode aiOptions -s -n "defaultArnoldRenderOptions";
createNode unknown -n "mentalrayGlobals";
connectAttr "pCube1.tx" "defaultArnoldRenderOptions.aaseed";
// End of a.ma
"""


@pytest.fixture
def scene(tmp_path: Path) -> Path:
    p = tmp_path / "a.ma"
    p.write_text(SCENE, newline="\n")
    return p


def edited(tmp_path: Path, old: str, new: str, name: str = "b.ma") -> Path:
    p = tmp_path / name
    p.write_text(SCENE.replace(old, new), newline="\n")
    return p


def test_diff_same_and_different(scene: Path, tmp_path: Path) -> None:
    assert all(not v for k, v in mayaio.diff(scene, scene).items() if isinstance(v, list))
    b = edited(tmp_path, '".tx" 5', '".tx" 5.25')
    r = mayaio.diff(scene, b)
    assert [(a["node"], a["plug"], a["old"], a["new"]) for a in r["attributes"]] == [
        ("|pCube1", "tx", "5", "5.25")
    ]
    assert all(not mayaio.diff(scene, b, tolerance=0.5)[k] for k in ("attributes", "header"))
    # The CLI: exit 0 / 1 / 2 and the same JSON as Python.
    assert run_mayaio("diff", scene, scene).returncode == 0
    p = run_mayaio("diff", scene, b, "--json")
    assert p.returncode == 1
    assert json.loads(p.stdout) == {**r, "a": str(scene), "b": str(b)}
    text = run_mayaio("diff", scene, b)
    assert text.returncode == 1
    assert b"~ attr |pCube1.tx: 5 -> 5.25" in text.stdout
    assert run_mayaio("diff", scene, tmp_path / "missing.ma").returncode == 2
    assert run_mayaio("diff", scene, b, "--tolerance", "-1").returncode == 2
    with pytest.raises(ValueError):
        mayaio.diff(scene, b, tolerance=-1)


def test_rename_with_uuid_is_one_rename(scene: Path, tmp_path: Path) -> None:
    b = edited(tmp_path, '"pCube1"', '"box"').read_text()
    b = b.replace('"pCube1.tx"', '"box.tx"')
    (tmp_path / "b.ma").write_text(b, newline="\n")
    r = mayaio.diff(scene, tmp_path / "b.ma")
    assert [(n["old"], n["new"], n["matched_by"]) for n in r["nodes_renamed"]] == [
        ("|pCube1", "|box", "uuid")
    ]
    assert not r["connections_added"] and not r["connections_removed"]


def test_textconv_and_git(scene: Path, tmp_path: Path) -> None:
    text = mayaio.textconv(scene)
    assert text.startswith("maya 2024\n")
    assert "node |pCube1 transform uuid=11111111-0000-0000-0000-000000000001\n" in text
    cli = run_mayaio("textconv", scene)
    assert cli.returncode == 0 and cli.stdout.decode() == text
    git = shutil.which("git")
    if not git:
        pytest.skip("git not found")
    exe = " ".join(shlex.quote(w) for w in mayaio_exe())
    repo = tmp_path / "repo"
    repo.mkdir()

    def g(*args: str) -> subprocess.CompletedProcess[bytes]:
        return subprocess.run([git, "-C", str(repo), *args], capture_output=True, check=True)

    g("init", "-q")
    g("config", "user.email", "t@example.com")
    g("config", "user.name", "t")
    g("config", "diff.maya.textconv", f"{exe} textconv")
    (repo / ".gitattributes").write_text("*.ma diff=maya\n")
    (repo / "a.ma").write_text(SCENE, newline="\n")
    g("add", ".")
    g("commit", "-qm", "a")
    (repo / "a.ma").write_text(SCENE.replace('".tx" 5', '".tx" 7'), newline="\n")
    out = g("diff").stdout.decode()
    assert "-  .tx 5\n+  .tx 7\n" in out, out


def test_requires_report_and_removal(scene: Path, tmp_path: Path) -> None:
    r = mayaio.requires(scene)
    used = {p["plugin"]: p["used"] for p in r["plugins"]}
    assert used == {"stereoCamera": False, "mtoa": True}
    # mentalrayGlobals: a mental ray leftover in a file that no longer requires it.
    assert [(x["plugin"], [n["node"] for n in x["nodes"]]) for x in r["leftovers"]] == [
        ("Mayatomr", ["mentalrayGlobals"])
    ]
    cli = run_mayaio("requires", scene, "--json")
    assert cli.returncode == 0
    assert json.loads(cli.stdout) == {**r, "removed": [], "output": None}
    out = tmp_path / "out.ma"
    r = mayaio.requires(scene, remove=["stereoCamera"], output=out)
    assert r["removed"][0]["requires_removed"] == 1
    assert "stereoCamera" not in out.read_text()
    cli_out = tmp_path / "cli.ma"
    p = run_mayaio("requires", scene, "--remove", "stereoCamera", "-o", cli_out)
    assert p.returncode == 0, p.stderr
    assert cli_out.read_bytes() == out.read_bytes()
    # Used: refused, unless forced; the input never changes without --in-place.
    before = scene.read_bytes()
    p = run_mayaio("requires", scene, "--remove", "mtoa", "-o", tmp_path / "x.ma")
    assert p.returncode == 2 and b"used by 1 node" in p.stderr
    with pytest.raises(ValueError):
        mayaio.requires(scene, remove=["mtoa"], output=tmp_path / "y.ma")
    p = run_mayaio("requires", scene, "--remove", "mtoa", "--force-remove", "--in-place")
    assert p.returncode == 0, p.stderr
    after = scene.read_text()
    assert scene.read_bytes() != before
    assert "aiOptions" not in after and "mtoa" not in after
    assert "pCube1" in after
    p = run_mayaio("requires", scene, "--remove", "x", "-o", scene)
    assert p.returncode == 2


def test_remove_dead(tmp_path: Path) -> None:
    text = SCENE.replace(
        'requires "stereoCamera" "10.0";', 'requires "Mayatomr" "2016.0 - 3.13.1.10 ";'
    )
    p = tmp_path / "mr.ma"
    p.write_text(text, newline="\n")
    r = mayaio.requires(p)
    mr = next(x for x in r["plugins"] if x["plugin"] == "Mayatomr")
    assert mr["dead"]["name"] == "Mayatomr"
    assert [n["node"] for n in mr["nodes"]] == ["mentalrayGlobals"]
    out = tmp_path / "clean.ma"
    mayaio.requires(p, remove_dead=True, output=out)
    assert "Mayatomr" not in out.read_text() and "mentalrayGlobals" not in out.read_text()
    assert run_mayaio("check", out).returncode == 0


NEW = """//Maya ASCII 2025ff02 scene
//Name: new.ma
//Codeset: UTF-8
requires maya "2025ff02";
currentUnit -l centimeter -a degree -t film;
fileInfo "product" "Maya 2025";
fileInfo "version" "2025";
fileInfo "cutIdentifier" "202409190603-cbdc5a7e54";
createNode transform -n "pCube1";
\trename -uid "11111111-0000-0000-0000-000000000001";
createNode openPBRSurface -n "openPBRSurface1";
// End of new.ma
"""


def test_downgrade(tmp_path: Path) -> None:
    src = tmp_path / "new.ma"
    src.write_text(NEW, newline="\n")
    out = tmp_path / "old.ma"
    r = mayaio.downgrade(src, "2015", output=out)
    found = {f["construct"]: (f["action"], f["count"]) for f in r["findings"]}
    assert found == {"rename -uid": ("removed", 1), "node type openPBRSurface": ("kept", 1)}
    assert r["incomplete"]
    text = out.read_text()
    assert text.startswith("//Maya ASCII 2015 scene\n")
    assert 'requires maya "2015";' in text and "rename -uid" not in text
    cli = tmp_path / "cli.ma"
    p = run_mayaio("downgrade", src, "--to", "2015", "-o", cli, "--json")
    assert p.returncode == 1  # incomplete: openPBRSurface stays
    assert json.loads(p.stdout) == r
    assert cli.read_bytes() == out.read_bytes()
    # Report only by default: nothing written, the input untouched.
    p = run_mayaio("downgrade", src, "--to", "2015")
    assert b"kept node type openPBRSurface" in p.stdout
    assert src.read_text() == NEW
    assert run_mayaio("downgrade", src, "--to", "soon").returncode == 2


def test_check_rules(scene: Path, tmp_path: Path) -> None:
    rules = tmp_path / "rules.toml"
    rules.write_text(
        'format = 1\n[[rule]]\nid = "plugins"\nkind = "plugin_allow_list"\nallow = ["mtoa"]\n'
        '[[rule]]\nid = "no-unknown"\nkind = "no_unknown_nodes"\nseverity = "warning"\n'
    )
    p = run_mayaio("check", "--rules", rules, scene)
    assert p.returncode == 1
    lines = p.stdout.decode().splitlines()
    assert any("error [plugins]" in line and "stereoCamera" in line for line in lines), lines
    assert any("warning [no-unknown] mentalrayGlobals" in line for line in lines), lines
    p = run_mayaio("check", "--rules", rules, "--json", scene)
    report = json.loads(p.stdout)
    assert sorted(f["rule"] for f in report[0]["rules"]) == ["no-unknown", "plugins"]
    assert not report[0]["valid"]
    ok = tmp_path / "ok.toml"
    ok.write_text('format = 1\n[[rule]]\nid = "fps"\nkind = "frame_rate"\nfps = 24\n')
    assert run_mayaio("check", "--rules", ok, scene).returncode == 0
    bad = tmp_path / "bad.toml"
    bad.write_text('format = 1\n[[rule]]\nid = "x"\nkind = "nope"\n')
    assert run_mayaio("check", "--rules", bad, scene).returncode == 2
    assert "rules" not in json.loads(run_mayaio("check", "--json", scene).stdout)[0]


def test_check_rules_python_face_equals_the_cli(scene: Path, tmp_path: Path) -> None:
    rules = tmp_path / "rules.toml"
    rules.write_text(
        'format = 1\n[[rule]]\nid = "plugins"\nkind = "plugin_allow_list"\nallow = ["mtoa"]\n'
        '[[rule]]\nid = "abs"\nkind = "absolute_paths"\n'
    )
    # A plug-in path attribute the schema does not know, but the deps registry does.
    proxy = tmp_path / "proxy.ma"
    proxy.write_text(
        SCENE.replace(
            "// End of a.ma",
            'createNode VRayMesh -n "tree";\n'
            '\tsetAttr ".fn" -type "string" "C:/Users/bob/tree.vrmesh";\n// End of a.ma',
        ),
        newline="\n",
    )
    for path in (scene, proxy):
        findings = mayaio.check_rules(path, rules)
        cli = json.loads(run_mayaio("check", "--rules", rules, "--json", path).stdout)
        assert findings == cli[0]["rules"]
    by_rule = {f["rule"]: f for f in mayaio.check_rules(proxy, rules)}
    assert by_rule["abs"]["node"] == "tree" and by_rule["abs"]["plug"] == "fn"
    assert by_rule["plugins"]["severity"] == "error"
    assert mayaio.check_rules(scene.read_bytes(), rules)[0]["rule"] == "plugins"
    bad = tmp_path / "bad.toml"
    bad.write_text('format = 1\n[[rule]]\nid = "x"\nkind = "nope"\n')
    with pytest.raises(ValueError):
        mayaio.check_rules(scene, bad)


def test_mb_pairs_diff_and_textconv() -> None:
    ma = shared_path("corpus", "mb-pairs", "renaudll+omtk", "omtk", "examples", "rig_ik.ma")
    mb = ma.with_suffix(".mb")
    r = mayaio.diff(ma, mb, tolerance=1e-6)
    counts = ", ".join(f"{k} {len(v)}" for k, v in r.items() if isinstance(v, list) and v)
    print(f"{ma.name} vs {mb.name}: {counts}")
    assert mayaio.textconv(mb).startswith("maya ")
    p = run_mayaio("diff", ma, mb, "--tolerance", "1e-6")
    assert p.returncode in (0, 1), p.stderr


def test_batch_registry_has_requires_and_downgrade(scene: Path, tmp_path: Path) -> None:
    help_text = run_mayaio("batch", "--help").stdout.decode()
    assert "requires" in help_text and "downgrade" in help_text
    assert ROOT.joinpath("docs", "rules.md").is_file()


def test_mb_requires_remove_and_downgrade_write_mb(tmp_path: Path) -> None:
    mb = shared_path(
        "corpus",
        "mb-more",
        "MaxRocamora+MayaSanityChecker",
        "sanityChecker",
        "tests",
        "namespace.mb",
    )
    report = json.loads(run_mayaio("requires", "--json", mb).stdout)
    unused = [p["plugin"] for p in report["plugins"] if not p["used"]]
    assert unused, report
    out = tmp_path / "out.mb"
    p = run_mayaio("requires", mb, "--remove", unused[0], "-o", out)
    assert p.returncode == 0, p.stderr
    assert out.read_bytes()[:4] == mb.read_bytes()[:4] == b"FOR8"
    assert len(out.read_bytes()) < len(mb.read_bytes())
    again = json.loads(run_mayaio("requires", "--json", out).stdout)
    assert unused[0] not in [p["plugin"] for p in again["plugins"]]
    # A 64-bit .mb for a Maya before 2014: refused as .mb, written as .ma.
    p = run_mayaio("downgrade", mb, "--to", "2013", "-o", tmp_path / "old.mb")
    assert p.returncode == 2 and b"64-bit" in p.stderr, p.stderr
    assert not (tmp_path / "old.mb").exists()
    p = run_mayaio("downgrade", mb, "--to", "2013", "-o", tmp_path / "old.ma")
    assert p.returncode in (0, 1), p.stderr
    assert (tmp_path / "old.ma").read_bytes().startswith(b"//Maya ASCII 2013")


def test_python_writes_the_same_mb_as_the_cli(tmp_path: Path) -> None:
    mb = shared_path(
        "corpus",
        "mb-more",
        "MaxRocamora+MayaSanityChecker",
        "sanityChecker",
        "tests",
        "namespace.mb",
    )
    cli, py = tmp_path / "cli.mb", tmp_path / "py.mb"
    p = run_mayaio("downgrade", mb, "--to", "2016", "-o", cli)
    assert p.returncode in (0, 1), p.stderr
    mayaio.downgrade(mb, "2016", output=py)
    assert py.read_bytes() == cli.read_bytes()
    assert py.read_bytes()[:4] == b"FOR8"
    # The same refusal from both faces: a 64-bit .mb for a Maya before 2014.
    with pytest.raises(ValueError, match="64-bit"):
        mayaio.downgrade(mb, "2013", output=tmp_path / "old.mb")
    assert not (tmp_path / "old.mb").exists()


def _with_reference(mb: bytes) -> bytes:
    """A 32-bit .mb with a FREF group (one reference, the layout of binary/refs.rs) after
    its header group: the root group's size grows by the block."""
    import struct

    assert mb[:4] == b"FOR4" and mb[8:12] == b"Maya"
    record = b"C:/proj/assets/a.ma\0a\0\x01\x00aRN\0\0mayaAscii\0" + b"\0" * 12
    chunk = b"FREF" + struct.pack(">I", len(record)) + record
    chunk += b"\0" * (-len(chunk) % 4)
    group = b"FOR4" + struct.pack(">I", 4 + len(chunk)) + b"FREF" + chunk
    head_size = struct.unpack(">I", mb[16:20])[0]
    end = 12 + 8 + head_size + (-head_size % 4)
    size = struct.unpack(">I", mb[4:8])[0] + len(group)
    return b"FOR4" + struct.pack(">I", size) + mb[8:end] + group + mb[end:]


def test_mb_references_and_uuid_downgrade_same_bytes_from_both_faces(tmp_path: Path) -> None:
    corpus = shared_path("corpus")
    src = tmp_path / "ref.mb"
    cube = corpus / "mb-more/alembic+alembic/prman/Tests/testdata/cube.mb"
    src.write_bytes(_with_reference(cube.read_bytes()))
    # deps: the reference with its node, namespace and deferred state, from both faces.
    p = run_mayaio("deps", src, "--json")
    assert p.returncode in (0, 1), p.stderr
    cli = json.loads(p.stdout)
    rep = [d for d in cli[0]["dependencies"] if d["origin"] == "reference"]
    assert [(d["node"], d["namespace"], d["deferred"]) for d in rep] == [("aRN", "a", False)]
    py = mayaio.deps(src)
    assert [d.written for d in py.dependencies if d.origin == "reference"] == [
        "C:/proj/assets/a.ma"
    ]
    # repath: the same bytes from both faces, and back.
    cli_out, py_out = tmp_path / "cli.mb", tmp_path / "py.mb"
    p = run_mayaio("repath", src, "--map", "C:/proj=/mnt/show", "-o", cli_out)
    assert p.returncode == 0, p.stderr
    r = mayaio.repath(src, ["C:/proj=/mnt/show"], output=py_out)
    assert py_out.read_bytes() == cli_out.read_bytes() != src.read_bytes()
    assert len(r.changes) == 1
    assert mayaio.repath(py_out, ["/mnt/show=C:/proj"]).data == src.read_bytes()
    # downgrade below 2016: the UUIDs go from the CREA chunks, the same bytes from both.
    mb = corpus / "mb-pairs/cpcgskill+VirusKiller_240429/testfiles/normal.mb"
    cli_old, py_old = tmp_path / "cli-2015.mb", tmp_path / "py-2015.mb"
    p = run_mayaio("downgrade", mb, "--to", "2015", "-o", cli_old)
    assert p.returncode in (0, 1), p.stderr
    mayaio.downgrade(mb, "2015", output=py_old)
    assert py_old.read_bytes() == cli_old.read_bytes()
    assert py_old.read_bytes()[:4] == b"FOR8" and len(py_old.read_bytes()) < mb.stat().st_size
