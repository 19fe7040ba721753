#!/usr/bin/python3
"""Report of an `esv map` folder (esvreport/map_report.py). Usage: report_map.py DIR
[--format md|html]; normally run by `esv report DIR`."""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from esvreport import entry, map_report  # noqa: E402

entry.run("report_map.py", map_report.main)
