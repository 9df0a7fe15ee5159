# SRPAR with the patient jumping between resistive and passive by a Markov chain, a patient
# torque, one sample of sensor delay: a harder open-loop scenario for the simulated plant.
rig: srpar
platform: platform.yaml
patient: patients/table1_subject.yaml
loop:
  rate: 1000.0
  duration: 10.0
backend: sim
sim:
  seed: 7
  substeps: 10
  mode_switching:
    type: markov
    initial_mode: resistive
    period: 0.5       # [s]: one transition of Eq. 36 every 0.5 s
  patient_torque:
    type: sine
    amplitude: 2.0    # [N m]
    frequency: 0.3
  sensors:
    quantize: true
    potentiometer_noise: 0.0005
    measurement_delay: 1
controller:
  type: open_loop
  estimator:
    velocity_cutoff: 40.0   # [Hz] rate filter of the estimator
  command:
    type: sine
    amplitude: 40.0
    frequency: 0.5
