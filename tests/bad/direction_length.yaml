# expect: direction \(influence vector r\) has 3 entries but the structure has 2 degrees of freedom
structure:
  mass: [1.0, 1.0]
  stiffness: [[200, -100], [-100, 100]]
excitation:
  synthetic: {pga: 100, duration: 2, dt: 0.01, direction: [1, 1, 1]}
