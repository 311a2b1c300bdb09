# expect: chain_and_mass\.yaml:3:3: structure: 'chain' builds the mass and stiffness
structure:
  mass: [2.0, 1.0]
  chain: {masses: [2.0, 1.0], stiffnesses: [100, 100]}
excitation:
  synthetic: {pga: 100, duration: 2, dt: 0.01}
