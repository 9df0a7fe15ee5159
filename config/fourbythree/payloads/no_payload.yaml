# Table 11 of Ghidini et al.: with this payload J_l = 0.650 kg m^2 (0.650 of the link itself).
name: no_payload
mass: 0.0              # [kg]
axis_inertia: 0.0    # [kg m^2] added about the joint axis = 0.650 - 0.650
