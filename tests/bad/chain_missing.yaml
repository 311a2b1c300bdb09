# expect: chain_missing\.yaml:3:3: structure\.chain: missing required key 'stiffnesses'
structure:
  chain: {masses: [2.0, 1.0]}
excitation:
  synthetic: {pga: 100, duration: 2, dt: 0.01}
