structure:
  mass: [2, 1, 1]
  stiffness: [[660, -100, 0], [-100, 200, -100], [0, -100, 10000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000]]
  damping: {modal: [1.01, 0.02, 0.03]}
dampers:
  - {law: mhf, mu: 5.2, gain: 30, L: {1: 0.7, 2: 0.1}}
  - {law: mhf, mu: 5.2, gain: 30, L: {2: -0.7, 3: 0.7}}
excitation:
  synthetic: {pga: 50, duration: 0.5, dt: 0.10,t_rise: 0.1, t_strong: 0.2, decay: 1, direction: [1, 0.5, 0]}
analysis: {duration: 1, pad: auto, solver: direct}
