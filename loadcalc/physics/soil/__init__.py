"""Soil–tool physics of [W] §2.3 as pure scalar functions (SI units, angles in rad).

Role: the laws of soil and cutting, one implementation each.
May import: core.
"""
