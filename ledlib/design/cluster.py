"""Where a search's batches are bounded — in this process, on a local Dask cluster, on a running one —
and its progress bar.

:func:`design_executor` gives :func:`~ledlib.design.search.branch_and_bound` its ``executor``:

* **in this process by default** (``None``: the search calls the bound on each whole batch). An
  in-process ``dask.distributed`` client (``Client(processes=False)``) would give the same result
  at a cost and no gain: importing distributed takes about 1.2 s, each task about 3 ms, and its
  threads share this process's interpreter lock, so the numpy bound runs no faster;
* ``workers=N``: a ``LocalCluster`` of N single-threaded worker processes on this machine;
* ``scheduler="tcp://host:port"``: a running cluster, reached within ``timeout_s`` or refused
  (its workers import the bound's module, so they need ledlib installed).

The result never depends on the executor: a batch is cut into chunks and their bounds are put back
in order. A cluster's executor sends the bound (a picklable callable, e.g. a ``functools.partial``
of a module-level function and its shared arrays) to every worker **once** per search, then only the
boxes' index arrays. :func:`search_progress` is the tqdm bar over the designs settled.
"""

import asyncio
import math
import operator
import os
import pickle
import sys
from concurrent.futures import ThreadPoolExecutor
from contextlib import contextmanager

from ..errors import LedlibError
from ..sizing.studies import progress_enabled
from ..validate import _shown, real_number, whole_number
from .search import branch_and_bound

#: The schemes a Dask scheduler address may have.
SCHEMES = ("tcp", "tls", "inproc", "ucx", "ws", "wss")


class ClusterExecutor:
    """An executor on a Dask client whose ``map`` ships the function once, then only its arguments.

    ``map(fn, *iterables)`` scatters ``fn`` to every worker the first time it is seen (the bound and
    the arrays it holds), runs ``fn(*args)`` on the workers for each argument tuple and returns the
    results in order.
    """

    def __init__(self, client):
        self.client = client
        self._shipped = (None, None)  # the function last shipped, and its future on the workers

    def map(self, fn, *iterables):
        if self._shipped[0] is not fn:
            import cloudpickle  # what Dask sends functions with (distributed depends on it)

            try:
                cloudpickle.dumps(fn)
            except (pickle.PicklingError, TypeError, AttributeError) as err:
                reason = str(err).splitlines()[0] if str(err) else type(err).__name__
                raise LedlibError(f"design search: the bound cannot be sent to Dask workers ({reason}); pass a "
                                  "functools.partial of a module-level function and arrays") from None
            self._shipped = (fn, self.client.scatter(fn, broadcast=True, hash=False))
        arguments = [list(i) for i in iterables]
        tasks = self.client.map(operator.call, [self._shipped[1]] * len(arguments[0]), *arguments, pure=False)
        return self.client.gather(tasks)


def _address(scheduler):
    if not isinstance(scheduler, str) or len(scheduler) > 200 or not scheduler.isprintable():
        raise LedlibError(f"scheduler: {_shown(scheduler)} is not a Dask scheduler address (tcp://host:port)")
    scheme, _, rest = scheduler.partition("://")
    if scheme not in SCHEMES or not rest:
        raise LedlibError(f"scheduler: {_shown(scheduler)} is not a Dask scheduler address: expected "
                          f"{' or '.join(s + '://...' for s in SCHEMES[:2])} (host:port)")
    return scheduler


async def _identity(address, timeout_s):
    from distributed.core import rpc

    async def ask():
        async with rpc(address) as peer:
            return await peer.identity()

    return await asyncio.wait_for(ask(), timeout_s)


def _reach(address, timeout_s):
    """Ask the address who it is within the timeout (a server that is not Dask's would keep
    ``Client`` waiting for ever), in a thread of its own (a notebook's event loop is running)."""
    try:
        with ThreadPoolExecutor(1) as thread:
            kind = thread.submit(asyncio.run, _identity(address, timeout_s)).result().get("type")
    except (OSError, ValueError, TypeError, TimeoutError) as err:
        reason = str(err).splitlines()[0] if str(err) else f"no answer within {timeout_s:g} s"
        raise LedlibError(f"scheduler: cannot reach {_shown(address)}: {reason}") from None
    if kind != "Scheduler":
        raise LedlibError(f"scheduler: {_shown(address)} is a Dask {kind}, not a scheduler")


