"""Reading a results folder's files: a missing file, text that is not UTF-8 and JSON that does not
parse are one ReportError naming the file."""

import contextlib
import csv
import json

from . import ReportError

# What read_json says of a missing input of `esv report DIR`, which writes the files the pages
# read beside the folder's own.
WRITTEN_BY_REPORT = "missing (run `esv report DIR`, which writes it first)"


@contextlib.contextmanager
def _reading(path, missing):
    try:
        yield
    except FileNotFoundError:
        raise ReportError(f"{path}: {missing}") from None
    except UnicodeDecodeError:
        raise ReportError(f"{path}: not UTF-8 text") from None


def read_json(path, missing="missing"):
    """The parsed JSON of path; `missing` says what to run when the file is not there."""
    with _reading(path, missing):
        with open(path, encoding="utf-8") as f:
            try:
                return json.load(f)
            except json.JSONDecodeError as e:
                raise ReportError(f"{path}: not valid JSON: {e}") from None


def read_text(path, missing="missing"):
    """The whole text of path, line ends as written."""
    with _reading(path, missing):
        with open(path, encoding="utf-8", newline="") as f:
            return f.read()


def read_lines(path, missing="missing"):
    """The lines of path with their line ends (what csv.reader takes)."""
    with _reading(path, missing):
        with open(path, encoding="utf-8", newline="") as f:
            return list(f)


def read_csv_rows(path):
    """The rows of a CSV written by esv (lines starting with # left out) as dicts; no row is an
    error."""
    rows = list(csv.DictReader(ln for ln in read_lines(path) if not ln.startswith("#")))
    if not rows:
        raise ReportError(f"{path}: holds no row")
    return rows
