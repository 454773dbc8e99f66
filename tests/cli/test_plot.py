"""``smds plot``'s file options: --dpi, --size W,H (inches), --format png|svg|pdf, and SVG text
kept as <text> elements a journal's editor can change (matplotlib's svg.fonttype none)."""

import xml.etree.ElementTree as ElementTree
from pathlib import Path

import matplotlib.image
import pytest

SVG = "{http://www.w3.org/2000/svg}"


def test_svg_text_is_text(run, tmp_path):
    out = tmp_path / "heat.svg"
    result = run("plot", "heatmap", "--out", out)
    assert result.exit_code == 0, result.output
    root = ElementTree.parse(out).getroot()
    texts = ["".join(element.itertext()) for element in root.iter(f"{SVG}text")]
    # The title and the axis labels the figure was given (matplotlib's default, fonttype "path",
    # writes each glyph as a <path> and no <text> at all).
    assert "Control surface of smds" in texts and "Ft_s (gf)" in texts and "Fn_s (gf)" in texts


def test_size_and_dpi(run, tmp_path):
    # A PNG has width x dpi by height x dpi pixels; an SVG's size is in points, 72 to the inch.
    png, svg = tmp_path / "m.png", tmp_path / "m.svg"
    assert run("plot", "margins", "--size", "4,3", "--dpi", "50", "--out", png).exit_code == 0
    assert matplotlib.image.imread(png).shape[:2] == (150, 200)
    assert run("plot", "margins", "--size", "5.5, 2.5", "--out", svg).exit_code == 0
    root = ElementTree.parse(svg).getroot()
    assert (root.get("width"), root.get("height")) == ("396pt", "180pt")
    assert run("plot", "margins", "--out", png).exit_code == 0  # the defaults: its own 8 x 2.8 in at 110 dpi
    assert matplotlib.image.imread(png).shape[:2] == (308, 880)


def test_format_names_the_file(run, tmp_path):
    result = run("plot", "surface", "--format", "pdf", "--out", tmp_path / "surface")
    assert result.exit_code == 0, result.output
    assert (tmp_path / "surface.pdf").read_bytes()[:5] == b"%PDF-"
    refused = run("plot", "surface", "--format", "svg", "--out", tmp_path / "surface.png")
    assert (
        refused.exit_code == 1 and "surface.png: the name says png, but the format asked for is svg" in refused.stderr
    )
    assert not (tmp_path / "surface.png").exists()


def test_every_membership_file_takes_the_format(run, tmp_path):
    result = run("plot", "memberships", "--format", "svg", "--out", tmp_path / "sets")
    assert result.exit_code == 0, result.output
    assert sorted(p.name for p in tmp_path.iterdir()) == ["sets_Fn_s.svg", "sets_Ft_s.svg", "sets_Sm_s.svg"]


def test_the_same_figure_writes_the_same_bytes(run, tmp_path):
    for name in ("a.svg", "b.svg", "a.pdf", "b.pdf"):
        assert run("plot", "comparison", "--out", tmp_path / name).exit_code == 0
    assert (tmp_path / "a.svg").read_bytes() == (tmp_path / "b.svg").read_bytes()
    assert (tmp_path / "a.pdf").read_bytes() == (tmp_path / "b.pdf").read_bytes()


@pytest.mark.parametrize(
    "option, message",
    [
        (("--dpi", "5"), "error: --dpi: expected a whole number from 10 to 2400, but got 5"),
        (("--size", "5"), "error: --size: expected a width and a height in inches, W,H, but got '5'"),
        (("--size", "5,x"), "error: --size: expected a width and a height in inches, W,H, but got '5,x'"),
        (("--size", "0,3"), "error: --size: expected a width and a height from 0.5 to 100 inches, but got 0, 3"),
        (("--size", "nan,3"), "error: --size: expected a width and a height from 0.5 to 100 inches, but got nan, 3"),
        (("--size", "90,90", "--dpi", "300"), "error: --size: 90 x 90 in at 300 dpi is more than 20000 pixels a side"),
    ],
    ids=["dpi-too-low", "size-one-number", "size-not-a-number", "size-zero", "size-nan", "size-too-many-pixels"],
)
def test_bad_file_options_are_one_line(run, tmp_path, option, message):
    result = run("plot", "surface", *option, "--out", tmp_path / "s.png")
    assert result.exit_code == 1 and result.stderr == message + "\n"
    assert not (tmp_path / "s.png").exists()


def test_a_surface_of_two_outputs_shows_both(run, tmp_path):
    # The case: a two-output system's surface showed only one of its outputs.
    system = Path(__file__).parents[1] / "data" / "hostile" / "systems" / "two_outputs_no_sm_s.json"
    out = tmp_path / "two.svg"
    result = run("plot", "heatmap", "--fis", system, "--out", out)
    assert result.exit_code == 0, result.output
    texts = ["".join(element.itertext()) for element in ElementTree.parse(out).getroot().iter(f"{SVG}text")]
    assert "Control surface of two: first" in texts and "Control surface of two: second" in texts
    one = tmp_path / "one.svg"
    assert run("plot", "heatmap", "--fis", system, "--output", "second", "--out", one).exit_code == 0
    texts = ["".join(element.itertext()) for element in ElementTree.parse(one).getroot().iter(f"{SVG}text")]
    assert "Control surface of two: second" in texts and "Control surface of two: first" not in texts
