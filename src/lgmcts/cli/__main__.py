import sys

from lgmcts.cli import main

sys.exit(main())
