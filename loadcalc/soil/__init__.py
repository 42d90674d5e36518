"""Soil–tool physics of [W] §2.3 as pure, vectorised functions (SI units, angles in rad)."""
