import argparse

import pandas as pd
import pytest

from rmp_pin.exceptions import ParameterError
from validation.cli import push_recovery


def parse(argv):
    parser = argparse.ArgumentParser()
    push_recovery.add_arguments(parser)
    return parser.parse_args(argv)


def test_push_recovery_prints_the_table_and_writes_the_csv(tmp_path, capsys):
    out = tmp_path / "push.csv"
    status = push_recovery.run(
        parse(["--direction", "backward", "--tolerance", "2", "--csv", str(out)])
    )
    assert status == 0
    printed = capsys.readouterr().out
    assert "backward" in printed and "ratio" in printed
    row = pd.read_csv(out).iloc[0]
    # The IP's backward limit is the heel's: m ω l = 78 · 3.36 · 0.06 ≈ 15.7 N·s.
    assert abs(row["ip_max_push_ns"] - 15.7) <= 2.0
    assert row["ratio"] == pytest.approx(row["rmp_max_push_ns"] / row["ip_max_push_ns"])
    assert row["ratio"] > 1.0


def test_a_bad_tolerance_raises_the_parameter_error_the_cli_reports():
    with pytest.raises(ParameterError, match="tolerance_ns"):
        push_recovery.run(parse(["--tolerance", "-1"]))
