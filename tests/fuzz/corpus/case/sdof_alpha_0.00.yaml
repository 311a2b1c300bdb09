# MODEL.md 6.1: SDOF family, T = 1 s (omega = 2 pi), unit mass, no inherent
# damping, MHF damper with alpha = mu g / (m omega^2) = 0.00; 1940 El Centro
# (Caltech S00E copy):  mhf run cases/sdof/alpha_0.00.yaml --records ../shared/data/records
name: sdof-alpha_0.00
units: {force: kN, length: cm, time: s}
structure:
  mass: [1.0]
  stiffness: [[39.47841760435743]]
dampers:
  - {name: d1, law: mhf, mu: 0.2, gain: 0.0, L: [1.0]}
excitation:
  ground:
    record: elcentro_1940_s00e_caltech_m_s2.txt
    format: single
    dt: 0.02
    scale: 100.0
analysis:
  duration: 80.0   # undamped: the default would run 200 periods past the record
