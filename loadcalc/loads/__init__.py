"""Load reductions of histories: named channels, what governs each sample (phase and mechanism),
peaks with concurrent values, extreme rows and envelopes, fatigue damage, stall margins.

Role: turning histories into the numbers a loads engineer signs (pure: arrays in, tables out).
May import: simulation, analysis, numeric, mechanics, config, physics, core.
"""
