structure: {mass: [1.0], stiffness: [[39.478]], damping: {modal: 0.02}}
dampers:
  - {law: mhf, mu: 0.2, gain: 10, L: [1], tau: 0.05, n_min: 0.1}
initial: {displacement: [1.0]}
analysis: {duration: 2, output_dt: 0.01}
