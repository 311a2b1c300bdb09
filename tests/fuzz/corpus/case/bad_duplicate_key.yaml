# expect: YAML syntax error: duplicate key
structure:
  mass: [1.0]
  mass: [2.0]
