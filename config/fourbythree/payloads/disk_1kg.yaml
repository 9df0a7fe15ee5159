# Table 11 of Ghidini et al.: with this payload J_l = 0.786 kg m^2 (0.650 of the link itself).
name: disk_1kg
mass: 1.0              # [kg]
axis_inertia: 0.136    # [kg m^2] added about the joint axis = 0.786 - 0.650
