"""smds compare: Table 9 in Markdown and LaTeX, and the points left out."""


def test_compare_markdown_and_latex(run):
    markdown = run("compare", "--format", "markdown")
    assert markdown.exit_code == 0
    assert "| Sm (gf) | SMDS | 35 | 43 | 68 | 103 | 180 |" in markdown.stdout
    latex = run("compare", "--format", "latex")
    assert "\\toprule" in latex.stdout and "\\bottomrule" in latex.stdout


def test_compare_terminal_lists_left_out_points(run):
    result = run("compare")
    assert result.exit_code == 0
    assert "Points left out" in result.stdout and "Mean absolute error (gf)" in result.stdout


def test_compare_rejects_an_infinite_cof(run, tmp_path):
    table = tmp_path / "human.csv"
    table.write_text("weight_gf,cof,status,n_trials,n_used,sm_gf,sm_pct\n300,inf,ok,70,70,46,17\n")
    result = run("compare", "--human", table)
    assert result.exit_code == 1
    assert "row 2, column cof: expected a finite number, but got inf" in result.stderr


def test_compare_shows_intervals_when_the_table_has_them(run, tmp_path):
    table = tmp_path / "human.csv"
    table.write_text(
        "weight_gf,cof,status,n_trials,n_used,sm_gf,sm_pct,ci_low_gf,ci_high_gf\n"
        "300,0.55,ok,70,70,46,17,42.4,85.1\n500,0.07,OL,70,0,,,,\n"
    )
    wide = run("compare", "--human", table, "--format", "markdown")
    assert wide.exit_code == 0 and "| Sm (gf) | Human bootstrap interval | 42-85 |" in wide.stdout
    terminal = run("compare", "--human", table)
    assert "42.4-85.1" in terminal.stdout
