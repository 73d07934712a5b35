"""Defaults shared by every analysis, in one place.

The paper's examples use standard air, 1.25 kg/m^3, and no structural damping unless a model or a
modes file says otherwise; every entry point (the solvers, the classical formulas, the command)
takes its default from here, and says in its output which value it used.
"""

#: Air density (kg/m^3) when neither the caller nor the input file gives one.
AIR_DENSITY = 1.25
#: Structural damping ratio when neither the caller nor the input file gives one.
DAMPING_RATIO = 0.0
#: Beyond a derivative table's largest reduced velocity, buffeting continues the derivatives by the
#: quasi-steady ones of the static coefficients (the first, the default) or by the table's own
#: extrapolation rule ("none").  Here, beside the other defaults, so that the command's parser can
#: offer the choices without importing the analyses.
CONTINUATIONS = ("quasi-steady", "none")
#: Sub-intervals per interval between deck stations on which the buffeting load's coherence is integrated
#: (flutterlab.buffeting.analysis, "Loads"); here so that the command's parser can show the default.
SUBDIVISIONS = 4
#: The natural modes of a finite-element model that its buffeting analysis combines (its direct flutter
#: analysis follows as many branches); here so that the command's parser can show it.
MODEL_BUFFETING_MODES = 30
#: The duration (s) over which the buffeting response's expected extremes are taken (Davenport's peak
#: factor, flutterlab.buffeting.peak): the usual 10-minute mean-wind period; here for the command's parser.
PEAK_DURATION = 600.0
