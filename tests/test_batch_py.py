"""`mayaio.batch` from Python: local threads and a Dask LocalCluster give the records
`mayaio batch` writes (elapsed aside), split by the same shards."""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

import pytest
from test_batch_cli import files, read, small_tree, stable

import mayaio.batch
from conftest import mayaio_exe


def cli_records(tree: Path, tmp_path: Path, *extra: str) -> list[dict]:
    out = tmp_path / "cli.jsonl"
    subprocess.run(
        [*mayaio_exe(), "batch", "check", str(tree), "--jsonl", str(out), "-q", *extra],
        check=False,
        timeout=600,
    )
    return sorted((stable(r) for r in files(read(out))), key=lambda r: r["key"])


def test_local_map_equals_the_command_line(tmp_path: Path) -> None:
    tree = small_tree(tmp_path, per_dir=2)
    records = mayaio.batch.map("check", [tree], jobs=2)
    assert [r["key"] for r in records] == sorted(r["key"] for r in records)
    assert len(records) >= 30
    assert [stable(r) for r in records] == cli_records(tree, tmp_path)
    assert "check" in mayaio.batch.commands()
    with pytest.raises(ValueError):
        mayaio.batch.map("no-such-command", [tree])


def test_shard_of_is_the_command_lines_split(tmp_path: Path) -> None:
    tree = small_tree(tmp_path, per_dir=2)
    for i in (1, 2, 3):
        out = tmp_path / f"s{i}.jsonl"
        subprocess.run(
            [
                *mayaio_exe(),
                "batch",
                "check",
                str(tree),
                "--shard",
                f"{i}/3",
                "--jsonl",
                str(out),
                "-q",
            ],
            check=False,
            timeout=600,
        )
        for r in files(read(out)):
            assert mayaio.batch.shard_of(r["key"], 3) == i
    keys = [k for k, _ in mayaio.batch.discover([tree])]
    assert keys == sorted(keys) and len(keys) >= 30


def test_dask_local_cluster_gives_the_local_records(tmp_path: Path) -> None:
    distributed = pytest.importorskip("distributed")
    pytest.importorskip("dask.bag")
    tree = small_tree(tmp_path, per_dir=2)
    local = mayaio.batch.map("check", [tree])
    with (
        distributed.LocalCluster(
            n_workers=2, processes=True, threads_per_worker=1, dashboard_address=None
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        bag = mayaio.batch.map("check", [tree], client=client)
        assert bag.npartitions == 2
        parts = client.compute(bag.map_partitions(lambda p: [[r["key"] for r in p]])).result()
        records = bag.compute()
    # Partitions are shards: partition i holds exactly the files of shard i + 1 of 2.
    for i, keys in enumerate(parts):
        assert all(mayaio.batch.shard_of(k, 2) == i + 1 for k in keys)
    records = sorted(records, key=lambda r: r["key"])
    assert [stable(r) for r in records] == [stable(r) for r in local]
    assert json.dumps([stable(r) for r in records], sort_keys=True) == json.dumps(
        cli_records(tree, tmp_path), sort_keys=True
    )
