"""Many recordings on a dask.distributed cluster: what `pltrack batch` does
on one machine, one task per recording.

    import pltrack.dask
    rows = pltrack.dask.track_many(["day1/", "@more.txt"], "out/", client=client, preset="robust")

Each task tracks one recording on a worker, which writes its outputs
(OUT/<name>.tracks.csv and .summary.json, and .labels.csv with labels=True)
atomically, the summary last, exactly as `pltrack batch` and `pltrack
track` write them; the call returns the rows of OUT/summary.csv (the same
file `pltrack batch` writes) as a list of dicts. A task whose worker is lost
is run again elsewhere (dask's allowed failures; `retries` more on top);
a recording is never counted twice. A second call keeps what is complete
(force=True redoes it). A bad recording gets an error row; the others
complete. The workers need pltrack (the same version) and the recordings
and the output folder at the same paths: a shared filesystem, or per-worker
paths that name the same files."""

import os

from . import _pltrack


def _track_one(item, out_dir, labels, backend, params, overrides):
    # On a worker: the module there (the same C++ as the CLI) writes the outputs.
    from pltrack import _pltrack as core

    path, name = item
    return core._track_to_outputs(path, name, out_dir, labels, backend, params, **overrides)


def _complete(out_dir, name, labels):
    tracks, labels_path, summary = _pltrack._batch_outputs(out_dir, name, labels)
    return os.path.exists(summary) and os.path.exists(tracks) and (not labels or os.path.exists(labels_path))


def track_many(paths, out_dir, client=None, *, labels=False, force=False, backend="reference", params=None,
               retries=2, **track_kwargs):
    """Tracks every recording `paths` names (files, folders searched
    recursively, "@list.txt"), one dask task each, into `out_dir`; returns
    the summary rows (dicts: file, format, events, duration_s,
    lines_with_id, mean_lifetime_s, events_per_s, status, error), in the
    order of the inputs. `client`: a distributed.Client (None: the current
    one, else a LocalCluster of this machine). Keyword arguments other than
    these set tracker parameters, as pltrack.track takes them."""
    import distributed

    if isinstance(paths, str):
        paths = [paths]
    items = _pltrack._batch_inputs([os.fspath(p) for p in paths])
    out_dir = os.path.abspath(os.fspath(out_dir))
    os.makedirs(out_dir, exist_ok=True)
    summary_csv = os.path.join(out_dir, "summary.csv")
    previous = {}
    if not force and os.path.exists(summary_csv):
        previous = {r["file"]: r for r in _pltrack._read_batch_csv(summary_csv) if r["status"] in ("ok", "kept")}
    rows = [None] * len(items)
    todo = []
    for i, (path, name) in enumerate(items):
        if path in previous and _complete(out_dir, name, labels):
            rows[i] = dict(previous[path], status="kept")
        else:
            todo.append(i)
    own = None
    if client is None:
        try:
            client = distributed.get_client()
        except ValueError:
            own = client = distributed.Client(processes=True, threads_per_worker=1, dashboard_address=None)
    try:
        futures = client.map(_track_one, [items[i] for i in todo], out_dir=out_dir, labels=labels, backend=backend,
                             params=params, overrides=track_kwargs, retries=retries, pure=False)
        for i, row in zip(todo, client.gather(futures)):
            rows[i] = row
    finally:
        if own is not None:
            own.close()
    _pltrack._write_batch_csv(summary_csv, rows)
    return rows
