"""Double-byte code pages (issue 15): in 932, 936 and 950 the second byte of a character can
be `\\` (0x5C). Hand-made scenes: the Python document, `grep` (text and --json) and `cat`
all read them as the file's code page says, per character.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

import mayaio.ascii
from conftest import run_mayaio

CASES = [
    ("932", "cp932", "A表B ソ\\能"),
    ("936", "gbk", "A乗B 俓\\僜"),
    ("950", "big5", "A許B 功\\吒"),
]


def scene(tmp_path: Path, codeset: str, codec: str, text: str) -> Path:
    raw = text.encode(codec)
    assert any(b == 0x5C for b in raw[1:])
    # Maya's spelling: escapes per character (only the real backslash doubled).
    quoted = text.replace("\\", "\\\\").encode(codec)
    body = (
        f'//Maya ASCII 2024 scene\n//Codeset: {codeset}\nrequires maya "2024";\n'.encode()
        + b'createNode transform -n "a";\n\tsetAttr ".nts" -type "string" "'
        + quoted
        + b'";\nfileInfo "note" "'
        + "表".encode(codec, errors="replace")
        + b'";\ncreateNode transform -n "b";\n'
    )
    path = tmp_path / f"cp{codeset}.ma"
    path.write_bytes(body)
    return path


@pytest.mark.parametrize("codeset,codec,text", CASES)
def test_document_reads_per_character(tmp_path: Path, codeset: str, codec: str, text: str) -> None:
    path = scene(tmp_path, codeset, codec, text)
    doc = mayaio.ascii.read(path)
    words = [s.command for s in doc.statements]
    assert words == ["requires", "createNode", "setAttr", "fileInfo", "createNode"]
    assert doc.statements[2].args[1].text == text
    assert doc.to_bytes() == path.read_bytes()


@pytest.mark.parametrize("codeset,codec,text", CASES)
def test_grep_decodes_and_matches_in_the_files_code_page(
    tmp_path: Path, codeset: str, codec: str, text: str
) -> None:
    path = scene(tmp_path, codeset, codec, text)
    needle = text.split()[0]
    r = run_mayaio("grep", path, "--contains", needle)
    assert r.returncode == 0, r.stderr
    out = r.stdout.decode("utf-8")
    assert needle in out and "setAttr" in out
    r = run_mayaio("grep", path, "--contains", needle, "--json")
    matches = json.loads(r.stdout)
    assert len(matches) == 1 and needle in matches[0]["text"]
    assert "\ufffd" not in matches[0]["text"]
    r = run_mayaio("cat", path)
    assert r.stdout == path.read_bytes()
