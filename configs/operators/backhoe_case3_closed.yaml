# [H] case 3, hydraulic reading: no control input, every valve of the backhoe dredge closed
# throughout (configs/machines/backhoe_dredge.yaml). The linkage is held by its oil columns
# alone: piston and rod chambers with their long hoses, β = 1.5 GPa, each a spring
# K = β·(A_p²/V_p + A_r²/V_r) ([H] eqs 11–13; `loadcalc kinematics --stiffness`), with the port
# reliefs and the make-up (anti-cavitation) valves of the machine's circuit and its seal
# friction. Same as tests/data/closed_operator.yaml.
name: backhoe_case3_closed
description: "[H] case 3: every valve closed, the linkage held by its oil columns"
levers: {}
