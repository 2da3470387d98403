"""The time box: it interrupts a block that runs too long and leaves an outer alarm
(the ``--time-limit`` of ``plan``) in place."""

from __future__ import annotations

import ctypes
import signal
import time

import pytest

from smtplan_amao.timebox import REPEAT_S, Expired, timebox


class _Outer(Exception):
    pass


def _outer_alarm(seconds: float):
    def expire(signum, frame):
        raise _Outer()

    previous = signal.signal(signal.SIGALRM, expire)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    return previous


def _clear(previous) -> None:
    signal.setitimer(signal.ITIMER_REAL, 0)
    signal.signal(signal.SIGALRM, previous)


def test_a_block_that_runs_too_long_is_interrupted() -> None:
    with pytest.raises(Expired), timebox(0.2):
        time.sleep(10)


def test_a_quick_block_finishes_and_no_limit_means_none() -> None:
    with timebox(5):
        done = True
    with timebox(None):
        time.sleep(0.01)
    assert done and signal.getitimer(signal.ITIMER_REAL) == (0.0, 0.0)


def test_the_outer_alarm_gets_back_what_is_left_of_it() -> None:
    previous = _outer_alarm(5.0)
    try:
        with pytest.raises(Expired), timebox(0.2):
            time.sleep(10)
        left, _ = signal.getitimer(signal.ITIMER_REAL)
        assert 4.0 < left < 4.9
        assert signal.getsignal(signal.SIGALRM) is not previous  # the outer handler
    finally:
        _clear(previous)


def test_an_earlier_outer_alarm_still_fires() -> None:
    previous = _outer_alarm(0.2)
    try:
        with pytest.raises(_Outer), timebox(10):
            time.sleep(10)
    finally:
        _clear(previous)


def test_the_exception_raised_can_be_chosen() -> None:
    with pytest.raises(_Outer), timebox(0.2, _Outer):
        time.sleep(10)
    with pytest.raises(_Outer), timebox(0, _Outer):
        pass


class _SlowToFree:
    def __del__(self) -> None:
        time.sleep(0.3)  # the alarm falls in here, and Python ignores what __del__ raises


@pytest.mark.filterwarnings("ignore::pytest.PytestUnraisableExceptionWarning")
def test_an_expiry_swallowed_by_a_finaliser_is_raised_again() -> None:
    """z3 frees its solvers in ``__del__``; an alarm that lands there must not be lost."""
    with pytest.raises(Expired), timebox(0.1):
        _SlowToFree()  # freed at once, while the alarm goes off
        while True:
            time.sleep(0.01)


@pytest.mark.filterwarnings("ignore::pytest.PytestUnraisableExceptionWarning")
def test_an_outer_box_still_repeats_after_an_inner_one() -> None:
    """An agenda search's box holds the decoder's boxes: once an inner box has given
    the outer alarm back, an expiry of the outer swallowed by a finaliser is raised
    again (the alarm was given back without its repeat)."""
    began = time.monotonic()
    with pytest.raises(_Outer), timebox(0.3, _Outer):
        with timebox(0.05):
            pass
        with timebox(10):  # the outer alarm comes first: kept, with its repeat
            assert signal.getitimer(signal.ITIMER_REAL)[1] == pytest.approx(REPEAT_S)
        _SlowToFree()  # freed at once, while the outer alarm goes off
        while time.monotonic() < began + 3:
            time.sleep(0.01)
    assert time.monotonic() - began < 3


class _SlowInt:
    """A ctypes argument whose conversion outlasts the box (a z3 call's arguments are
    converted in Python): the expiry is raised inside the conversion."""

    @classmethod
    def from_param(cls, obj: object) -> ctypes.c_int:
        time.sleep(1.0)
        return ctypes.c_int(0)


def test_an_expiry_that_ctypes_wraps_is_raised_as_itself() -> None:
    labs = ctypes.CDLL(None).labs
    labs.argtypes = [_SlowInt]
    with pytest.raises(_Outer):  # (an ArgumentError without the unwrapping)
        with timebox(0.05, _Outer):
            labs(_SlowInt())


def test_a_ctypes_error_of_its_own_passes_through() -> None:
    labs = ctypes.CDLL(None).labs
    labs.argtypes = [ctypes.c_long]
    with pytest.raises(ctypes.ArgumentError):
        with timebox(5.0):
            labs("not a number")
