"""The report renderers behind scripts/*.py: the pages of `esv report` (run, falsify, map
folders), the trajectory plot of `esv simulate --plot`, and the generators of
results/paper/TIGHTNESS.md and MAPS.md. The standard library and matplotlib only.

One module per report; doc (Markdown and HTML pages), numbers (formatting), files (reading
inputs), checks (the shape of hand-editable JSON), plotting (matplotlib) and entry (the one-line
error of every script) serve them all."""


class ReportError(Exception):
    """A refused input: the message names the file and the field."""
