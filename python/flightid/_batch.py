"""Many fits: `flightid batch` on this machine, or each manifest row as a task on a Dask cluster.

    summary = flightid.batch("manifest.csv")                    # threads, as `flightid batch`
    summary = flightid.batch("manifest.csv", client=client)     # a dask.distributed Client

A manifest is `flightid batch`'s (flightid/pipeline/batch_pipeline.h): a header `experiment,out`
and one row per fit, paths relative to the manifest. With a client, every row of the shard is one
task, flightid.fit_batch_row(experiment, out): the row fitted into its folder on one thread, as
`flightid batch` fits it (a row whose folder holds fit.json is skipped, so an interrupted batch
resumes). The results are gathered and summarized by the same C++ code as `flightid batch`, from
the folders, and the summary CSV is written to the same place (<manifest>.summary.csv, or
<manifest>.shard-i-of-n.summary.csv): the estimates are the same bits as on one machine.

The workers must import flightid (the same build) and see the manifest's paths: a shared file
system, as for the Slurm and GNU parallel sharding of `flightid batch --shard=i/n`.
"""
from dataclasses import dataclass, field
from typing import List

from . import _flightid


@dataclass
class BatchSummary:
    """What `flightid batch` prints and writes: per row its result, the table of every fit's free
    parameters (estimate and standard error), the long CSV of every estimate and where it was
    written."""

    rows: List[dict] = field(default_factory=list)
    table: str = ""
    csv: str = ""
    failed: int = 0
    path: str = ""

    def __str__(self):
        lines = []
        for r in self.rows:
            lines.append(f"{r['experiment']} -> {r['out']}: {r['text'].rstrip()}")
        return "\n".join(lines) + "\n" + self.table


def _fit_row(row):
    """One manifest row on a worker: (experiment, out, line) -> (skipped, exit code, text)."""
    return _flightid.fit_batch_row(*row)


def _parse_shard(shard):
    if shard is None:
        return 0, 1
    if isinstance(shard, str):
        try:
            i, n = (int(x) for x in shard.split("/"))
        except ValueError:
            raise _flightid.InputError(f"shard: '{shard}' is not i/n with 0 <= i < n") from None
    else:
        i, n = shard
    if not (n >= 1 and 0 <= i < n):
        raise _flightid.InputError(f"shard: '{i}/{n}' is not i/n with 0 <= i < n")
    return i, n


def batch(manifest, client=None, jobs=0, shard=None, summary=""):
    """Fits every row of `manifest` (this shard of it: shard='i/n' or (i, n)) and writes the
    summary CSV (`summary`, default beside the manifest). client=None: on this machine's cores
    (jobs at once, 0 one per core), as `flightid batch`; a dask.distributed Client: one task per
    row on its workers. Returns a BatchSummary."""
    manifest = str(manifest)
    i, n = _parse_shard(shard)
    if client is None:
        rows, table, csv, failed = _flightid._batch(manifest, jobs, i, n)
    else:
        every = _flightid.read_manifest(manifest)
        mine = [row for k, row in enumerate(every) if k % n == i]
        futures = client.map(_fit_row, mine, pure=False)
        results = client.gather(futures)
        done = [tuple(row) + tuple(result) for row, result in zip(mine, results)]
        rows, table, csv, failed = _flightid._batch(manifest, done=done)
    path = summary or _flightid.batch_summary_path(manifest, i, n)
    _flightid._write_files_atomically([(path, csv)])
    keys = ("experiment", "out", "line", "skipped", "exit_code", "text")
    return BatchSummary([dict(zip(keys, r)) for r in rows], table, csv, failed, path)
