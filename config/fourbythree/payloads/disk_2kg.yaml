# Table 11 of Ghidini et al.: with this payload J_l = 0.924 kg m^2 (0.650 of the link itself).
name: disk_2kg
mass: 2.0              # [kg]
axis_inertia: 0.274    # [kg m^2] added about the joint axis = 0.924 - 0.650
