"""Tables 5.1-5.4 recomputed from Appendix C and compared cell by cell with the printed ones."""

import pandas as pd
import pytest

from validation.thesis.scoring import score_runs, total
from validation.thesis.sea_trial import TABLE_PARTICIPANTS, load_miis, load_runs, score_sea_trial
from validation.thesis.thesis_tables import (
    compare_tables,
    compare_with_langlois,
    format_value,
    recompute_tables,
    reproduced_rows,
)


@pytest.fixture(scope="module")
def comparison():
    return compare_tables()


def test_every_differing_cell_is_explained_and_no_agreeing_cell_is(comparison):
    assert (comparison.loc[~comparison["agrees"], "explanation"].str.len() > 0).all()
    assert (comparison.loc[comparison["agrees"], "explanation"] == "").all()


def test_a_cell_agrees_only_when_the_recomputed_value_prints_as_the_printed_text(comparison):
    for cell in comparison.itertuples():
        assert cell.agrees == (format_value(cell.column, cell.recomputed) == cell.printed)


def test_the_rows_the_data_reproduce_are_the_documented_ones(comparison):
    rows = reproduced_rows(comparison)
    reproduced = rows.loc[rows["reproduced"]].groupby("table")["row"].apply(list).to_dict()
    assert reproduced == {
        "5.1": ["Q1", "Q2", "Q4", "Q7", "D2"],
        "5.2": ["Q1", "Q2", "Q4", "Q6", "Q7"],
    }


def test_recomputed_participant_rows_add_up_to_the_recomputed_total():
    cells = recompute_tables()
    for table in ("5.1", "5.2"):
        for column in ("ident", "pred", "fp", "fn", "cor"):
            values = cells.loc[(cells["table"] == table) & (cells["column"] == column)]
            values = values.set_index("row")["recomputed"]
            assert values.drop("Total").sum() == values["Total"]


def test_table_5_3_is_the_share_of_the_recomputed_totals():
    cells = recompute_tables().set_index(["table", "row", "column"])["recomputed"]
    fp, pred = cells[("5.1", "Total", "fp")], cells[("5.1", "Total", "pred")]
    assert cells[("5.3", "Total", "fp_pct")].iloc[0] == pytest.approx(100 * fp / pred)


def test_scoring_all_runs_at_once_gives_the_total_of_the_participant_rows():
    # A second path to the totals: one score_runs call over every run, no grouping.
    miis = load_miis()
    runs = load_runs()
    for model in ("ip", "rmp"):
        direct = total(
            score_runs(
                miis[miis["source"] == "observed"],
                miis[miis["source"] == model],
                run_ids=runs["run_id"],
            )
        )
        grouped = score_sea_trial(model).sum()
        for column in ("ident", "pred", "cor", "fn", "fp"):
            assert direct[column].iloc[0] == grouped[column]


def test_a_run_whose_times_are_left_out_is_named_when_it_reproduces_the_printed_row(comparison):
    cells = comparison[(comparison["table"] == "5.1") & (comparison["row"] == "Q6")]
    explained = cells.loc[~cells["agrees"], "explanation"]
    assert explained.str.contains("without the IP predictions of run Q6-14:21").all()


def test_a_printed_percentage_that_is_not_its_own_ratio_is_called_so(comparison):
    cell = comparison[
        (comparison["table"] == "5.2")
        & (comparison["row"] == "Q3")
        & (comparison["column"] == "pct_cor")
    ].iloc[0]
    assert "is not its own ratio" in cell.explanation


def test_a_wider_window_never_lowers_any_recomputed_cor():
    narrow = recompute_tables(window_s=3.0).set_index(["table", "row", "column"])["recomputed"]
    wide = recompute_tables(window_s=8.0).set_index(["table", "row", "column"])["recomputed"]
    cor = [k for k in narrow.index if k[2] == "cor"]
    assert (wide[cor] >= narrow[cor]).all()


def test_the_langlois_comparison_uses_the_printed_2009_totals():
    langlois = compare_with_langlois()
    row_2009 = langlois.loc[langlois["model"] == "langlois2009"].iloc[0]
    assert row_2009["pp_over_2009"] == 0
    printed_ip = langlois[(langlois["model"] == "ip") & (langlois["basis"] == "printed")].iloc[0]
    assert printed_ip["pp_over_2009"] == pytest.approx(printed_ip["pct_cor"] - row_2009["pct_cor"])


def test_participants_of_the_tables_come_in_printed_order():
    assert score_sea_trial("ip").index.tolist() == list(TABLE_PARTICIPANTS)
    assert isinstance(score_sea_trial("rmp", by="stance"), pd.DataFrame)
