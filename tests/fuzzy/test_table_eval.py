"""evalfis on a CSV: input columns by name, errors naming row and column."""

import pytest

from smds_cli.errors import InputDataError
from smds_cli.fuzzy.table_eval import evaluate_table


def test_evaluates_named_columns_in_any_order(tmp_path, paper_system):
    path = tmp_path / "in.csv"
    path.write_text("Fn_s,Ft_s\n400,300\n")
    result = evaluate_table(paper_system, path)
    assert result.columns.tolist() == ["Ft_s", "Fn_s", "Sm_s"]


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("Ft_s\n1\n", "missing input column"),
        ("Ft_s,Fn_s\n1,x\n", "row 2, column Fn_s: expected a finite number, but got 'x'"),
        ("Ft_s,Fn_s\n1,2\n3,inf\n", "row 3, column Fn_s: expected a finite number, but got 'inf'"),
        ("Ft_s,Fn_s\n1,2\n3,1e400\n", "row 3, column Fn_s: expected a finite number, but got '1e400'"),
    ],
)
def test_bad_tables(tmp_path, paper_system, text, message):
    path = tmp_path / "in.csv"
    path.write_text(text)
    with pytest.raises(InputDataError, match=message):
        evaluate_table(paper_system, path)


def test_out_of_range_error_names_the_file_row(tmp_path, paper_system):
    path = tmp_path / "in.csv"
    path.write_text("Ft_s,Fn_s\n300,400\n900,6429\n")
    with pytest.raises(InputDataError, match=r"in.csv: input 'Fn_s' in row 3 is 6429, outside its range"):
        evaluate_table(paper_system, path, out_of_range="error")
    assert evaluate_table(paper_system, path, out_of_range="nan")["Sm_s"].isna().tolist() == [False, True]


def test_nan_rows_are_not_reported_as_no_rule_fired(tmp_path, paper_system):
    # Ft_s = -100 fires no rule of the paper's SMDS; under "nan" that row is NaN, and only its
    # being outside the range is reported.
    import warnings

    path = tmp_path / "in.csv"
    path.write_text("Ft_s,Fn_s\n300,400\n-100,400\n")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        result = evaluate_table(paper_system, path, out_of_range="nan")
    assert result["Sm_s"].isna().tolist() == [False, True]
    assert [str(w.message) for w in caught] == [
        "1 value(s) of input 'Ft_s' outside its range [0.0, 900.0] (first -100); outputs set to NaN"
    ]
