"""``python -m judo.problems``: solve the conformance library and print one row per problem.

See :func:`judo.problems._runner.main` for the options (``--fast``, ``--held-out``,
``--tuning``, ``--only NAME ...``, ``--points``, ``--degree``, ``--intervals``).
"""

import sys

from judo.problems._runner import main

if __name__ == "__main__":
    sys.exit(main())
