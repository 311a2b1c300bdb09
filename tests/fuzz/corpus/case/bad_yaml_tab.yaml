# expect: YAML syntax error
structure:
	mass: [1.0]
