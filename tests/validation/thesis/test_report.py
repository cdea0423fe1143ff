"""``rmp-pin validate --report DIR``: a self-contained HTML page and its figures."""

import base64
import re

import numpy as np
import pytest
from matplotlib import image

from validation.cli.main import main
from validation.thesis.report import BAR_CHART_SIZE_PX, TIMELINE_SIZE_PX, figure_file_name
from validation.thesis.sea_trial import load_miis


@pytest.fixture(scope="module")
def report_dir(tmp_path_factory):
    directory = tmp_path_factory.mktemp("report")
    assert main(["validate", "--report", str(directory)]) == 0
    return directory


def assert_not_blank(path, size_px):
    pixels = image.imread(path)
    height, width = pixels.shape[:2]
    assert (width, height) == size_px
    rgb = pixels[..., :3].reshape(-1, 3)
    assert len(np.unique(rgb, axis=0)) > 10
    assert (rgb.std(axis=0) > 0.01).any()


def test_the_bar_chart_exists_has_its_size_and_is_not_blank(report_dir):
    assert_not_blank(report_dir / "figures" / "pct_cor_by_participant.png", BAR_CHART_SIZE_PX)


def test_every_run_with_an_mii_has_a_timeline_of_its_size_that_is_not_blank(report_dir):
    runs = sorted(set(load_miis()["run_id"]))
    for run_id in runs:
        assert_not_blank(report_dir / "figures" / figure_file_name(run_id), TIMELINE_SIZE_PX)
    assert len(list((report_dir / "figures").glob("timeline_*.png"))) == len(runs)


def test_the_html_embeds_every_figure_and_links_to_no_file(report_dir):
    page = (report_dir / "report.html").read_text(encoding="utf-8")
    images = re.findall(r'<img src="data:image/png;base64,([^"]+)"', page)
    assert len(images) == 1 + len(set(load_miis()["run_id"]))
    assert all(base64.b64decode(data).startswith(b"\x89PNG") for data in images)
    assert not re.search(r'(src|href)="(?!data:)', page)
    for title in ("Table 5.1", "Table 5.2", "Table 5.3", "Table 5.4"):
        assert title in page


def test_a_failed_report_leaves_no_half_written_folder(tmp_path, monkeypatch):
    import validation.thesis.report as report

    def fail(*args, **kwargs):
        raise RuntimeError("drawing failed")

    monkeypatch.setattr(report, "draw_timeline", fail)
    with pytest.raises(RuntimeError):
        report.write_report(tmp_path / "out")
    assert not (tmp_path / "out" / "report.html").exists()
    assert [p.name for p in tmp_path.iterdir() if not p.name.startswith(".")] in ([], ["out"])
