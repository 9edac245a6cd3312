"""python -m mjlander.equivalence: mjlander equivalence (its package's main)."""

import sys

from mjlander.equivalence import main

if __name__ == "__main__":   # not when a worker process imports the main module (spawn)
    sys.exit(main())
