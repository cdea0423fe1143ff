"""The tests' own rule for missing programs: skip on a developer's machine, fail under CI."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest
import qpsolvers
from required_programs import qp_backends_report, require_tool, uninstalled_qp_backends

MISSING = "rmp-pin-no-such-program"
ROOT = Path(__file__).resolve().parent.parent


def test_a_missing_program_fails_the_test_under_ci_naming_it_and_how_to_install_it(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    monkeypatch.setenv("CI", "true")
    with pytest.raises(pytest.fail.Exception) as failed:
        require_tool(MISSING)
    assert MISSING in str(failed.value)
    assert "apt-get install -y chromium ffmpeg" in str(failed.value)


def test_a_missing_program_skips_the_test_with_its_reason_outside_ci(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    monkeypatch.delenv("CI", raising=False)
    with pytest.raises(pytest.skip.Exception) as skipped:
        require_tool(MISSING)
    assert MISSING in str(skipped.value)
    assert "apt-get install -y chromium ffmpeg" in str(skipped.value)


def test_chromium_missing_from_path_fails_under_ci(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    monkeypatch.setenv("CI", "true")
    monkeypatch.setenv("PATH", str(tmp_path))  # nothing to run in there
    with pytest.raises(pytest.fail.Exception, match="'chromium' was not found"):
        require_tool("chromium")


def test_a_program_on_path_is_returned_under_ci(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    program = tmp_path / "chromium-browser"  # one of the names Chromium goes by
    program.write_text("#!/bin/sh\n")
    program.chmod(0o755)
    monkeypatch.setenv("CI", "true")
    monkeypatch.setenv("PATH", str(tmp_path))
    assert require_tool("chromium") == str(program)


def test_the_report_header_is_one_line_splitting_qpsolvers_backends_into_tested_and_not() -> None:
    header = qp_backends_report()
    assert "\n" not in header
    tested, untested = header.removeprefix("qpsolvers backends tested: ").split(
        "; not installed, not tested: "
    )
    untested = untested.removesuffix(" (pip install qpsolvers[<name>])")
    assert tested.split(", ") == sorted(qpsolvers.available_solvers)
    assert untested.split(", ") == (uninstalled_qp_backends() or ["none"])
    # qpsolvers' own support list, which the uninstalled names are drawn from, is whole:
    # quadprog, its oldest backend, is there whether installed or not.
    assert "quadprog" in {*tested.split(", "), *untested.split(", ")}


def run_ci_script_where_apt_get_fails(tmp_path: Path) -> subprocess.CompletedProcess[str]:
    """``.ci/run``, copied to a scratch checkout, on a PATH with no Chromium or ffmpeg and
    an ``apt-get`` that always fails."""
    checkout = tmp_path / "checkout"
    (checkout / ".ci").mkdir(parents=True)
    shutil.copy2(ROOT / ".ci" / "run", checkout / ".ci" / "run")
    shutil.copy2(ROOT / "README.md", checkout / "README.md")
    bin_dir = tmp_path / "bin"
    bin_dir.mkdir()
    for program in ("bash", "dirname", "awk", "sed", "rm"):
        found = shutil.which(program)
        assert found, program
        (bin_dir / program).symlink_to(found)
    apt_get = bin_dir / "apt-get"
    apt_get.write_text("#!/bin/sh\necho 'E: Unable to locate package chromium' >&2\nexit 100\n")
    apt_get.chmod(0o755)
    return subprocess.run(
        [str(bin_dir / "bash"), str(checkout / ".ci" / "run")],
        capture_output=True,
        text=True,
        env={"PATH": str(bin_dir), "HOME": str(tmp_path)},
        timeout=60,
    )


def test_the_ci_script_stops_with_an_error_when_apt_get_cannot_install_chromium(
    tmp_path: Path,
) -> None:
    result = run_ci_script_where_apt_get_fails(tmp_path)
    assert result.returncode == 1
    assert "cannot install chromium and ffmpeg" in result.stderr
    assert "README command" not in result.stdout  # neither install nor tests ran
