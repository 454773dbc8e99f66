"""The paper's layouts: Table 9 as printed (Human and SMDS rows, one column per point)."""

from smds_cli.datasets import dataset_path
from smds_cli.paper.comparison import compare
from smds_cli.paper.layouts import design_layouts, points_layout, table9_layout
from smds_cli.trials.human_table import read_human_table


def test_layout_has_human_and_smds_rows(paper_system):
    result = compare(paper_system, read_human_table(dataset_path("paper", "human_optimum.csv")))
    layout = table9_layout(result)
    assert layout["source"].tolist() == ["Human", "SMDS", "Human", "SMDS"]
    assert layout.shape == (4, 17)


def test_table9_shows_intervals_under_the_human_rows(paper_system):
    human = read_human_table(dataset_path("paper", "human_optimum.csv"))
    with_ci = human.assign(ci_low_gf=human["sm_gf"] - 4, ci_high_gf=human["sm_gf"] + 6)
    layout = table9_layout(compare(paper_system, with_ci))
    assert layout["source"].tolist() == ["Human", "Human bootstrap interval", "SMDS"] * 2
    assert layout.iloc[1, 2] == "29-39"  # 300 gf / 0.75: 33 - 4 to 33 + 6 gf
    shown = points_layout(compare(paper_system, with_ci))
    assert shown["human_ci_gf"].iloc[0] == "29.0-39.0"


def test_design_layouts_put_the_methods_side_by_side(paper_system):
    from smds_cli.design.build import build_fis

    layouts = dict(
        design_layouts(build_fis(read_human_table(dataset_path("paper", "human_optimum.csv")), None, paper_system))
    )
    fit = next(table for title, table in layouts.items() if title.startswith("Fit against"))
    assert list(fit.columns) == [
        "figure",
        "default, in-sample",
        "default, leave-one-out",
        "tune, in-sample",
        "tune, leave-one-out",
        "paper's SMDS, in-sample",
    ]
    surface = next(table for title, table in layouts.items() if title.startswith("Output surface"))
    assert surface["monotone"].tolist() == ["yes", "no"]
