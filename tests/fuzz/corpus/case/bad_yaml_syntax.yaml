# expect: YAML syntax error: flow sequence without a closing bracket
structure:
  mass: [1.0, 2.0
  stiffness: [[1]]
