import sys

from railedu.diagnose.cli import main

sys.exit(main())
