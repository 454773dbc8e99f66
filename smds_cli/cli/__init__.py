"""The ``smds`` command line: the only package that imports typer, and with it rich.

Each command module parses its options, calls one library function and renders the result;
the commands are registered here, in the order ``smds --help`` lists them (the pipeline's).
"""

from smds_cli.cli import analyze, benchmark, build, compare, fis, importer, reproduce, simulate
from smds_cli.cli.app import Command, app, fis_app

app.add_typer(importer.import_app, name="import")

# (group, name, function, the one-line summary `--help` lists: click would cut a docstring's
# first sentence at its first full stop, "Sm (eq." included).
COMMANDS = [
    (app, "analyze", analyze.analyze, "Margins from trial logs: lift-off, Sm, Sm%, each point's optimum."),
    (app, "synth", analyze.synth, "Write a synthetic trial set with planted margins."),
    (importer.import_app, "way-eeg-gal", importer.way_eeg_gal, "A trial set from WAY-EEG-GAL series files."),
    (app, "build-fis", build.build_fis_command, "Design an SMDS from human optimum margins."),
    (app, "simulate", simulate.simulate, "Run an SMDS as a grip-force controller (Tables 6-8)."),
    (app, "compare", compare.compare_command, "Human against SMDS at the human points (Table 9)."),
    (
        app,
        "benchmark",
        benchmark.benchmark_command,
        "Margin controllers side by side: drop and crush rates.",
    ),
    (app, "reproduce", reproduce.reproduce_command, "The whole paper into tables, figures and a report."),
    (app, "plot", reproduce.plot, "Draw one figure to a file."),
    (fis_app, "show", fis.fis_show, "Print a system's methods, terms and rules."),
    (fis_app, "convert", fis.fis_convert, "Convert between smds JSON and MATLAB .fis."),
    (fis_app, "eval", fis.fis_eval, "Evaluate a system on a CSV of inputs, as evalfis."),
    (fis_app, "export", fis.fis_export, "Write a system as dependency-free C99, or a lookup table."),
]
for group, name, function, summary in COMMANDS:
    group.command(name, cls=Command, short_help=summary)(function)

__all__ = ["app"]
