import sys

from coop_sa.cli import main

sys.exit(main())
