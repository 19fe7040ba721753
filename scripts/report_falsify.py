#!/usr/bin/python3
"""Report of an `esv falsify` folder, or of `esv falsify --outside` (esvreport/falsify_report.py).
Usage: report_falsify.py DIR [--format md|html]; normally run by `esv report DIR`."""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from esvreport import entry, falsify_report  # noqa: E402

entry.run("report_falsify.py", falsify_report.main)
