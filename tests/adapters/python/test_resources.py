"""Resources: no memory is kept per call, and the array calls release the GIL."""

import threading
import time

import numpy as np
import pytest

import gapstiff as gs


E16 = np.linspace(0.5, 0.8, 16)
BAD = np.full(16, 0.6)
BAD[9] = -1.0


def refused():
    try:
        gs.shear_modulus(BAD, 1e5, 0.2)
    except gs.InvalidState:
        return
    raise AssertionError("not refused")


CALLS = {
    "scalar": lambda: gs.shear_modulus(0.517, 100e3, psi_a=0.289, preset="dem-spherical"),
    "array": lambda: gs.shear_modulus(E16, 1e5, 0.2),
    "gradient": lambda: gs.shear_modulus_gradient(E16, 1e5, 0.2),
    "relation": lambda: gs.coarse_volume_fraction(E16, 0.3),
    "evaluate": lambda: gs.evaluate(0.6, 1e5, 0.3),
    "refusal": refused,
}


@pytest.mark.parametrize("name", list(CALLS))
def test_no_memory_kept_per_call(name, resident_kib):
    """10^5 calls: resident memory after them within 1 MiB of what it was after 10^4 calls (a
    leak of the smallest object a call makes, a 24-byte float, would add 2.3 MiB; of a result
    array or an exception, far more)."""
    call = CALLS[name]
    for _ in range(10_000):
        call()
    before = resident_kib()
    for _ in range(100_000):
        call()
    after = resident_kib()
    assert after - before < 1024, (name, before, after)


@pytest.mark.parametrize("function", ["shear_modulus", "coarse_volume_fraction"])
def test_array_calls_release_the_gil(function):
    """Two threads evaluate 2e6 states each. With the GIL held the library's loops of the two
    could not overlap in time; released, they do (asserted from the start and end that each
    thread's call records inside, with the GIL released, rather than from a speed-up, so that a
    loaded machine does not fail it). Five rounds; the calls must overlap in at least one."""
    n = 2_000_000
    e = np.linspace(0.5, 0.8, n)
    s3 = np.linspace(50e3, 200e3, n)
    if function == "shear_modulus":
        def call():
            return gs.shear_modulus(e, s3, 0.2)
    else:
        def call():
            return gs.coarse_volume_fraction(e, 0.2)
    call()
    overlaps = []
    for _ in range(5):
        barrier = threading.Barrier(2)
        intervals = [None, None]

        def work(i):
            barrier.wait()
            t0 = time.monotonic_ns()
            call()
            t1 = time.monotonic_ns()
            intervals[i] = (t0, t1) + tuple(gs._gapstiff._last_kernel_interval())

        threads = [threading.Thread(target=work, args=(i,)) for i in range(2)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        for t0, t1, start, end in intervals:
            assert t0 <= start < end <= t1  # each thread's own interval, inside its call
        (_, _, a0, a1), (_, _, b0, b1) = intervals
        overlaps.append(min(a1, b1) - max(a0, b0))
    assert max(overlaps) > 0, overlaps
