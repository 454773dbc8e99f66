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
