"""The error classes and the one mapping from exceptions to exit codes."""

from __future__ import annotations

import argparse

import pytest

from fuzzynsb import cli
from fuzzynsb.errors import (
    EXIT_ERROR,
    EXIT_INTERRUPTED,
    EXIT_NEGATIVE,
    FuzzyNSBError,
    InputError,
    OptimizationError,
    RuleFileError,
    ScenarioError,
    SimulationError,
    Terminated,
    exit_code,
)


def test_exit_code_numbers() -> None:
    assert (EXIT_NEGATIVE, EXIT_ERROR, EXIT_INTERRUPTED) == (1, 2, 130)


@pytest.mark.parametrize(
    "exc",
    [
        InputError("x"),
        RuleFileError("x", file="r.yaml", line=3),
        ScenarioError("x"),
        SimulationError("x", step=4),
        OptimizationError("x"),
    ],
)
def test_every_error_exits_2(exc: FuzzyNSBError) -> None:
    assert exit_code(exc) == 2 == type(exc).exit_code


def test_other_exceptions() -> None:
    assert exit_code(KeyboardInterrupt()) == 130
    assert exit_code(Terminated()) == 143 == 128 + 15  # 128 + SIGTERM
    assert isinstance(Terminated(), KeyboardInterrupt) and not isinstance(Terminated(), Exception)
    assert exit_code(BrokenPipeError()) == 141
    with pytest.raises(TypeError, match="no exit code for ZeroDivisionError"):
        exit_code(ZeroDivisionError())


def test_input_error_fields_and_text() -> None:
    err = RuleFileError("got 0", file="r.yaml", line=3, key="distance", expected="a number > 0")
    assert isinstance(err, InputError) and isinstance(err, ValueError)
    assert str(err) == "r.yaml:3: distance: got 0 (expected a number > 0)"


@pytest.mark.parametrize(
    ("exc", "code"),
    [
        (OptimizationError("solver SCIPY failed"), 2),
        (SimulationError("non-finite state", step=3), 2),
        (ScenarioError("bad", key="time.dt"), 2),
        (KeyboardInterrupt(), 130),
    ],
)
def test_main_uses_the_mapping(
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
    exc: BaseException,
    code: int,
) -> None:
    real = cli.build_parser

    def fails(args: argparse.Namespace) -> int:
        raise exc

    def parser() -> argparse.ArgumentParser:
        p = real()
        sub = next(a for a in p._actions if isinstance(a, argparse._SubParsersAction))
        sub.choices["design"].set_defaults(func=fails)
        return p

    monkeypatch.setattr(cli, "build_parser", parser)
    assert cli.main(["design", "x.yaml"]) == code
    err = capsys.readouterr().err
    assert len(err.splitlines()) == 1 and "Traceback" not in err
    assert str(exc) in err or isinstance(exc, KeyboardInterrupt)
