"""The command-line options of sweeps across processes and clusters, and of progress bars.

``--jobs N``: N local worker processes (``concurrent.futures.ProcessPoolExecutor``; default 1, the
serial run in this process).  ``--scheduler ADDRESS``: the workers of a running dask scheduler
(``distributed.Client(ADDRESS).get_executor()``; the optional extra ``vep_exact[cluster]``).
``--progress`` / ``--no-progress``: force the bar on standard error on or off (default: on when
standard error is a terminal and the work lasts more than about 2 s; tqdm, the extra
``vep_exact[progress]``).  The sweep is cut into the same chunks whatever the options
(:mod:`vep_exact.parallel`), so standard output is the same digit for digit with every choice.
"""

from __future__ import annotations

import contextlib

from .errors import InvalidParameter

__all__ = ["add_parallel_options", "executor_from_args"]


def _jobs(text):
    try:
        n = int(text)
    except ValueError:
        raise InvalidParameter(f"--jobs={text!r} must be a positive integer") from None
    if n < 1:
        raise InvalidParameter(f"--jobs={n} must be >= 1")
    return n


def add_parallel_options(p):
    g = p.add_argument_group("parallel runs and progress")
    g.add_argument("--jobs", type=_jobs, default=1, metavar="N",
                   help="local worker processes (default 1: serial); the output does not depend on it")
    g.add_argument("--scheduler", default=None, metavar="ADDRESS",
                   help="run on the workers of a dask scheduler at ADDRESS (tcp://host:8786; needs "
                        "vep_exact[cluster])")
    g.add_argument("--progress", dest="progress", action="store_const", const=True, default=None,
                   help="progress bar on stderr even when it is not a terminal (needs vep_exact[progress])")
    g.add_argument("--no-progress", dest="progress", action="store_const", const=False,
                   help="no progress bar")


@contextlib.contextmanager
def executor_from_args(args):
    """The executor of ``--jobs`` / ``--scheduler`` (shut down on exit): serial, processes or dask."""
    from .parallel import SerialExecutor

    if args.scheduler is not None and args.jobs != 1:
        raise InvalidParameter("give either --jobs or --scheduler, not both")
    if args.scheduler is not None:
        try:
            from distributed import Client
        except ImportError:
            raise InvalidParameter("--scheduler needs dask's distributed: pip install 'vep_exact[cluster]'") from None
        try:
            client = Client(args.scheduler, timeout=30)
        except (OSError, TimeoutError) as exc:
            raise InvalidParameter(f"--scheduler={args.scheduler!r}: no dask scheduler reachable ({exc})") from None
        try:
            yield client.get_executor()
        finally:
            client.close()
        return
    if args.jobs == 1:
        yield SerialExecutor()
        return
    from concurrent.futures import ProcessPoolExecutor

    ex = ProcessPoolExecutor(args.jobs)
    try:
        yield ex
    finally:
        ex.shutdown(cancel_futures=True)
