"""Hydraulic circuit of [W] §2.2 as pure, vectorised functions (SI units: Pa, m³/s, m², N)."""
