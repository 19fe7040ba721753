#!/usr/bin/python3
"""Generate results/paper/MAPS.md (esvreport/maps.py). Usage: make_maps.py [--esv build/release/esv]
[--threads N] [--only NAME ...] [--no-figures] [--out results/paper/MAPS.md] [--maps results/maps]."""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from esvreport import entry, maps  # noqa: E402

entry.run("make_maps.py", maps.main, refusals=maps.REFUSALS, malformed=False)
