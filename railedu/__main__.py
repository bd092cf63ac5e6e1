import sys

from railedu.cli import main

sys.exit(main())
