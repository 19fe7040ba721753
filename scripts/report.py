#!/usr/bin/python3
"""Report of an `esv run` results folder (esvreport/run_report.py). Usage: report.py DIR
[--format md|html]; normally run by `esv report DIR`, which finds the other reports' scripts in
this folder."""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from esvreport import entry, run_report  # noqa: E402

entry.run("report.py", run_report.main)
