# The backhoe dredge's digging stroke on its own circuit: the stick crowds in (its valve
# opened to 60 % of full throw over 0.3 s from 0.5 s, held 4 s, closed over 0.3 s), the boom's
# and the bucket's valves closed, so their oil columns hold them (configs/runs/backhoe_dig_*.yaml).
# The bucket's tooth tip sweeps an arc about the stick's pin J2 through the bed.
name: backhoe_crowd
description: "Stick crowd at 60 % throw for 4 s, boom and bucket valves closed"
levers:
  stick:
    time:  [0.0, 0.5, 0.8, 4.8, 5.1]      # [s]
    throw: [0.0, 0.0, 0.6, 0.6, 0.0]      # [-], + extends the stick cylinder: crowd
