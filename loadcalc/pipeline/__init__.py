"""One case from a resolved run to its result: prepare, solve, histories, reactions, load tables;
it connects the stages and adds nothing of its own.

Role: the chain of one run.
May import: loads, statics, simulation, analysis, numeric, mechanics, config, physics, core.
"""
