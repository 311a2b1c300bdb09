# expect: unknown key 'zzzzzz' in excitation.synthetic \(known keys: model, pga, 
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]
excitation:
  synthetic: {pga: 100, zzzzzz: 1}
