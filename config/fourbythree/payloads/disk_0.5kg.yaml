# Table 11 of Ghidini et al.: with this payload J_l = 0.740 kg m^2 (0.650 of the link itself).
name: disk_0.5kg
mass: 0.5              # [kg]
axis_inertia: 0.09    # [kg m^2] added about the joint axis = 0.740 - 0.650
