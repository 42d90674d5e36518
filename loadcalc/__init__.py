"""loadcalc: peak structural design loads of earthmoving linkages during digging."""

__version__ = "0.1.0"
