# MODEL.md 6.2: six-storey steel frame, Case III (g = 490.5 kN/cm), under a
# stationary Kanai-Tajimi ground motion (docs/stochastic.md):
#   mhf rvt cases/stochastic/frame6_kt.yaml [--check 200 --jobs 2]
name: frame6-case3-kt
units: {force: kN, length: cm, time: s}
structure:
  mass: [2.527, 2.527, 2.527, 2.527, 2.527, 2.527]   # kN s^2/cm
  stiffness:                                          # kN/cm
    - [   3223,   -2334,   307.8,   -31.6,       3,     1.7]
    - [  -2334,    3655,   -1777,   262.8,   -25.4,     2.7]
    - [  307.8,   -1777,    2892,   -1605,   222.6,   -20.9]
    - [  -31.6,   262.8,   -1605,    2454,   -1263,   179.8]
    - [      3,   -25.4,   222.6,   -1263,    2045,  -981.8]
    - [    1.7,     2.7,   -20.9,   179.8,  -981.8,   817.8]
  damping: {modal: 0.005}
dampers:
  - {name: s1a, law: mhf, mu: 0.2, gain: 490.5, L: {1: 0.734718}}
  - {name: s1b, law: mhf, mu: 0.2, gain: 490.5, L: {1: 0.734718}}
  - {name: s2a, law: mhf, mu: 0.2, gain: 490.5, L: {1: -0.794406, 2: 0.794406}}
  - {name: s2b, law: mhf, mu: 0.2, gain: 490.5, L: {1: -0.794406, 2: 0.794406}}
  - {name: s3a, law: mhf, mu: 0.2, gain: 490.5, L: {2: -0.794406, 3: 0.794406}}
  - {name: s3b, law: mhf, mu: 0.2, gain: 490.5, L: {2: -0.794406, 3: 0.794406}}
  - {name: s4a, law: mhf, mu: 0.2, gain: 490.5, L: {3: -0.794406, 4: 0.794406}}
  - {name: s4b, law: mhf, mu: 0.2, gain: 490.5, L: {3: -0.794406, 4: 0.794406}}
  - {name: s5a, law: mhf, mu: 0.2, gain: 490.5, L: {4: -0.794406, 5: 0.794406}}
  - {name: s5b, law: mhf, mu: 0.2, gain: 490.5, L: {4: -0.794406, 5: 0.794406}}
  - {name: s6a, law: mhf, mu: 0.2, gain: 490.5, L: {5: -0.794406, 6: 0.794406}}
  - {name: s6b, law: mhf, mu: 0.2, gain: 490.5, L: {5: -0.794406, 6: 0.794406}}
excitation:
  psd:
    model: kanai-tajimi
    S0: 100.0          # two-sided, (cm/s^2)^2 s/rad: ground rms about 100 cm/s^2
    omega_g: 15.6      # rad/s (firm soil)
    zeta_g: 0.6
    duration: 20.0     # s of stationary strong motion for the peak factor
