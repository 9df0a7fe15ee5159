# The simulated second subject: what the simulator's patient does of their own accord
# (the simulator's file, not a real patient's, not a therapist's; named by a run file's
# sim.simulated_patient and applied with sim.voluntary_torque: patient). Its pushes stay within
# the patient file's push_rate, the estimator's bound (checked at load).
name: second_subject_simulated
patient: second_subject     # the patient model it simulates (patients/second_subject.yaml)

# Their own torque tau_h per mode [N m], timed from the mode's entry (not in
# the paper; Sec. 5.2 asks for its estimate). Each: zero | constant (value) | sine (amplitude,
# frequency <= 3 Hz, offset, phase) | steps (times, values); |tau_h| <= 150 N m.
voluntary_torque:
  activation_time_constant: 0.05   # [s] muscles take 10-100 ms to (de)activate: no steps
  fixed:        # mid-stance, foot loaded: part of the body weight on the plate, ankle locked
    type: constant
    value: 5.0
  resistive:
    type: sine
    amplitude: 2.0
    frequency: 0.08
  passive:      # limp: the platform leads
    type: zero
