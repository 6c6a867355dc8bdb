"""Shared CSV reading for the selection experiment scripts (selection_*.py)."""
import csv
import os
import sys


def read_csv(out_dir, name):
    """Rows of OUT_DIR/NAME as dicts; exits 2 with one line if it is missing."""
    path = os.path.join(out_dir, name)
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        sys.exit(f"{os.path.basename(sys.argv[0])}: {path}: {e.strerror}")
    if not rows:
        sys.exit(f"{os.path.basename(sys.argv[0])}: {path}: no rows")
    return rows


def out_dir_arg():
    if len(sys.argv) != 2 or not os.path.isdir(sys.argv[1]):
        sys.exit(f"usage: {os.path.basename(sys.argv[0])} RESULTS_DIR")
    return sys.argv[1]
