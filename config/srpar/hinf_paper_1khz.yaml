# Discrete H-infinity force filter, written by `seactl design hinf --c2d` from the
# continuous controller 'hinf_paper' (design plant: eq48_printed) by exact
# zero-order hold in double precision on a balanced realization. Force error [N] in,
# motor velocity command [rad/s] out. Do not edit: the runtime checks the digest of
# this content and that the source file still has the hash recorded here.
kind: discrete_filter
name: hinf_paper
content_hash: "fnv1a64:cb64377b9078d902"
source: hinf_paper.yaml
source_hash: "fnv1a64:0c350aee71ba4699"
sample_time: 0.001
output_limit: 523.60000000000002
a:
  - [4.710037501096648e-09, 4.9589570051091153e-08, 7.3206655491170567e-07, 3.730828101864946e-12]
  - [-6.1054346109085594e-05, -0.00064280990811540844, -0.0094894881002664105, -4.8361243043658242e-08]
  - [0.0061829940767707554, 0.065097574663492044, 0.96100363781442399, -1.9873701614526384e-07]
  - [3.877039357051833e-07, 4.0827029461334426e-06, 6.1293240567717694e-05, 0.99999999999362876]
b: [-2.7764302153379432e-17, 3.5989762265047738e-13, 1.4789731434066091e-12, 4.5767468834379701e-17]
c: [11660165120000000, 17440000000000, 135742187500, 2171875000]
d: 0
