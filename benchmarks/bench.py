"""Run railedu's speed benchmark: the same as ``railedu bench [--json]``.

    python benchmarks/bench.py          # tables
    python benchmarks/bench.py --json   # one JSON object
"""
import argparse
import sys

from railedu.benchmark import main

if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true", help="print one JSON object instead of tables")
    sys.exit(main(json_output=parser.parse_args().json))
