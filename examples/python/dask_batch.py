"""Fits of several experiments as tasks on a Dask cluster (here a LocalCluster of 2 worker
processes; on a real cluster, a Client of its scheduler), with the summary `flightid batch`
prints and writes.

    PYTHONPATH=build/python python3 examples/python/dask_batch.py [work-folder]
"""
import pathlib
import sys
import tempfile

import flightid


def main():
    from dask.distributed import Client, LocalCluster

    datasets = pathlib.Path(__file__).resolve().parents[2] / "datasets"
    work = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else tempfile.mkdtemp())
    work.mkdir(parents=True, exist_ok=True)
    rows = [f"{datasets}/experiments/{name}/experiment.yaml,{name}"
            for name in ("nt33a-longitudinal", "nt33a-lateral", "nt33a-longitudinal-multisine")]
    manifest = work / "manifest.csv"
    manifest.write_text("experiment,out\n" + "\n".join(rows) + "\n")
    with LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=None) as cluster, \
            Client(cluster) as client:
        summary = flightid.batch(str(manifest), client=client)
    print(summary)
    print(f"{len(summary.rows)} rows, {summary.failed} failed; wrote {summary.path}")


# Dask's worker processes import this file again: the work runs only in the main process.
if __name__ == "__main__":
    main()
