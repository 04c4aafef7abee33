"""How training rollouts schedule a batch's episodes (rl/rollout.py's gather_in_order), with
threads and events standing in for worker processes and episodes."""
import concurrent.futures
import threading
import time

import pytest

from dexplore.rl.rollout import _finished, gather_in_order

WAIT_S = 10.0  # a schedule that never starts the awaited episode fails after this, instead of hanging


def _steps(episode):
    return episode["steps"]


def test_a_worker_free_before_the_next_episode_in_order_starts_another():
    # Episode 0 ends only after episodes 1 and 2 have ended. With two workers, 2 can start only
    # if the worker that finished 1 takes it while 0 still runs.
    ended = {i: threading.Event() for i in range(6)}
    started = []

    def episode(index):
        started.append(index)
        if index == 0:
            ok = ended[1].wait(WAIT_S) and ended[2].wait(WAIT_S)
            result = {"index": 0, "steps": 10, "ok": ok}
        else:
            result = {"index": index, "steps": 10, "ok": True}
        ended[index].set()
        return result

    with concurrent.futures.ThreadPoolExecutor(2) as pool:
        done, rest = gather_in_order(lambda i: pool.submit(episode, i), _steps, 30, workers=2)
        concurrent.futures.wait(rest)
    assert [e["index"] for e in done] == [0, 1, 2], "the batch is the first episodes in order"
    assert done[0]["ok"], "episode 2 started while episode 0 was still running"
    assert sorted(started)[:3] == [0, 1, 2]


def test_the_batch_is_the_first_episodes_reaching_the_target_whatever_the_timing():
    steps = [7, 3, 12, 5, 9, 4, 8, 6, 11, 2]
    release = threading.Event()

    def episode(index):
        if index % 3 == 0:
            release.wait(WAIT_S)  # the slow ones end last
        return {"index": index, "steps": steps[index]}

    def at_once(index):
        return {"index": index, "steps": steps[index]}

    serial, _ = gather_in_order(lambda i: _finished(at_once, i), _steps, 30, workers=1)
    with concurrent.futures.ThreadPoolExecutor(3) as pool:
        timer = threading.Timer(0.2, release.set)
        timer.start()
        parallel, rest = gather_in_order(lambda i: pool.submit(episode, i), _steps, 30, workers=3)
        concurrent.futures.wait(rest)
        timer.cancel()
    assert [e["index"] for e in serial] == [e["index"] for e in parallel] == [0, 1, 2, 3, 4]
    assert sum(e["steps"] for e in serial) >= 30 > sum(e["steps"] for e in serial[:-1])


def test_run_serially_it_runs_exactly_the_batch():
    started = []

    def episode(index):
        started.append(index)
        return {"steps": 4}

    done, rest = gather_in_order(lambda i: _finished(episode, i), _steps, 10, workers=1)
    assert len(done) == 3 and started == [0, 1, 2] and rest == []


def test_no_episode_starts_once_the_finished_ones_before_it_reach_the_target():
    # Episode 0 runs until 1..3 have finished, and a while longer: 1..3 reach the target on
    # their own, so no episode past them can be in the batch, and none may start meanwhile.
    third_ended = threading.Event()
    started = []

    def episode(index):
        started.append(index)
        if index == 0:
            third_ended.wait(WAIT_S)
            time.sleep(0.3)  # time for a wrong schedule to start episode 4
        if index == 3:
            third_ended.set()
        return {"steps": 5}

    with concurrent.futures.ThreadPoolExecutor(2) as pool:
        done, rest = gather_in_order(lambda i: pool.submit(episode, i), _steps, 15, workers=2)
        concurrent.futures.wait(rest)
    assert len(done) == 3
    assert third_ended.is_set()
    assert sorted(started) == [0, 1, 2, 3], started


def test_a_failed_episode_fails_the_batch_and_nothing_past_it_starts():
    started = []

    def episode(index):
        started.append(index)
        if index == 1:
            raise RuntimeError("episode 1 broke")
        return {"steps": 1}

    with pytest.raises(RuntimeError, match="episode 1 broke"):
        gather_in_order(lambda i: _finished(episode, i), _steps, 100, workers=1)
    assert started == [0, 1]
