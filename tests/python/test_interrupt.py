"""Ctrl-C stops a run as SIGINT stops `softservo run`; the GIL is released meanwhile."""
import json
import os
import signal
import threading
import time

import pytest

import softservo


def never_converging(fast_task):
    # Wall clock and a tolerance no run reaches: still going when interrupted.
    return dict(config=fast_task, clock="wall",
                set={"task.tolerance": [1e-9, 1e-9], "task.duration": 120.0})


def test_ctrl_c_stops_the_run_with_complete_outputs(fast_task, tmp_path):
    counted = {"n": 0}
    running = threading.Event()

    def other_python_thread():
        running.set()
        while counted["n"] >= 0:
            counted["n"] += 1
            time.sleep(0.001)
            if counted["n"] == 200:  # Python ran while the run went on: the GIL was free
                os.kill(os.getpid(), signal.SIGINT)

    worker = threading.Thread(target=other_python_thread, daemon=True)
    worker.start()
    running.wait()
    with pytest.raises(KeyboardInterrupt):
        softservo.run(out=tmp_path, **never_converging(fast_task))
    counted_then = counted["n"]
    counted["n"] = -10**9  # stops the thread
    assert counted_then >= 200
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["stop_reason"] == "interrupted" and not summary["converged"]
    assert summary["robots_stopped"]
    # Every cycle is in log.csv, and the directory reads back as a run.
    run = softservo.load_run(tmp_path)
    assert len(run.values) == summary["cycles"]
    assert run.values[-1, 0] == pytest.approx(summary["time_s"])


def test_a_run_after_an_interrupted_one_runs_normally(fast_task, tmp_path):
    timer = threading.Timer(0.5, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            softservo.run(**never_converging(fast_task))
    finally:
        timer.cancel()
    assert softservo.run(fast_task).converged  # the stop request was cleared
