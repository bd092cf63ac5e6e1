"""``python -m railedu.diagnose ...`` is ``railedu diagnose ...``."""
import sys

from railedu.cli import main

sys.exit(main(["diagnose", *sys.argv[1:]]))
