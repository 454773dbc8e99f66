"""The table reader: only regular files are read, trailing commas pass, a value past the header
is named, and no hostile table escapes the error family."""

import os

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from smds_cli.errors import InputDataError
from smds_cli.user_tables import check_regular_file, read_csv_table


def test_only_regular_files_are_read(tmp_path):
    fifo = tmp_path / "pipe.csv"
    os.mkfifo(fifo)
    with pytest.raises(InputDataError, match="FIFO"):
        read_csv_table(fifo, InputDataError)  # would block forever if opened
    with pytest.raises(InputDataError, match="it is a folder"):
        check_regular_file(tmp_path, InputDataError)
    with pytest.raises(InputDataError, match="no such file"):
        read_csv_table(tmp_path / "none.csv", InputDataError)


def test_trailing_commas_are_read_and_an_extra_value_is_named(tmp_path):
    # A spreadsheet's trailing comma (an empty field past the header) changes nothing; a value
    # there would have shifted every column into an index before: now its line is named.
    trailing = tmp_path / "trailing.csv"
    trailing.write_text("# made by hand\nFt_s,Fn_s\n100,200,\n\n300,400,\n")
    table = read_csv_table(trailing, InputDataError)
    assert table.to_dict("list") == {"Ft_s": [100, 300], "Fn_s": [200, 400]}
    extra = tmp_path / "extra.csv"
    extra.write_text("Ft_s,Fn_s\n100,200\n1,2,3\n")
    with pytest.raises(
        InputDataError, match=r"extra.csv: line 3 has 3 fields, more than the header's 2 \(extra value '3'\)"
    ):
        read_csv_table(extra, InputDataError)
    lenient = read_csv_table(extra, InputDataError, lenient=True)
    assert lenient.attrs["extra_fields"] == {1: (3, "3 fields, more than the header's 2 (extra value '3')")}


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(
    text=st.text(alphabet=st.sampled_from(list('ab,,,\n\n12.#" \x00\r\ufeffé-')), max_size=60), lenient=st.booleans()
)
def test_no_table_text_escapes_the_error_family(tmp_path, text, lenient):
    # Hostile tables (fields past the header, quotes, NUL, BOMs, comments): a table or one error.
    path = tmp_path / "table.csv"
    path.write_text(text, encoding="utf-8")
    try:
        read_csv_table(path, InputDataError, lenient=lenient)
    except InputDataError as problem:
        assert "\n" not in str(problem)


def test_comments_are_lines_that_start_with_a_hash(tmp_path):
    # '#' inside a cell is text (it cut rows short before: "P#1,..." read as "P"); a line whose
    # first non-blank character is '#' is a comment, also between rows; a quoted cell may span a
    # line that starts with '#'. Truth: the cells written.
    path = tmp_path / "table.csv"
    path.write_text('# header note\nname,value\nP#1,1\n   # aside\nP#2,2 \n"two\n# lines",3\n')
    table = read_csv_table(path, InputDataError, ("name",))
    assert table["name"].tolist() == ["P#1", "P#2", "two\n# lines"] and table["value"].tolist() == [1, 2, 3]
    plain = tmp_path / "plain.csv"
    plain.write_text("name,value\nP#1,1\n#P2,2\n")
    assert read_csv_table(plain, InputDataError, ("name",))["name"].tolist() == ["P#1"]


def test_a_column_named_twice_is_an_error_naming_both(tmp_path):
    # pandas renames the second "Ft_s" to "Ft_s.1" without a word; which one was meant is unknown.
    path = tmp_path / "table.csv"
    path.write_text("Ft_s,Fn_s, Ft_s\n1,2,3\n")
    with pytest.raises(InputDataError, match=r"column 'Ft_s' appears twice \(columns 1 and 3\)"):
        read_csv_table(path, InputDataError)
    trailing = tmp_path / "trailing.csv"
    trailing.write_text("Ft_s,Fn_s,,\n1,2,,\n")  # empty names, as trailing commas leave, are no repeat
    assert list(read_csv_table(trailing, InputDataError).columns[:2]) == ["Ft_s", "Fn_s"]


def test_a_table_past_the_size_limit_is_one_line(tmp_path, monkeypatch):
    import smds_cli.user_tables as user_tables

    path = tmp_path / "table.csv"
    path.write_text("a\n" + "1\n" * 600)  # 1,202 bytes against a limit of 1,000 set here
    monkeypatch.setattr(user_tables, "MAX_TABLE_BYTES", 1000)
    with pytest.raises(InputDataError, match=r"holds 0.00115 MiB, more than a table may \(0.000954 MiB\)"):
        read_csv_table(path, InputDataError)
