"""Hydraulic circuit of [W] §2.2 as pure scalar functions (SI units: Pa, m³/s, m², N).

Role: the laws of the oil circuit, one implementation each.
May import: core.
"""
