"""The end of every script: its refusals as one line on stderr and exit status 2."""

import argparse
import sys

from . import ReportError


def run(prog, main, refusals=(ReportError,), malformed=True):
    """sys.exit(main(argv)); an exception of `refusals` is printed as `prog: error: message`, and
    with `malformed` any other exception too (a field the checks do not cover), naming the folder
    given first."""
    try:
        sys.exit(main(sys.argv[1:]))
    except refusals as e:
        print(f"{prog}: error: {e}", file=sys.stderr)
        sys.exit(2)
    except Exception as e:
        if not malformed:
            raise
        print(f"{prog}: error: {sys.argv[1] if len(sys.argv) > 1 else '.'}: malformed results "
              f"({type(e).__name__}: {e})", file=sys.stderr)
        sys.exit(2)


def folder_args(argv, doc):
    """The command line of a results folder's page: DIR [--format md|html]."""
    ap = argparse.ArgumentParser(description=doc.splitlines()[0])
    ap.add_argument("dir")
    ap.add_argument("--format", choices=["md", "html"], default="md")
    return ap.parse_args(argv)
