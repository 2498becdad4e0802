"""An ask/tell run whose batches are evaluated on a Dask cluster.

The engine runs here; each batch of candidates is split into chunks, the
chunks are evaluated on the cluster's workers, and the results are told
back in order. The result is the same, bit for bit, as evaluating the
batches locally: the engine sees the same values in the same order, and
where they were computed does not enter.

    python examples/dask_batches.py                 # a LocalCluster
    python examples/dask_batches.py tcp://host:8786 # a real cluster's scheduler

Needs ``dask[distributed]``.
"""

from __future__ import annotations

import sys

import numpy as np

import hpsoga


def rastrigin(X: np.ndarray) -> np.ndarray:
    """Rastrigin's function, one value per row (a stand-in for an
    expensive simulation)."""
    return 10.0 * X.shape[1] + (X ** 2 - 10.0 * np.cos(2 * np.pi * X)).sum(axis=1)


def run(evaluate_batch, seed: int = 1, evaluations: int = 20_000) -> hpsoga.Result:
    """An L-SHADE run on a 10-variable Rastrigin, its batches evaluated by
    ``evaluate_batch(X) -> F``."""
    r = hpsoga.Run([(-5.12, 5.12)] * 10, "lshade", seed=seed, max_evaluations=evaluations)
    while not r.is_finished:
        X = r.ask()
        r.tell(evaluate_batch(X))
    return r.result()


def on_cluster(client, chunks: int = 4):
    """``evaluate_batch`` for ``run``: the batch in ``chunks`` pieces, one
    task each, gathered in order."""

    def evaluate_batch(X: np.ndarray) -> np.ndarray:
        pieces = np.array_split(X, min(chunks, len(X)))
        futures = client.map(rastrigin, pieces, pure=False)
        return np.concatenate(client.gather(futures))

    return evaluate_batch


def main() -> None:
    from dask.distributed import Client, LocalCluster

    if len(sys.argv) > 1:
        client = Client(sys.argv[1])
    else:
        client = Client(LocalCluster(n_workers=2, threads_per_worker=1, processes=True))
    with client:
        remote = run(on_cluster(client))
    local = run(rastrigin)
    print(f"on the cluster: {remote}")
    print(f"locally:        {local}")
    print("same bits:", remote.f == local.f and np.array_equal(remote.x, local.x))


if __name__ == "__main__":
    main()
