"""``python -m smds_cli`` runs the command line."""

from smds_cli.cli import app

app(prog_name="smds")
