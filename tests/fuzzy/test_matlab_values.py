"""MATLAB number lists as .fis files write them: pi, signs, IEEE arithmetic, nothing else."""

import math
import re

import pytest
from hypothesis import given
from hypothesis import strategies as st

from smds_cli.errors import FisFormatError
from smds_cli.fuzzy.matlab_values import parse_matrix, parse_values, whole_number


@pytest.mark.parametrize(
    ("text", "values"),
    [
        ("-pi/4 pi/4", (-math.pi / 4, math.pi / 4)),  # MATLAB's sltbu.fis writes its ranges so
        ("-10 0 10 0", (-10.0, 0.0, 10.0, 0.0)),
        # MATLAB's rule for signs in a list: "1 -2" is two elements, "1 - 2" and "1 -  2" one.
        ("1 -2", (1.0, -2.0)),
        ("1 - 2", (-1.0,)),
        ("1 +2", (1.0, 2.0)),
        ("1,-2", (1.0, -2.0)),
        ("1 -(2)", (1.0, -2.0)),
        ("2*(3+4) 1 * -2", (14.0, -2.0)),
        ("700 900 Inf inf", (700.0, 900.0, math.inf, math.inf)),
        (".5 5. 1e3 2E-1", (0.5, 5.0, 1000.0, 0.2)),
        ("1e400 -1/0", (math.inf, -math.inf)),  # IEEE, as in MATLAB
        ("", ()),
    ],
)
def test_lists_read_as_matlab_reads_them(text, values):
    assert parse_values(text, "f.fis: line 1") == values


def test_nan_reads_as_nan_for_the_caller_to_refuse():
    assert all(math.isnan(v) for v in parse_values("NaN nan 0/0", "w"))


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("0 e", "expected a number, but got 'e' (known names: pi, Inf, NaN)"),
        ("1 +", "expected a number, but got the end in '1 +'"),
        ("(1", "expected ')', but got the end"),
        ("1,,2", "expected a number, but got ','"),
        ("1;2", "expected a number, pi or"),
        ("(" * 25 + "1" + ")" * 25, "nested deeper than 20"),
        ("__import__('os')", "expected a number, but got '__import__'"),
    ],
)
def test_anything_else_is_an_error_naming_the_place(text, message):
    with pytest.raises(FisFormatError, match="^f.fis: line 3: .*" + re.escape(message)):
        parse_values(text, "f.fis: line 3")


@given(st.lists(st.floats(allow_nan=False), max_size=8))
def test_repr_written_numbers_read_back_exactly(values):
    assert parse_matrix("[" + " ".join(map(repr, values)).replace("inf", "Inf") + "]", "w", "a list") == tuple(values)


def test_whole_numbers_and_brackets():
    assert whole_number("3", "w", "NumMFs") == 3 and whole_number("[0]", "w", "NumMFs") == 0
    for bad in ("inf", "nan", "-1", "2.5", "[1 2]", "1e400"):
        with pytest.raises(FisFormatError, match="expected NumMFs to be a whole number 0 or more"):
            whole_number(bad, "w", "NumMFs")
    with pytest.raises(FisFormatError, match=r"expected Range in brackets, such as \[0 1\], but got '0 1'"):
        parse_matrix("0 1", "w", "Range")


# A plain list of signed numbers is read by one split instead of the parser (linear time on a
# line of megabytes, issue 17); it must give exactly what the parser gives, whatever the
# spacing, and leave everything else (an operator after a space, pi, a doubled comma) to it.
PLAIN_NUMBER = st.sampled_from(["0", "1", "2.5", ".5", "5.", "1e3", "2E-1", "1e400", "Inf", "inf", "NaN", "nan"])
SIGN = st.sampled_from(["", "", "-", "+"])
SEPARATOR = st.sampled_from([" ", "  ", ",", ", ", " ,", "\t", " , "])


@given(st.lists(st.tuples(SIGN, PLAIN_NUMBER), min_size=1, max_size=12), st.lists(SEPARATOR, min_size=12, max_size=12))
def test_plain_lists_read_by_a_split_equal_the_parser(elements, separators):
    from smds_cli.fuzzy.matlab_values import _Parser, _plain_numbers, _tokens

    text = "".join(sign + number + separator for (sign, number), separator in zip(elements, separators)).rstrip(" ,\t")
    expected = _Parser(_tokens(text, "here"), text, "here").elements()
    fast = _plain_numbers(text)
    assert fast is not None, text
    assert len(fast) == len(expected) and all(
        (math.isnan(a) and math.isnan(b)) or (a == b and math.copysign(1, a) == math.copysign(1, b))
        for a, b in zip(fast, expected)
    ), text


@pytest.mark.parametrize("text", ["1 - 2", "1 -  2", "-pi/4", "1,,2", "1,", "2*3", "(1)", "1-2", "+-1", "1 e3"])
def test_anything_but_a_plain_list_is_left_to_the_parser(text):
    from smds_cli.fuzzy.matlab_values import _plain_numbers

    assert _plain_numbers(text) is None
