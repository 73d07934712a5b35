"""``python -m flutterlab``: the ``flutterlab`` command (:mod:`flutterlab.app.command`)."""

import sys

from flutterlab.app.command import main

sys.exit(main())
