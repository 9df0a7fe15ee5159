# Table 11 of Ghidini et al.: with this payload J_l = 1.514 kg m^2 (0.650 of the link itself).
name: disk_5kg
mass: 5.0              # [kg]
axis_inertia: 0.864    # [kg m^2] added about the joint axis = 1.514 - 0.650
