# expect: 5:1: the causal linearization is implemented for ground excitation only
structure: {mass: [1.0], stiffness: [[39.47841760435743]]}
dampers: [{name: d1, law: mhf, mu: 0.2, gain: 29.6, L: [1.0]}]
initial: {displacement: [1.0]}
analysis: {linearization: causal}
