"""The exceptions flutterlab raises for bad input.

Every error a user can provoke with a file, a model or an argument derives from
:class:`FlutterlabError`, itself a :class:`ValueError`, and its message says what
is wrong and where (file, row, column, node or element id).
"""

import sys
import warnings


class FlutterlabError(ValueError):
    """Base class of every flutterlab input error."""


class DerivativeDataError(FlutterlabError):
    """Flutter-derivative data that cannot be read or used (file, row, column)."""


class ExtrapolationError(FlutterlabError):
    """A reduced frequency outside the measured range under extrapolate="raise"."""


class ModelError(FlutterlabError):
    """A structural model that is inconsistent (names the node or element)."""


class ModeSelectionError(FlutterlabError):
    """A mode selection that names modes that do not exist, or none."""


class AnalysisInputError(FlutterlabError):
    """Bad arguments to an analysis (air density, damping, reduced frequencies)."""


class ModesDataError(FlutterlabError):
    """Modal data (a modes or section-model file, or the arrays given to Modes) that cannot be used."""


class FlutterlabWarning(UserWarning):
    """An input flutterlab accepts but doubts (an implausible air density, say): the run goes on."""


def show_warnings_plainly():
    """Show a warning as one line, 'flutterlab: warning: ...', without the Python file and line that
    raised it (they mean nothing to a user of the command or a reader of the report); on stderr."""
    def show(message, category, filename, lineno, file=None, line=None):
        print(f"flutterlab: warning: {message}", file=sys.stderr if file is None else file)

    warnings.showwarning = show


class FlutterlabDeprecationWarning(DeprecationWarning):
    """A name that moved or changed in the 0.2 redesign; the message says what to use instead."""


class WindDataError(FlutterlabError):
    """Wind data (static coefficients, a coefficient table, turbulence, admittance) that cannot be used
    (names the file, row and column, or the argument)."""
