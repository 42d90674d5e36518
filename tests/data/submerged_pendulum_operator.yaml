# The submerged pendulum's cylinder as a servo too soft to matter (test data): 1 mN/m.
name: submerged_free
servo:
  cylinders:
    lift: {stiffness: 1.0e-3, damping: 0.0}     # [N/m], [N·s/m]
