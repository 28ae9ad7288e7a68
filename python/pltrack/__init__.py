"""pltrack: line (power line) tracking in event-camera streams.

read / info / track over files or numpy events, and a streaming Tracker,
from the C++ core (the CLI's code, so the CLI's tracks, labels and
summaries); pltrack.dask tracks many recordings on a dask.distributed
cluster (import it explicitly: `import pltrack.dask`)."""

from ._pltrack import *  # noqa: F401,F403
