#!/usr/bin/python3
"""Generate results/paper/TIGHTNESS.md (esvreport/tightness.py). Usage: make_tightness.py
[--esv build/release/esv] [--threads N] [--budget N] [--only NAME ...]
[--out results/paper/TIGHTNESS.md] [--folders results/falsify] [--reuse]."""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from esvreport import entry, tightness  # noqa: E402

entry.run("make_tightness.py", tightness.main, refusals=tightness.REFUSALS, malformed=False)
