from pathlib import Path

import pytest

FIXTURES = Path(__file__).parent / "fixtures"


@pytest.fixture
def write(tmp_path):
    """Write text to a file in a temporary folder and return its path."""

    def _write(name: str, text: str) -> Path:
        path = tmp_path / name
        path.write_text(text)
        return path

    return _write


def assert_val_agrees(domain: Path, problem: Path, plan: Path) -> None:
    """VAL's verdict on a plan file is ours (skipped where VAL is not installed)."""
    from smtplan_amao.pipeline import load_task
    from smtplan_amao.plan import read_plan
    from smtplan_amao.val import ValUnavailable, validate_with_val
    from smtplan_amao.validate import validate

    steps = read_plan(plan)
    try:
        verdict = validate_with_val(domain, problem, steps)
    except ValUnavailable as exc:
        pytest.skip(f"VAL not available: {exc}")
    ours = validate(load_task(domain, problem), steps).valid
    assert verdict.verdict == ("valid" if ours else "invalid"), verdict.output
