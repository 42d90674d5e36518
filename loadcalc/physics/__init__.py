"""Physics laws as pure scalar functions (SI units, cited equations): the hydraulic circuit, soil
and cutting, and the contact law of stops.

Role: the laws of nature the kernels compile in: one implementation each.
May import: core.
"""