@contextmanager
def design_executor(workers=None, scheduler=None, timeout_s=10.0):
    """The executor a design search bounds its batches on, and the Dask dashboard's link.

    Parameters
    ----------
    workers : int, optional
        Start a ``LocalCluster`` of this many single-threaded worker processes (1 to 4 per core).
    scheduler : str, optional
        Use the running cluster at this address (``tcp://host:port``); not with ``workers``.
    timeout_s : float
        How long to try to reach ``scheduler`` and wait for a worker there, s.

    Yields
    ------
    executor : ClusterExecutor or None
        None: in this process (no cluster).
    dashboard : str or None
        The dashboard's address when a cluster is used.

    Examples
    --------
    >>> with design_executor() as (executor, dashboard):
    ...     print(executor, dashboard)
    None None
    >>> with design_executor(workers=0) as (executor, dashboard):  # doctest: +ELLIPSIS
    ...     pass
    Traceback (most recent call last):
    ...
    ledlib.errors.LedlibError: workers: 0 must be a whole number from 1 to ...
    """
    if workers is not None and scheduler is not None:
        raise LedlibError("design search: give workers (a local cluster) or scheduler (a running one), not both")
    if workers is None and scheduler is None:
        yield None, None
        return
    count = whole_number(workers, "workers", 1, 4 * (os.cpu_count() or 1)) if scheduler is None else None
    address = _address(scheduler) if scheduler is not None else None
    timeout_s = real_number(timeout_s, "timeout_s")
    if timeout_s <= 0:
        raise LedlibError(f"timeout_s: {timeout_s:g} must be > 0")
    try:
        from distributed import Client, LocalCluster
    except ImportError:
        raise LedlibError("design search: a cluster needs dask.distributed (pip install 'ledlib[design]')") from None

    cluster = None
    if address is None:
        try:
            cluster = LocalCluster(n_workers=count, threads_per_worker=1, processes=True)
        except (OSError, RuntimeError) as err:
            raise LedlibError(f"workers: cannot start a local cluster of {count}: {str(err).splitlines()[0]}") from None
        client = Client(cluster)
    else:
        _reach(address, timeout_s)
        client = Client(address, timeout=timeout_s)
        try:
            client.wait_for_workers(1, timeout=timeout_s)
        except (OSError, TimeoutError):
            client.close()
            raise LedlibError(f"scheduler: {_shown(address)} has no worker after {timeout_s:g} s") from None
    try:
        yield ClusterExecutor(client), client.dashboard_link or None
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


@contextmanager
def search_progress(total, show=None, description="designs settled"):
    """A ``progress(settled, boxes)`` callback for a search: a tqdm bar.

    The bar counts the designs settled (evaluated or pruned) by
    :func:`~ledlib.design.search.branch_and_bound` or :func:`~ledlib.design.front.pareto_front`
    out of ``total`` (the designs in the space) and shows the boxes bounded; tqdm.auto draws it
    in a terminal or as a notebook widget. It is off under pytest
    (:func:`ledlib.sizing.studies.progress_enabled` decides when ``show`` is None); then None.

    >>> with search_progress(1000) as progress:
    ...     print(progress)
    None
    """
    if not (progress_enabled() if show is None else show):
        yield None
        return
    from tqdm.auto import tqdm

    bar = tqdm(total=total, desc=description, unit="design", unit_scale=True, file=sys.stderr)
    shown = [0]

    def update(settled, boxes):
        bar.update(settled - shown[0])
        shown[0] = settled
        bar.set_postfix(boxes=boxes, refresh=False)

    try:
        yield update
    finally:
        bar.close()


def bounded_search(sizes, bound, workers=None, scheduler=None, show_progress=None, search=branch_and_bound,
                   **options):
    """A search on the executor asked for, with its bar: what the ``design`` command runs.

    Prints the Dask dashboard's link when a cluster is used.

    Parameters
    ----------
    sizes, bound
        The space and its bound, as ``search`` takes them.
    workers, scheduler
        As for :func:`design_executor` (neither: in this process).
    show_progress : bool, optional
        The bar (:func:`search_progress`).
    search : callable
        :func:`~ledlib.design.search.branch_and_bound` (the optimum) or
        :func:`~ledlib.design.front.pareto_front` (the front).
    options
        To the search (``batch``, ``chunk``, ``max_boxes``).

    Returns
    -------
    SearchResult or Front

    Examples
    --------
    >>> def bound(lo, hi):
    ...     return lo[:, 0] + 2 * lo[:, 1], hi.sum(axis=1) < 3
    >>> bounded_search([4, 4], bound).design
    (3, 0)
    """
    with design_executor(workers, scheduler) as (executor, dashboard):
        if dashboard:
            print(f"Dask dashboard: {dashboard}")
        with search_progress(math.prod(int(s) for s in sizes), show_progress) as progress:
            return search(sizes, bound, executor=executor, progress=progress, **options)
