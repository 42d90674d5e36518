# The pendulum's cylinder as an undamped position servo holding its initial length (test data).
name: servo_hold
servo:
  cylinders:
    lift: {stiffness: 1.0e8, damping: 0.0}     # [N/m], [N·s/m]
