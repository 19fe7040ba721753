#!/usr/bin/python3
"""Plot an `esv simulate` trajectory (esvreport/trajectory.py). Usage: plot_trajectory.py
TRAJECTORY.csv TRAJECTORY.json OUT.png; run by `esv simulate --plot`."""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from esvreport import entry, trajectory  # noqa: E402

entry.run("plot_trajectory.py", trajectory.main, refusals=trajectory.REFUSALS)
