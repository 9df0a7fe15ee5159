# Discrete H-infinity force filter, written by `seactl design hinf --c2d` from the
# continuous controller 'hinf_synthesized' (design plant: physical_fixed) by exact
# zero-order hold in double precision on a balanced realization. Force error [N] in,
# motor velocity command [rad/s] out. Do not edit: the runtime checks the digest of
# this content and that the source file still has the hash recorded here.
kind: discrete_filter
name: hinf_synthesized
content_hash: "fnv1a64:46266336cb4e9c37"
source: hinf_synthesized.yaml
source_hash: "fnv1a64:92cbf08b487c1a69"
sample_time: 0.001
output_limit: 523.60000000000002
a:
  - [0.99999968584078403]
b: [0.00099999984292038378]
c: [-0.00017571458839887191]
d: 0.62138681242899996
