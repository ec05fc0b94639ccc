"""One pending re-evaluation of Snakemake's local scheduler at a time.

Snakemake 9's scheduler loop ends each pass that leaves ready jobs waiting by starting a
``threading.Timer`` of the job-rate limiter's timespan (``--max-jobs-per-timespan``,
default 100/1s) that wakes the loop again (``JobScheduler._schedule_reevalutation``).
Every wake-up starts another timer, and so does every pass a finished job triggers: after
k jobs have finished with others waiting for a core, k timer chains wake the loop k times
a second, and each wake-up stats the input files of every ready job and resets their
params and resources (measured on the default scene: docs/performance.md, "Snakemake's
own overhead").

A second pending timer only repeats the first one's wake-up, so :func:`coalesce` keeps
one: a wake-up that finds work to wait for starts the next, as before, and the loop
still wakes within one timespan of the rate limit's end.  Finished jobs wake the loop
themselves (not through a timer), so no job waits longer than before.
"""

import threading


def coalesce(scheduler_class):
    """Patch ``scheduler_class._schedule_reevalutation`` (Snakemake's spelling) so that at
    most one re-evaluation timer is pending per scheduler.  Returns False, changing
    nothing, where the class has no such method (another Snakemake version)."""
    if not callable(getattr(scheduler_class, "_schedule_reevalutation", None)):
        return False
    if getattr(scheduler_class, "_one_pending_timer", False):
        return True

    def schedule_reevaluation(self, delay):
        with _lock:
            if getattr(self, "_pending_reevaluation", None) is not None:
                return
            timer = threading.Timer(delay, _wake, args=(self,))
            timer.daemon = True            # a pending wake-up does not delay the exit
            self._pending_reevaluation = timer
        timer.start()

    scheduler_class._schedule_reevalutation = schedule_reevaluation
    scheduler_class._one_pending_timer = True
    return True


_lock = threading.Lock()


def _wake(scheduler):
    with _lock:
        scheduler._pending_reevaluation = None
    scheduler._open_jobs.release()
