"""The output formats' names in plain Python, so the command line shows them without loading pandas."""

from __future__ import annotations

from typing import Literal

Format = Literal["table", "csv", "json", "markdown", "latex"]
