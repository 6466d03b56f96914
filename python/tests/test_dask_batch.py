"""flightid.batch on a Dask LocalCluster of 2 worker processes gives the same summary, bit for
bit, as `flightid batch` on one machine. Run by ctest python/dask_batch, which skips (exit 77)
where python3-dask and python3-distributed cannot be imported."""
import filecmp

import pytest

import flightid
from conftest import SOURCE

distributed = pytest.importorskip("dask.distributed",
                                  reason="needs Debian's python3-dask and python3-distributed")

EXPERIMENTS = ["nt33a-longitudinal", "nt33a-lateral", "nt33a-longitudinal-multisine"]


def write_manifest(folder):
    folder.mkdir()
    rows = [f"{SOURCE}/datasets/experiments/{name}/experiment.yaml,{name}" for name in EXPERIMENTS]
    (folder / "m.csv").write_text("experiment,out\n" + "\n".join(rows) + "\n")
    return folder / "m.csv"


@pytest.fixture(scope="module")
def client():
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                       dashboard_address=None)
    with distributed.Client(cluster) as c:
        yield c
    cluster.close()


def test_dask_batch_equals_the_single_machine_batch_bit_for_bit(client, cli, tmp_path):
    local = write_manifest(tmp_path / "local")
    cli("batch", local, "--jobs=2")
    dask = write_manifest(tmp_path / "dask")
    summary = flightid.batch(str(dask), client=client)
    assert summary.failed == 0 and len(summary.rows) == 3
    assert {r["exit_code"] for r in summary.rows} == {0}
    # Every fit's estimates file is the same bytes (values to 12 digits, sigmas to 6; fit.json
    # differs only in the wall time).
    for name in EXPERIMENTS:
        assert filecmp.cmp(local.parent / name / "estimates.csv", dask.parent / name / "estimates.csv",
                           shallow=False), name
        a = flightid.load_fit(str(local.parent / name))
        b = flightid.load_fit(str(dask.parent / name))
        assert a.estimates == b.estimates and a.sigma == b.sigma  # all 17 digits
    # The summary CSV, where flightid batch writes it, is the same but for the folder names.
    written = (tmp_path / "dask" / "m.summary.csv").read_text()
    assert written == summary.csv
    assert written.replace(str(tmp_path / "dask"), "X") == \
        (tmp_path / "local" / "m.summary.csv").read_text().replace(str(tmp_path / "local"), "X")
    # Again: every row is skipped (resumption), and the summary still covers them.
    again = flightid.batch(str(dask), client=client)
    assert all(r["skipped"] for r in again.rows) and again.csv == summary.csv


def test_dask_batch_of_a_shard_and_a_bad_row(client, tmp_path):
    manifest = write_manifest(tmp_path / "m")
    with open(manifest, "a") as f:
        f.write(f"{tmp_path}/missing.yaml,missing\n")
    shard = flightid.batch(str(manifest), client=client, shard="1/2")
    # Shard 1 of 2 takes rows 1 and 3 (0-based): the lateral fit and the missing experiment.
    assert [r["out"].rsplit("/", 1)[1] for r in shard.rows] == ["nt33a-lateral", "missing"]
    assert shard.rows[1]["exit_code"] == 2 and "missing.yaml" in shard.rows[1]["text"]
    assert shard.failed == 1
    assert shard.path.endswith("m.shard-1-of-2.summary.csv")
    with pytest.raises(flightid.InputError, match="is not i/n"):
        flightid.batch(str(manifest), client=client, shard="2/2")
