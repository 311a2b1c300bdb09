# expect: chain_length\.yaml:3:50: structure\.chain\.stiffnesses has 2 entries but the structure has 3
structure:
  chain: {masses: [2.0, 1.0, 1.0], stiffnesses: [100, 100]}
excitation:
  synthetic: {pga: 100, duration: 2, dt: 0.01}
