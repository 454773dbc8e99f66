"""The benchmark's defaults and bounds, defined once in plain Python: the library and the command
line import them from here (the command line without loading numpy)."""

from __future__ import annotations

DEFAULT_EPISODES = 20_000
DEFAULT_REFERENCE = "paper"
MAX_EPISODES = 10_000_000  # a run's episodes (about an hour here); its memory is the counts' alone
DEFAULT_CONTROLLERS = "paper,hybrid:paper,fixed:0.1,fixed:0.2,fixed:0.4,human,reactive,oracle"
SCENARIO_NAMES = ("static", "calm", "everyday", "rough")
DEFAULT_SCENARIO = "everyday"
