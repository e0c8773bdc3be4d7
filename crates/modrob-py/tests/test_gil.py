"""Long calls release the GIL: another Python thread runs while they work."""

import threading
import time

import numpy as np

import modrob
from conftest import FIXTURES


def progress_during(call, seconds=0.4):
    """How many times the main thread got to run while another thread repeated
    `call` for `seconds`."""
    done = threading.Event()
    started = threading.Event()

    def work():
        started.set()
        t = time.perf_counter()
        while time.perf_counter() - t < seconds:
            call()
        done.set()

    t = threading.Thread(target=work)
    t.start()
    started.wait()
    n = 0
    while not done.is_set():
        n += 1
    t.join()
    return n


def test_fk_many_releases_the_gil():
    m = modrob.Model(modrob.Aim.from_file(FIXTURES / "aims" / "arm-6r.aim"))
    q = np.random.default_rng(1).uniform(-3, 3, (50_000, 6))
    # `sorted` holds the GIL all through (C code, no bytecode to switch at): the main
    # thread runs only between two calls, about a switch interval (5 ms) each
    data = np.random.default_rng(2).random(1_000_000).tolist()
    held = progress_during(lambda: sorted(data))
    released = progress_during(lambda: m.fk_many(q, link=7))
    assert released > 3 * held, (released, held)
