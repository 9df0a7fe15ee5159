# The FourByThree joint 1 with the 0.5 kg disk, simulated with Coulomb friction and backlash,
# driven open loop by a motor-torque sinusoid (until the PD-PI cascade lands).
rig: fourbythree_joint
joint: joint1.yaml
payload: payloads/disk_0.5kg.yaml
loop:
  rate: 1000.0
  duration: 5.0
backend: sim
sim:
  seed: 1
  substeps: 10
  external_torque:
    type: zero
  coulomb_friction: true
  backlash: true
  sensors:
    quantize: true
    measurement_delay: 0
controller:
  type: open_loop
  estimator:
    velocity_cutoff: 40.0   # [Hz] rate filter of the estimator
  command:              # motor torque [N m]
    type: sine
    amplitude: 8.0
    frequency: 0.5
