# Per-row tolerances of the ci_small gate (loadcalc compare --tolerances; see docs/ci.md).
# A pattern is a glob on the row key: "<channel> <kind>" in extremes.csv and peaks.csv,
# "<channel> DEL m=<m>" in fatigue.csv. The first pattern that matches a row sets its
# tolerance; a row no pattern matches takes --tolerance. A value is 3% or 0.03, or skip.
"joint.*.resultant max": 3%   # the pin design loads, held tighter than the default
"cylinder.*.force max": 3%    # the cylinder design loads
