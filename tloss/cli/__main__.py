"""`python -m tloss.cli`: the `tloss` command."""
import sys

from .parser import main

sys.exit(main())
