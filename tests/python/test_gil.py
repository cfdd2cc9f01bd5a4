"""The batch runs in C with the GIL released.

Two checks.  The direct one: while one thread is inside a long batch, another
thread keeps executing Python bytecode (with the GIL held it could not run at
all until the batch returned).  The one the issue asks for: two threads
triangulating large batches at once finish sooner than one thread doing both
batches in turn (this machine and CI have 2 cores).  Timings take the best of a
few repeats, which is robust to short disturbances; it needs the two cores
to be free (it cannot pass while other jobs saturate the machine).
"""

import os
import signal
import subprocess
import sys
import threading
import time

import numpy as np

import optri
from scenegen import project, three_view_rig

N = 20_000


def batch(rng):
    Ps, draw = three_view_rig(rng)
    X = draw(N)
    xs = [project(P, X) + rng.normal(0, 1.0, (N, 2)) for P in Ps]
    return Ps, xs


def test_python_keeps_running_while_a_batch_is_in_c(rng):
    Ps, xs = batch(rng)
    started, finished = threading.Event(), threading.Event()
    span = {}

    def work():
        started.set()
        t0 = time.perf_counter()
        optri.triangulate(Ps, xs)
        span["t"] = (t0, time.perf_counter())
        finished.set()

    th = threading.Thread(target=work)
    th.start()
    started.wait()
    stamps = []
    while not finished.is_set():
        stamps.append(time.perf_counter())
    th.join()
    t0, t1 = span["t"]
    inside = np.array([t for t in stamps if t0 <= t <= t1])
    # The longest stretch of the batch during which this thread ran no
    # bytecode.  Held GIL: the whole batch.  Released: scheduler noise.
    edges = np.concatenate([[t0], inside, [t1]])
    longest_gap = np.diff(edges).max()
    assert t1 - t0 > 0.05, "batch too short to tell"
    assert longest_gap < 0.25 * (t1 - t0), (longest_gap, t1 - t0)


def test_two_threads_on_large_batches_are_faster_than_one(rng):
    assert len(os.sched_getaffinity(0)) >= 2, "this check needs 2 cores"
    jobs = [batch(rng), batch(rng)]

    def run(job):
        optri.triangulate(*job)

    def serial():
        t = time.perf_counter()
        for job in jobs:
            run(job)
        return time.perf_counter() - t

    def parallel():
        threads = [threading.Thread(target=run, args=(job,)) for job in jobs]
        t = time.perf_counter()
        for th in threads:
            th.start()
        for th in threads:
            th.join()
        return time.perf_counter() - t

    t_serial = min(serial() for _ in range(5))
    t_parallel = min(parallel() for _ in range(5))
    # Perfect overlap gives 0.5; the Python glue around each call (argument
    # checks, stacking, output arrays) is serial, hence the margin.
    assert t_parallel < 0.75 * t_serial, (t_parallel, t_serial)


def test_ctrl_c_interrupts_a_long_batch():
    # The C layer hands the GIL back between chunks and checks for signals.
    code = (
        "import sys, numpy as np, optri\n"
        "sys.path.insert(0, %r)\n"
        "from scenegen import project, three_view_rig\n"
        "rng = np.random.default_rng(0)\n"
        "Ps, draw = three_view_rig(rng)\n"
        "X = draw(2_000_000)\n"
        "xs = [project(P, X) + rng.normal(0, 1.0, X[:, :2].shape) for P in Ps]\n"
        "print('start', flush=True)\n"
        "optri.triangulate(Ps, xs)\n"
        "print('finished', flush=True)\n"
    ) % os.path.dirname(os.path.abspath(__file__))
    proc = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    assert proc.stdout.readline().strip() == "start"
    time.sleep(0.5)
    t = time.perf_counter()
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=60)
    assert "KeyboardInterrupt" in err, err
    assert "finished" not in out
    # 2e6 points take a minute; an interrupt lands within a chunk (~0.1 s).
    assert time.perf_counter() - t < 10
